#pragma once
// Private: closed solids made of a stack of scaled copies of one closed section polygon
// (solids of revolution when the section is a circle polygon).
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom::detail {

// Inputs:
//  - section: a closed polygon in the xy-plane (first point not repeated), counter-clockwise
//    seen from +z and star-shaped about the origin, N >= 3 points;
//  - profile: (scale, z) pairs from the bottom pole to the top pole, with the solid on the
//    left in the (scale, z) half-plane (outwards along the bottom, up the side, inwards along
//    the top). The first and last scales are 0 (single pole vertices on the z axis), every
//    other scale is > 0, and consecutive points differ.
// Output: ring k (0 < k < last) holds the N points (scale_k * section_j, z_k); the mesh is
// watertight and outward-oriented. Between two rings each face is a planar trapezoid, so
// the solid is exactly a stack of polygonal frusta: volume = A(section) *
// sum dz (s0^2 + s0 s1 + s1^2) / 3.
// Throws tactile::Error when the inputs break these rules (a programming error).
Mesh ring_stack_solid(const std::vector<Eigen::Vector2d>& section,
                      const std::vector<Eigen::Vector2d>& profile);

}  // namespace tactile::geom::detail
