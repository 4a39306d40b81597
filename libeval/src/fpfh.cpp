#include "fpfh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace tactile::eval::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Spfh = Fpfh;  // same layout: three 11-bin blocks

}  // namespace

bool pair_features(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1, const Eigen::Vector3d& p2,
                   const Eigen::Vector3d& n2, PairFeatures* out) {
  *out = PairFeatures{};
  const Eigen::Vector3d d12 = p2 - p1;
  const double d = d12.norm();
  if (!(d > 0.0)) return false;
  const Eigen::Vector3d e12 = d12 / d;
  const double c1 = n1.dot(e12);
  const double c2 = n2.dot(e12);
  // Source: the point whose normal is closer to the joining line (larger |cos|).
  const bool first_is_source = std::abs(c1) >= std::abs(c2);
  const Eigen::Vector3d& u = first_is_source ? n1 : n2;
  const Eigen::Vector3d& nt = first_is_source ? n2 : n1;
  const Eigen::Vector3d e = first_is_source ? e12 : Eigen::Vector3d(-e12);
  const Eigen::Vector3d v_raw = e.cross(u);
  const double v_norm = v_raw.norm();
  if (!(v_norm > 0.0)) return false;
  const Eigen::Vector3d v = v_raw / v_norm;
  const Eigen::Vector3d w = u.cross(v);
  out->alpha = v.dot(nt);
  out->phi = u.dot(e);
  out->theta = std::atan2(w.dot(nt), u.dot(nt));
  out->distance = d;
  return true;
}

int fpfh_bin(double value, double lo, double hi) {
  const int bin = static_cast<int>(std::floor(kFpfhBinsPerFeature * (value - lo) / (hi - lo)));
  return std::clamp(bin, 0, kFpfhBinsPerFeature - 1);
}

std::vector<Fpfh> compute_fpfh(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector3d>& normals, const PointKdTree& tree,
                               double radius) {
  const std::size_t n = points.size();
  std::vector<Spfh> spfh(n);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& range) {
        std::vector<std::uint32_t> idx;
        std::vector<double> d2;
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          Spfh& h = spfh[i];
          h.fill(0.0);
          tree.within_radius(points[i], radius, &idx, &d2);
          if (idx.size() < 2) continue;
          const double increment = kFpfhBlockSum / static_cast<double>(idx.size() - 1);
          for (std::uint32_t j : idx) {
            if (j == i) continue;
            PairFeatures f;
            if (!pair_features(points[i], normals[i], points[j], normals[j], &f)) {
              continue;
            }
            h[fpfh_bin(f.alpha, -1.0, 1.0)] += increment;
            h[kFpfhBinsPerFeature + fpfh_bin(f.phi, -1.0, 1.0)] += increment;
            h[2 * kFpfhBinsPerFeature + fpfh_bin(f.theta, -kPi, kPi)] += increment;
          }
        }
      });
  std::vector<Fpfh> out(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<std::uint32_t> idx;
                      std::vector<double> d2;
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        Fpfh& h = out[i];
                        h.fill(0.0);
                        tree.within_radius(points[i], radius, &idx, &d2);
                        for (std::size_t k = 0; k < idx.size(); ++k) {
                          if (d2[k] == 0.0) continue;  // the point itself (or a duplicate)
                          const double weight = 1.0 / d2[k];
                          const Spfh& s = spfh[idx[k]];
                          for (int b = 0; b < kFpfhBins; ++b) h[b] += weight * s[b];
                        }
                        for (int block = 0; block < 3; ++block) {
                          double* first = h.data() + block * kFpfhBinsPerFeature;
                          double sum = 0.0;
                          for (int b = 0; b < kFpfhBinsPerFeature; ++b) sum += first[b];
                          if (sum == 0.0) continue;
                          const double scale = kFpfhBlockSum / sum;
                          for (int b = 0; b < kFpfhBinsPerFeature; ++b) first[b] *= scale;
                        }
                      }
                    });
  return out;
}

}  // namespace tactile::eval::detail
