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

// Normals from the neighbours within `radius` (mm) of each point, the point itself
// included: the eigenvector of the smallest eigenvalue of their covariance
// sum (q - mean)(q - mean)^T (PCA; Hoppe et al. 1992). Oriented towards `towards`
// (n . (towards - p) >= 0): with the cloud's centroid there the rule moves with the
// cloud. valid[i] is false (and the normal zero) when fewer than 3 points lie in the
// radius or they have no spread, i.e. the plane is undetermined. Runs in parallel in
// the current TBB arena; deterministic.
struct RadiusNormals {
  std::vector<Eigen::Vector3d> normals;
  std::vector<bool> valid;
};
RadiusNormals estimate_normals_in_radius(const std::vector<Eigen::Vector3d>& points,
                                         const PointKdTree& tree, double radius,
                                         const Eigen::Vector3d& towards);

}  // namespace tactile::eval::detail
