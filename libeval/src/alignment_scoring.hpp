#pragma once
// Private to libeval: one score for every pose hypothesis an alignment compares (automatic
// alignment's finalists, placement alignment's starts), so that they are ranked alike.
#include <Eigen/Core>
#include <vector>

#include "point_kd_tree.hpp"

namespace tactile::eval::detail {

// The RMS distance from the closest `overlap` fraction of `sample` (compared points),
// moved by `pose`, to their nearest reference points. Unlike each ICP's own RMS it does not
// depend on what that ICP trimmed, so a hypothesis that leaves part of the compared data
// hanging over an edge (a period away on a periodic surface) pays for it.
double fit_score(const std::vector<Eigen::Vector3d>& sample, const PointKdTree& tree,
                 const Eigen::Matrix4d& pose, double overlap);

// RMS displacement of the sample between two poses (mm).
double pose_offset(const std::vector<Eigen::Vector3d>& sample, const Eigen::Matrix4d& a,
                   const Eigen::Matrix4d& b);

// A seeded sample of at most `limit` of the points (all when fewer).
std::vector<Eigen::Vector3d> score_sample(const std::vector<Eigen::Vector3d>& points,
                                          std::size_t limit, std::uint64_t seed);

}  // namespace tactile::eval::detail
