#include "triangle_block.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "float_rounding.hpp"

namespace tactile::geom::detail {
namespace {

using Eigen::Vector3d;

// Below this squared sine of the angle at the first vertex, or outside float's comfortable
// range, a triangle's float bound is not trusted: such lanes always get the exact test.
constexpr double kNeedleSine2 = 1e-12;

bool float_bound_trusted(const Vector3d& e0, const Vector3d& e1, const Vector3d& n) {
  const double e00 = e0.squaredNorm(), e11 = e1.squaredNorm(), nn = n.squaredNorm();
  const auto in_float_range = [](double v) { return v > 1e-30 && v < 1e30; };
  return in_float_range(e00) && in_float_range(e11) && in_float_range(nn) &&
         nn > kNeedleSine2 * e00 * e11;
}

// Lane k of the block's float arrays.
void put(float* x, float* y, float* z, int k, const Vector3d& v) {
  x[k] = static_cast<float>(v.x());
  y[k] = static_cast<float>(v.y());
  z[k] = static_cast<float>(v.z());
}

void fill_lane(const std::array<Vector3d, 3>& c, const Vector3d& origin, bool used, int k,
               TriangleBlock& block) {
  const Vector3d e0 = c[1] - c[0], e1 = c[2] - c[0];
  const Vector3d n = e0.cross(e1);
  const bool trusted = used && float_bound_trusted(e0, e1, n);
  block.always_exact[k] = used && !trusted ? 1 : 0;
  block.weight[k] = trusted ? 1.0f : 0.0f;
  // Untrusted lanes get a harmless right triangle, so that the float code never divides
  // by zero (their bound is ignored: screen_block keeps them for the exact test).
  const Vector3d e0_safe = trusted ? e0 : Vector3d::UnitX();
  const Vector3d e1_safe = trusted ? e1 : Vector3d::UnitY();
  put(block.ax, block.ay, block.az, k, c[0] - origin);
  put(block.e0x, block.e0y, block.e0z, k, e0_safe);
  put(block.e1x, block.e1y, block.e1z, k, e1_safe);
  put(block.nx, block.ny, block.nz, k, trusted ? n.normalized() : Vector3d::UnitZ());
}

void fill_block(const IndexedTriangles& geometry, const std::uint32_t* ids, int count,
                TriangleBlock& block) {
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d hi = -lo;
  for (int k = 0; k < count; ++k) {
    for (const Vector3d& v : geometry.corners(ids[k])) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  const Vector3d origin = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {
    block.origin[i] = origin[i];
    block.lo[i] = round_down_to_float(lo[i]);
    block.hi[i] = round_up_to_float(hi[i]);
  }
  block.extent = (hi - origin).cwiseMax(origin - lo).maxCoeff();
  block.used_mask = static_cast<std::uint8_t>((1u << count) - 1u);
  for (int k = 0; k < kBlockLanes; ++k) {
    const bool used = k < count;
    block.id[k] = used ? static_cast<std::int32_t>(ids[k]) : -1;
    fill_lane(geometry.corners(used ? ids[k] : ids[0]), origin, used, k, block);
  }
}

// A triangle's centroid (float: it only decides the grouping) and index.
struct Centroid {
  float c[3];
  std::uint32_t id;
};

// Orders items[0, n) so that every run of kBlockLanes consecutive triangles is compact: the
// set is halved at the median centroid along its longest axis, the halves' sizes kept
// multiples of kBlockLanes, until a part fits one block (a kd-tree's leaves, in order).
// Ties in the median go by index, so the blocks do not depend on the thread count.
void split_into_blocks(Centroid* items, std::size_t n) {
  if (n <= static_cast<std::size_t>(kBlockLanes)) return;
  float lo[3], hi[3];
  for (int i = 0; i < 3; ++i) lo[i] = hi[i] = items[0].c[i];
  for (std::size_t k = 1; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], items[k].c[i]);
      hi[i] = std::max(hi[i], items[k].c[i]);
    }
  }
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (hi[i] - lo[i] > hi[axis] - lo[axis]) axis = i;
  }
  const std::size_t blocks = (n + kBlockLanes - 1) / kBlockLanes;
  const std::size_t left = (blocks / 2) * kBlockLanes;
  std::nth_element(items, items + left, items + n, [axis](const Centroid& a, const Centroid& b) {
    return a.c[axis] < b.c[axis] || (a.c[axis] == b.c[axis] && a.id < b.id);
  });
  if (n > 4096) {
    tbb::parallel_invoke([&] { split_into_blocks(items, left); },
                         [&] { split_into_blocks(items + left, n - left); });
  } else {
    split_into_blocks(items, left);
    split_into_blocks(items + left, n - left);
  }
}

}  // namespace

