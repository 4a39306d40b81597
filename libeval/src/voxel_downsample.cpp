#include "voxel_downsample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace tactile::eval::detail {

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points,
                                              double leaf) {
  using Key = std::array<std::int64_t, 3>;  // (z, y, x) voxel indices: sorts z first
  // Indices beyond +-2^62 (a leaf tiny for the extent, or 0) cannot be represented: the
  // cloud is returned as it is, as PCL's VoxelGrid does.
  constexpr double kMaxIndex = 4611686018427387904.0;  // 2^62
  std::vector<Key> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double index = std::floor(points[i][a] / leaf);
      if (!(std::abs(index) < kMaxIndex)) return points;
      keys[i][2 - a] = static_cast<std::int64_t>(index);
    }
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Stable: within a voxel the points keep their input order, so the sum repeats exactly.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<Eigen::Vector3d> out;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (end < order.size() && keys[order[end]] == keys[order[begin]])
      sum += points[order[end++]];
    out.push_back(sum / static_cast<double>(end - begin));
    begin = end;
  }
  return out;
}

}  // namespace tactile::eval::detail
