#include "spatial_order.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <limits>
#include <utility>

namespace tactile::geom::detail {
namespace {

// Spreads the low 21 bits of x apart so that two zero bits follow each (Morton coding).
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffu;
  x = (x | x << 16) & 0x1f0000ff0000ffu;
  x = (x | x << 8) & 0x100f00f00f00f00fu;
  x = (x | x << 4) & 0x10c30c30c30c30c3u;
  x = (x | x << 2) & 0x1249249249249249u;
  return x;
}

}  // namespace

// Queries in this order touch the same BVH nodes and triangles one after the other (cache
// reuse), and each can start from the previous answer; results never depend on the order.
std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& points) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // One cell size on all three axes (the largest extent), so that the curve's steps are
  // cubes: per-axis scaling would stretch a flat set's thin axis over as many cells as its
  // long ones, and consecutive points would then lie in long thin slabs.
  const double cells = (1 << 21) - 1;
  const double extent = std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        std::uint64_t key = 0;
                        for (int k = 0; k < 3; ++k) {
                          const double cell = (points[i][k] - lo[k]) / extent * cells;
                          key |= spread_bits(static_cast<std::uint64_t>(cell)) << k;
                        }
                        keyed[i] = {key, static_cast<std::uint32_t>(i)};
                      }
                    });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(points.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace tactile::geom::detail