std::vector<TriangleBlock> build_triangle_blocks(const IndexedTriangles& geometry) {
  std::vector<Centroid> items(geometry.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, geometry.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t t = range.begin(); t != range.end(); ++t) {
                        const std::array<Vector3d, 3> c = geometry.corners(t);
                        const Vector3d centroid = (c[0] + c[1] + c[2]) / 3.0;
                        items[t] = {
                            {static_cast<float>(centroid.x()), static_cast<float>(centroid.y()),
                             static_cast<float>(centroid.z())},
                            static_cast<std::uint32_t>(t)};
                      }
                    });
  split_into_blocks(items.data(), items.size());
  std::vector<std::uint32_t> order(items.size());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = items[t].id;
  const std::size_t blocks = (geometry.size() + kBlockLanes - 1) / kBlockLanes;
  std::vector<TriangleBlock> out(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t b = range.begin(); b != range.end(); ++b) {
                        const std::size_t first = b * kBlockLanes;
                        const int count = static_cast<int>(
                            std::min<std::size_t>(kBlockLanes, geometry.size() - first));
                        fill_block(geometry, order.data() + first, count, out[b]);
                      }
                    });
  return out;
}

namespace {

// These helpers take and return 32-byte vectors; they are always inlined into the clones
// of screen_block below, so no call ever passes one, and the compilers' note that such a
// call would pass them differently with and without AVX (-Wpsabi) does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
// Eight floats as one value (GCC / Clang vector extension): the arithmetic below runs on all
// lanes at once, in one AVX register or two SSE registers.
using Lanes = float __attribute__((vector_size(4 * kBlockLanes)));

[[gnu::always_inline]] inline Lanes load(const float* x) {
  Lanes v;
  std::memcpy(&v, x, sizeof v);
  return v;
}

[[gnu::always_inline]] inline Lanes clamp01(Lanes t) {
  const Lanes zero = {}, one = zero + 1.0f;
  t = t < zero ? zero : t;
  return t > one ? one : t;
}

[[gnu::always_inline]] inline Lanes min2(Lanes a, Lanes b) { return b < a ? b : a; }

// The least of the eight lanes, and the OR of eight lane masks, by halving shuffles
// (__builtin_shufflevector: GCC >= 12 and Clang both have it; GCC's __builtin_shuffle is
// GCC's alone, and the fuzz build uses Clang).
using LaneBits = std::int32_t __attribute__((vector_size(4 * kBlockLanes)));
static_assert(kBlockLanes == 8, "the shuffles below are written for eight lanes");

[[gnu::always_inline]] inline float horizontal_min(Lanes v) {
  v = min2(v, __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3));
  v = min2(v, __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5));
  v = min2(v, __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6));
  return v[0];
}

[[gnu::always_inline]] inline unsigned horizontal_or(LaneBits v) {
  v |= __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3);
  v |= __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5);
  v |= __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6);
  return static_cast<unsigned>(v[0]);
}

[[gnu::always_inline]] inline Lanes dot(Lanes ax, Lanes ay, Lanes az, Lanes bx, Lanes by,
                                        Lanes bz) {
  return ax * bx + ay * by + az * bz;
}

// (a x b) . n
[[gnu::always_inline]] inline Lanes triple(Lanes ax, Lanes ay, Lanes az, Lanes bx, Lanes by,
                                           Lanes bz, Lanes nx, Lanes ny, Lanes nz) {
  return (ay * bz - az * by) * nx + (az * bx - ax * bz) * ny + (ax * by - ay * bx) * nz;
}

