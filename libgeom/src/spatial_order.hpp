#pragma once
// A Morton (Z-order) curve over a set of points: MeshQuery visits its query points along
// it (closest_points), so that consecutive queries start from each other's answers.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tactile::geom::detail {

// Indices of `points` along a Morton curve over their bounding box (21 bits an axis);
// equal keys keep their index order.
std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& points);

}  // namespace tactile::geom::detail
