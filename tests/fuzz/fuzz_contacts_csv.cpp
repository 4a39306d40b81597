// libFuzzer target for parse_contacts_csv. An InputError is the expected answer to bad
// text; any other exception, a sanitizer report or a broken invariant is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

// What the reader promises: a complete grid of at least 2 x 2 contacts with finite
// positions and unit normals, which writes and reads back to itself exactly.
void check_invariants(const tactile::geom::ContactGrid& grid) {
  require(grid.rows() >= 2 && grid.cols() >= 2);
  for (const tactile::geom::Contact& c : grid.contacts()) {
    require(c.position.allFinite());
    require(std::abs(c.normal.norm() - 1.0) < 1e-12);
  }
  const tactile::geom::ContactGrid back =
      tactile::geom::parse_contacts_csv(tactile::geom::contacts_to_csv(grid), "round trip");
  require(back.rows() == grid.rows() && back.cols() == grid.cols());
  for (std::size_t i = 0; i < grid.contacts().size(); ++i) {
    require(back.contacts()[i].position == grid.contacts()[i].position);
    require(back.contacts()[i].normal == grid.contacts()[i].normal);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;  // the grid cap makes larger inputs uninteresting
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_invariants(tactile::geom::parse_contacts_csv(text, "fuzz.csv"));
  } catch (const tactile::InputError&) {
    // expected for malformed input
  }
  return 0;
}
