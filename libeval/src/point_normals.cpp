#include "point_normals.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace tactile::eval::detail {

std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const PointKdTree& tree, int k) {
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
  if (points.empty()) return normals;
  k = std::max(1, std::min<int>(k, static_cast<int>(points.size())));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 512),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<std::uint32_t> idx(k);
                      std::vector<double> d2(k);
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        tree.k_nearest(points[i], k, idx.data(), d2.data());
                        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
                        for (int j = 0; j < k; ++j) mean += points[idx[j]];
                        mean /= k;
                        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
                        for (int j = 0; j < k; ++j) {
                          const Eigen::Vector3d d = points[idx[j]] - mean;
                          cov += d * d.transpose();
                        }
                        if (!(cov.trace() > 0.0)) continue;
                        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
                        eig.computeDirect(cov);
                        Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest
                        if (n.dot(points[i] - centroid) < 0.0) n = -n;
                        normals[i] = n.normalized();
                      }
                    });
  return normals;
}

}  // namespace tactile::eval::detail
