#include "alignment_scoring.hpp"

#include <algorithm>
#include <cmath>

#include "icp_engine.hpp"

namespace tactile::eval::detail {

double fit_score(const std::vector<Eigen::Vector3d>& sample, const PointKdTree& tree,
                 const Eigen::Matrix4d& pose, double overlap) {
  std::vector<double> d2(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) {
    std::uint32_t nearest;
    tree.k_nearest(pose.topLeftCorner<3, 3>() * sample[i] + pose.topRightCorner<3, 1>(), 1,
                   &nearest, &d2[i]);
  }
  const std::size_t kept =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(overlap * sample.size())));
  std::nth_element(d2.begin(), d2.begin() + (kept - 1), d2.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < kept; ++i) sum += d2[i];
  return std::sqrt(sum / static_cast<double>(kept));
}

double pose_offset(const std::vector<Eigen::Vector3d>& sample, const Eigen::Matrix4d& a,
                   const Eigen::Matrix4d& b) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : sample) {
    const Eigen::Vector3d pa = a.topLeftCorner<3, 3>() * p + a.topRightCorner<3, 1>();
    const Eigen::Vector3d pb = b.topLeftCorner<3, 3>() * p + b.topRightCorner<3, 1>();
    sum += (pa - pb).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(sample.size()));
}

std::vector<Eigen::Vector3d> score_sample(const std::vector<Eigen::Vector3d>& points,
                                          std::size_t limit, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i : sample_indices(points.size(), limit, seed)) out.push_back(points[i]);
  return out;
}

}  // namespace tactile::eval::detail
