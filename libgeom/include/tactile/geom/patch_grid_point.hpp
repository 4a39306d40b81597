#pragma once
// A PatchGrid evaluated in one parameter domain for the whole surface: (u, v) in [0, 1]^2,
// u along the contact rows and v along the columns, each cell taking an equal share.
#include <Eigen/Core>

#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom {

// Where (u, v) falls: cell (row, col) and the local coordinates (a, b) in [0, 1] that
// PatchGrid::point takes. u * rows() = row + a, v * cols() = col + b; a parameter on the
// boundary between two cells belongs to the lower cell (a = 1), as in sample_lattice,
// whose shared boundary vertices come from the lower patch.
struct GridParameter {
  int row = 0;
  int col = 0;
  double a = 0.0;
  double b = 0.0;
};

// Throws InputError("surface parameter", reason) for a u or v that is not finite or lies
// outside [0, 1].
GridParameter locate_grid_parameter(const PatchGrid& grid, double u, double v);

// Point (mm) and unit normal (oriented like the contacts) of the surface at (u, v).
// Throws as locate_grid_parameter.
Eigen::Vector3d grid_point(const PatchGrid& grid, double u, double v);
Eigen::Vector3d grid_normal(const PatchGrid& grid, double u, double v);

}  // namespace tactile::geom
