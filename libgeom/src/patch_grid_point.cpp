#include "tactile/geom/patch_grid_point.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Cell index and local coordinate of t in [0, 1] over `cells` equal cells.
void split(double t, int cells, int* cell, double* local) {
  const double scaled = t * cells;
  int k = static_cast<int>(std::ceil(scaled)) - 1;  // the boundary belongs to the lower cell
  k = std::clamp(k, 0, cells - 1);
  *cell = k;
  *local = std::clamp(scaled - k, 0.0, 1.0);
}

void check(double t, const char* name) {
  if (!(t >= 0.0 && t <= 1.0)) {
    std::ostringstream reason;
    reason << name << " = " << t << " is not in [0, 1]";
    throw InputError("surface parameter", reason.str());
  }
}

}  // namespace

GridParameter locate_grid_parameter(const PatchGrid& grid, double u, double v) {
  check(u, "u");
  check(v, "v");
  GridParameter p;
  split(u, grid.rows(), &p.row, &p.a);
  split(v, grid.cols(), &p.col, &p.b);
  return p;
}

Eigen::Vector3d grid_point(const PatchGrid& grid, double u, double v) {
  const GridParameter p = locate_grid_parameter(grid, u, v);
  return grid.point(p.row, p.col, p.a, p.b);
}

Eigen::Vector3d grid_normal(const PatchGrid& grid, double u, double v) {
  const GridParameter p = locate_grid_parameter(grid, u, v);
  return grid.normal(p.row, p.col, p.a, p.b);
}

}  // namespace tactile::geom
