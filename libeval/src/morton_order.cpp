#include "morton_order.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "huge_pages.hpp"

namespace tactile::eval::detail {
namespace {

constexpr int kGridBits = 21;
constexpr int kRadixBits = 11;
constexpr std::size_t kBuckets = std::size_t{1} << kRadixBits;

}  // namespace

// 11 bits a pass (2048 buckets keep the scatter in cache); passes where every key has the
// same digit are skipped.
void radix_sort_by_key(std::vector<MortonCode>& codes) {
  if (codes.empty()) return;
  std::vector<MortonCode> buffer;
  assign_on_huge_pages(buffer, codes.size(), MortonCode{});
  std::vector<std::size_t> offsets(kBuckets);
  for (int shift = 0; shift < 64; shift += kRadixBits) {
    std::fill(offsets.begin(), offsets.end(), 0);
    for (const MortonCode& c : codes) ++offsets[(c.first >> shift) & (kBuckets - 1)];
    if (offsets[(codes[0].first >> shift) & (kBuckets - 1)] == codes.size()) continue;
    std::size_t total = 0;
    for (std::size_t& o : offsets) {
      const std::size_t count = o;
      o = total;
      total += count;
    }
    for (const MortonCode& c : codes) buffer[offsets[(c.first >> shift) & (kBuckets - 1)]++] = c;
    codes.swap(buffer);
  }
}

std::uint64_t spread_bits_3d(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

std::vector<MortonCode> sorted_morton_codes(const std::vector<Eigen::Vector3d>& points,
                                            int bits_per_axis) {
  const std::size_t n = points.size();
  std::vector<MortonCode> codes;
  if (n == 0) return codes;
  assign_on_huge_pages(codes, n, MortonCode{});
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  const double last_cell = static_cast<double>((1 << std::clamp(bits_per_axis, 1, kGridBits)) - 1);
  const double scale = extent > 0 ? last_cell / extent : 0.0;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 8192),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          std::uint64_t code = 0;
          for (int d = 0; d < 3; ++d) {
            const double cell = std::floor((points[i][d] - lo[d]) * scale);
            code |= spread_bits_3d(static_cast<std::uint64_t>(std::clamp(cell, 0.0, last_cell)))
                    << d;
          }
          codes[i] = {code, static_cast<std::uint32_t>(i)};
        }
      });
  radix_sort_by_key(codes);
  return codes;
}

std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& points,
                                        int bits_per_axis) {
  const std::vector<MortonCode> codes = sorted_morton_codes(points, bits_per_axis);
  std::vector<std::uint32_t> order;
  assign_on_huge_pages(order, codes.size(), std::uint32_t{0});
  for (std::size_t i = 0; i < codes.size(); ++i) order[i] = codes[i].second;
  return order;
}

}  // namespace tactile::eval::detail