// The float squared distance to each triangle: to its plane when p projects inside it,
// else the least to its three edges (as segments). Near an edge's boundary plane the inside
// test may go either way in float; both answers agree there to second order, so the slack
// below still holds.
[[gnu::always_inline]] inline Lanes distances2(const TriangleBlock& b, const Eigen::Vector3d& p) {
  const Lanes zero = {};
  const Lanes qx = static_cast<float>(p.x() - b.origin[0]) - load(b.ax);  // p - a
  const Lanes qy = static_cast<float>(p.y() - b.origin[1]) - load(b.ay);
  const Lanes qz = static_cast<float>(p.z() - b.origin[2]) - load(b.az);
  const Lanes e0x = load(b.e0x), e0y = load(b.e0y), e0z = load(b.e0z);  // b - a
  const Lanes e1x = load(b.e1x), e1y = load(b.e1y), e1z = load(b.e1z);  // c - a
  const Lanes fx = e1x - e0x, fy = e1y - e0y, fz = e1z - e0z;           // c - b
  const Lanes nx = load(b.nx), ny = load(b.ny), nz = load(b.nz);        // unit normal
  const Lanes rx = qx - e0x, ry = qy - e0y, rz = qz - e0z;              // p - b
  const Lanes s = dot(qx, qy, qz, nx, ny, nz);                          // to the plane
  // Inside: (edge x (p - edge start)) . n >= 0 for the three directed edges; for c -> a,
  // from a: (-e1) x (p - c) . n = (q x e1) . n.
  const auto inside = (triple(e0x, e0y, e0z, qx, qy, qz, nx, ny, nz) >= zero) &
                      (triple(fx, fy, fz, rx, ry, rz, nx, ny, nz) >= zero) &
                      (triple(qx, qy, qz, e1x, e1y, e1z, nx, ny, nz) >= zero);
  // The edges as segments: a + t e0, b + t f, a + t e1.
  const Lanes t0 = clamp01(dot(qx, qy, qz, e0x, e0y, e0z) / dot(e0x, e0y, e0z, e0x, e0y, e0z));
  const Lanes t1 = clamp01(dot(rx, ry, rz, fx, fy, fz) / dot(fx, fy, fz, fx, fy, fz));
  const Lanes t2 = clamp01(dot(qx, qy, qz, e1x, e1y, e1z) / dot(e1x, e1y, e1z, e1x, e1y, e1z));
  const Lanes d0x = qx - t0 * e0x, d0y = qy - t0 * e0y, d0z = qz - t0 * e0z;
  const Lanes d1x = rx - t1 * fx, d1y = ry - t1 * fy, d1z = rz - t1 * fz;
  const Lanes d2x = qx - t2 * e1x, d2y = qy - t2 * e1y, d2z = qz - t2 * e1z;
  const Lanes edge =
      min2(min2(dot(d0x, d0y, d0z, d0x, d0y, d0z), dot(d1x, d1y, d1z, d1x, d1y, d1z)),
           dot(d2x, d2y, d2z, d2x, d2y, d2z));
  return inside ? s * s : edge;
}

}  // namespace

// Compiled for AVX2 too (picked at run time), so that the eight lanes are one register.
// GCC only: Clang (the fuzz build's compiler) rejects the 32-byte vectors the inlined
// helpers above take once the clones' targets differ from theirs, so under Clang the one
// default (SSE) version is built; the results are the same, only slower.
#if defined(__GNUC__) && !defined(__clang__)
#define TACTILE_SCREEN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TACTILE_SCREEN_CLONES
#endif
TACTILE_SCREEN_CLONES unsigned screen_block(const TriangleBlock& b, const Eigen::Vector3d& p,
                                            double cull2, double* upper2,
                                            float lower2[kBlockLanes]) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const Lanes zero = {};
  const Lanes d2 = distances2(b, p);
  const float slack = round_up_to_float(block_distance2_slack(b, p));
  // A non-finite float distance (which the input checks should rule out) gets the exact
  // test as an untrusted lane would.
  const auto trusted = (load(b.weight) > zero) & (d2 < zero + kInf);
  const Lanes lower = trusted ? d2 - slack : zero - kInf;
  const Lanes upper = trusted ? d2 + slack : zero + kInf;
  const float least = horizontal_min(upper);
  if (static_cast<double>(least) < *upper2) *upper2 = static_cast<double>(least);
  const float threshold = round_up_to_float(std::min(*upper2, cull2));
  const LaneBits bit = {1, 2, 4, 8, 16, 32, 64, 128};
  const unsigned mask = horizontal_or((lower <= threshold) & bit);
  std::memcpy(lower2, &lower, sizeof lower);
  return mask & b.used_mask;
}

// Rounding budget of distances2, with u = 2^-24 and L = sqrt(3) (|p - origin|_inf +
// 3 extent), which bounds |p - a| + |edges| for every lane: converting p - origin, the
// vertices, edges and normal to float moves each by at most a few u L; the plane and
// segment distances are then squares of O(L) terms a handful of operations later, off by
// at most about 40 u L^2; a wrong inside test near an edge's boundary plane changes the
// value by the square of a rounding-sized distance. L^2 / 65536 = 256 u L^2 leaves a factor
// of six on top.
double block_distance2_slack(const TriangleBlock& b, const Eigen::Vector3d& p) {
  const double q = std::max({std::abs(p.x() - b.origin[0]), std::abs(p.y() - b.origin[1]),
                             std::abs(p.z() - b.origin[2])});
  const double l = std::sqrt(3.0) * (q + 3.0 * b.extent);
  return l * l / 65536.0;
}

}  // namespace tactile::geom::detail
