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

RadiusNormals estimate_normals_in_radius(const std::vector<Eigen::Vector3d>& points,
                                         const PointKdTree& tree, double radius,
                                         const Eigen::Vector3d& towards) {
  RadiusNormals out;
  out.normals.assign(points.size(), Eigen::Vector3d::Zero());
  std::vector<char> valid(points.size(), 0);  // vector<bool> is not safe to write in parallel
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<std::uint32_t> idx;
                      std::vector<double> d2;
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        tree.within_radius(points[i], radius, &idx, &d2);
                        if (idx.size() < 3) continue;
                        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
                        for (std::uint32_t j : idx) mean += points[j];
                        mean /= static_cast<double>(idx.size());
                        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
                        for (std::uint32_t j : idx) {
                          const Eigen::Vector3d d = points[j] - mean;
                          cov += d * d.transpose();
                        }
                        if (!(cov.trace() > 0.0)) continue;
                        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
                        Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();  // smallest
                        if (!n.allFinite()) continue;
                        if (n.dot(towards - points[i]) < 0.0) n = -n;
                        out.normals[i] = n;
                        valid[i] = 1;
                      }
                    });
  out.valid.assign(valid.begin(), valid.end());
  return out;
}

}  // namespace tactile::eval::detail
