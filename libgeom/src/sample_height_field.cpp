#include <algorithm>
#include <cmath>
#include <string>

#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::geom {
namespace {

constexpr std::size_t kMaxLatticeVertices = 4'000'000;

// Intervals of at most `step` covering `length`; the 1e-9 keeps 80 / 2 at 40, not 41.
long intervals(double length, double step) {
  return std::max(1L, static_cast<long>(std::ceil(length / step - 1e-9)));
}

}  // namespace

GridSurface sample_height_field(const HeightField& field, double step_mm) {
  if (!std::isfinite(step_mm) || !(step_mm > 0.0)) {
    throw InputError("height field", "the sampling step must be a positive number of mm");
  }
  const double width = field.width();
  const double depth = field.depth();
  const long nx = intervals(width, step_mm);
  const long ny = intervals(depth, step_mm);
  const double count = double(nx + 1) * double(ny + 1);
  if (count > double(kMaxLatticeVertices)) {
    throw InputError("height field", "the resolution is too fine: the lattice would need " +
                                         std::to_string(static_cast<long long>(count)) +
                                         " vertices (limit " + std::to_string(kMaxLatticeVertices) +
                                         ")");
  }
  GridSurface grid;
  grid.rows = static_cast<int>(ny + 1);
  grid.cols = static_cast<int>(nx + 1);
  grid.vertices.reserve(static_cast<std::size_t>(count));
  for (long r = 0; r <= ny; ++r) {
    // W * c / n rather than c * step: the last sample is exactly on the border.
    const double y = depth * double(r) / double(ny);
    for (long c = 0; c <= nx; ++c)
      grid.vertices.push_back(field.point(width * double(c) / double(nx), y));
  }
  return grid;
}

}  // namespace tactile::geom
