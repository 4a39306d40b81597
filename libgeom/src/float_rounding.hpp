#pragma once
// Double to float conversions that never move a bound the wrong way: MeshQuery's query
// radii and the float boxes and screening thresholds of its triangle blocks.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace tactile::geom::detail {

// Smallest float >= x (inf beyond the float range).
inline float round_up_to_float(double x) {
  if (!(x < static_cast<double>(FLT_MAX))) return std::numeric_limits<float>::infinity();
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) {
    // The next float up: for f >= 0, its bit pattern plus one (no libm call on this path,
    // which every shrink of a query sphere takes). f is never -0 here: x rounds to -0 only
    // when x <= 0, and then f >= x already.
    if (f >= 0.0f) {
      std::uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      ++bits;
      std::memcpy(&f, &bits, sizeof f);
    } else {
      f = std::nextafter(f, std::numeric_limits<float>::infinity());
    }
  }
  return f;
}

// Largest float <= x (-inf beyond the float range): float rounding is symmetric.
inline float round_down_to_float(double x) { return -round_up_to_float(-x); }

}  // namespace tactile::geom::detail
