#include "morton_order.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval::detail {
namespace {

constexpr int kGridBits = 21;
constexpr int kMaxOrderBits = 7;  // morton_order: at most 2^21 cells (a 16 MB histogram)
constexpr int kRadixBits = 11;
constexpr std::size_t kBuckets = std::size_t{1} << kRadixBits;

}  // namespace

// 11 bits a pass (2048 buckets keep the scatter in cache); passes where every key has the
// same digit are skipped.
void radix_sort_by_key(std::vector<MortonCode>& codes) {
  if (codes.empty()) return;
  std::vector<MortonCode> buffer;
  geom::detail::assign_on_huge_pages(buffer, codes.size(), MortonCode{});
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

namespace {

// The grid of a Morton order: minimum corner, cells per mm, index of the last cell.
struct MortonFrame {
  Eigen::Vector3d lo;
  double scale;
  double last_cell;
};

// The Morton code of point p on the frame's grid.
std::uint64_t morton_code(const Eigen::Vector3d& p, const MortonFrame& f) {
  std::uint64_t code = 0;
  for (int d = 0; d < 3; ++d) {
    const double cell = std::floor((p[d] - f.lo[d]) * f.scale);
    code |= spread_bits_3d(static_cast<std::uint64_t>(std::clamp(cell, 0.0, f.last_cell))) << d;
  }
  return code;
}

MortonFrame morton_frame(const std::vector<Eigen::Vector3d>& points, int bits_per_axis) {
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  const double last_cell = static_cast<double>((1 << std::clamp(bits_per_axis, 1, kGridBits)) - 1);
  return {lo, extent > 0 ? last_cell / extent : 0.0, last_cell};
}

}  // namespace

std::vector<MortonCode> sorted_morton_codes(const std::vector<Eigen::Vector3d>& points,
                                            int bits_per_axis) {
  const std::size_t n = points.size();
  std::vector<MortonCode> codes;
  if (n == 0) return codes;
  geom::detail::assign_on_huge_pages(codes, n, MortonCode{});
  const MortonFrame f = morton_frame(points, bits_per_axis);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        codes[i] = {morton_code(points[i], f), static_cast<std::uint32_t>(i)};
                      }
                    });
  radix_sort_by_key(codes);
  return codes;
}

// A counting sort by Morton cell: one histogram pass and one scatter (10M points: 80 MB
// for the cells and the order and a 16 MB histogram, where the radix sort of 16-byte
// (code, index) pairs needed 320 MB). The grid has about four points a cell for a volume;
// a scanned surface fills only ~4^b of the 8^b cells, so its cells hold more, visited in
// index order (sorting inside the cells too was measured: no gain for C2M, slower C2C).
std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& points,
                                        int bits_per_axis) {
  const std::size_t n = points.size();
  std::vector<std::uint32_t> order;
  if (n == 0) return order;
  int bits = 1;
  while (bits < std::min(bits_per_axis, kMaxOrderBits) && (std::size_t{1} << (3 * bits)) * 4 < n)
    ++bits;
  const MortonFrame coarse = morton_frame(points, bits);
  std::vector<std::uint32_t> cell;  // 3 x 7 bits at most
  geom::detail::assign_on_huge_pages(cell, n, std::uint32_t{0});
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        cell[i] = static_cast<std::uint32_t>(morton_code(points[i], coarse));
                      }
                    });
  // Next slot of cell c. 32 bits suffice (the order holds 32-bit indices) and halve the
  // histogram's fresh memory (2^21 cells: 8 MB instead of 16 MB).
  std::vector<std::uint32_t> next =
      geom::detail::huge_vector((std::size_t{1} << (3 * bits)) + 1, std::uint32_t{0});
  for (const std::uint32_t c : cell) ++next[c + 1];
  for (std::size_t c = 1; c < next.size(); ++c) next[c] += next[c - 1];
  geom::detail::assign_on_huge_pages(order, n, std::uint32_t{0});
  for (std::size_t i = 0; i < n; ++i) order[next[cell[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

}  // namespace tactile::eval::detail
