#pragma once
// Latitude-longitude sphere mesh, the fixture of tests and benchmarks.
#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// Sphere of `radius` (mm) centred at the origin, closed and outward-oriented: poles as
// single vertices, `slices` vertices per ring, `stacks` bands, 2 slices (stacks - 1)
// triangles (448 x 224 gives 199,808).
Mesh uv_sphere(double radius, int slices, int stacks);

}  // namespace tactile::geom
