#pragma once
// Private: a prism, a triangulated planar polygon swept along its normal.
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom::detail {

// Inputs:
//  - outline: a simple polygon in (u, v) coordinates, counter-clockwise, first point not
//    repeated;
//  - cap: a counter-clockwise triangulation of the outline using only its vertices (every
//    outline edge is used by exactly one cap triangle);
//  - frame: columns u, v, w of a proper rotation (w = u x v), origin: where (0, 0) of the
//    first cap lies; the prism spans w in [0, length], length > 0.
// Output: vertices 0..n-1 are the outline at w = 0, n..2n-1 at w = length; the cap at
// w = 0 faces -w, the one at w = length faces +w, two triangles per outline edge on the
// walls. Watertight and outward-oriented when the inputs follow these rules.
Mesh extruded_polygon_solid(const std::vector<Eigen::Vector2d>& outline,
                            const std::vector<Eigen::Vector3i>& cap, double length,
                            const Eigen::Matrix3d& frame, const Eigen::Vector3d& origin);

}  // namespace tactile::geom::detail
