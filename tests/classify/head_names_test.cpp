// Head names both ways (the CLI's --head).
#include <gtest/gtest.h>

#include <string>

#include "tactile/classify/classifier.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

TEST(ClassifyHeadNames, RoundTripAndUnknownNamesListTheAcceptedOnes) {
  for (const std::string& n : head_names()) EXPECT_EQ(to_string(parse_head(n)), n);
  EXPECT_EQ(parse_head("encoder"), Head::Encoder);
  try {
    parse_head("vae");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--head: unknown head 'vae' (valid: plain, encoder)");
  }
}

}  // namespace
}  // namespace tactile::classify
