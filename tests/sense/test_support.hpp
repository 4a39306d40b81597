#pragma once
// Helpers shared by the libsense test files.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "tactile/geom/error.hpp"
#include "tactile/geom/gp_regression.hpp"

namespace tactile::sense::testing {

// `read` must throw InputError for `path`, on one line, saying `fragment`.
inline void expect_input_error(const std::function<void()>& read, const std::string& path,
                               const std::string& fragment) {
  try {
    read();
    ADD_FAILURE() << "no error; expected one saying '" << fragment << "'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
  }
}

// The GP of the active-probing tests: 25 mm length scale, 3 mm signal std, the default
// noise levels of the GPIS.
inline geom::GpHyperparameters active_probing_gp() {
  geom::GpHyperparameters h;
  h.length_scale = 25.0;
  h.signal_std = 3.0;
  h.value_noise = 0.05;
  h.gradient_noise = 0.02;
  return h;
}

// RecordProperty value with all digits (std::to_string keeps six decimals).
inline std::string full_precision(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace tactile::sense::testing
