#pragma once
// Private to libeval: unit normals of a point cloud by PCA of each point's k nearest
// neighbours (the eigenvector of the smallest eigenvalue of their covariance).
#include <Eigen/Core>
#include <vector>

#include "point_kd_tree.hpp"

namespace tactile::eval::detail {

// One normal per point. Orientation: away from the cloud's centroid (n . (p - centroid)
// >= 0). Unlike "towards +z" or "towards a viewpoint", this rule moves with the cloud, so
// a rotated copy gets the rotated normals, which matters for features compared across
// two poses. A point whose neighbourhood has no spread (all neighbours coincide) gets
// the zero vector. `tree` is built on `points`; k is clamped to the cloud size. Runs in
// parallel in the current TBB arena.
std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const PointKdTree& tree, int k = 10);

}  // namespace tactile::eval::detail
