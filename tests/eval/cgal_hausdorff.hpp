#pragma once
// Test-only bridge to CGAL's bounded-error Hausdorff distance (CGAL 5.5,
// Polygon_mesh_processing/distance.h). Kept in its own translation unit so that only one
// test file pays for the CGAL headers.
#include "tactile/geom/mesh.hpp"

namespace tactile::eval::testing {

// CGAL::Polygon_mesh_processing::bounded_error_Hausdorff_distance(from, to, error_bound):
// the directed Hausdorff distance from the surface `from` to the surface `to`, within
// error_bound (mm) of the exact value.
double cgal_directed_hausdorff(const geom::Mesh& from, const geom::Mesh& to, double error_bound);

}  // namespace tactile::eval::testing
