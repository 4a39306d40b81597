#pragma once
// Triangles in spatially compact blocks of eight (the leaves of a median-split kd-tree), with a
// float copy of each for a cheap eight-at-once lower bound on the point-triangle distance
// (MeshQuery's closest-point index, doc/mesh_query.md "Closest points"). The bound only decides
// which triangles get the exact double test; it never becomes an answer.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "indexed_triangles.hpp"

namespace tactile::geom::detail {

constexpr int kBlockLanes = 8;

// Eight triangles (fewer in a mesh's last block: the empty lanes have id -1), their
// vertices relative to the block's origin in float, so that the float arithmetic works
// on millimetres around the block and not on the magnitude of the coordinates.
struct alignas(32) TriangleBlock {
  // a: first vertex - origin; e0 = b - a, e1 = c - a (differences taken in double),
  // n = unit(e0 x e1).
  float ax[kBlockLanes], ay[kBlockLanes], az[kBlockLanes];
  float e0x[kBlockLanes], e0y[kBlockLanes], e0z[kBlockLanes];
  float e1x[kBlockLanes], e1y[kBlockLanes], e1z[kBlockLanes];
  float nx[kBlockLanes], ny[kBlockLanes], nz[kBlockLanes];
  float weight[kBlockLanes];     // 1 for a trusted lane, 0 for the empty and always_exact ones
  std::uint8_t used_mask;        // bit k: lane k holds a triangle
  std::int32_t id[kBlockLanes];  // the mesh's triangle index; -1: empty lane
  // Lanes whose float bound is not trusted (zero-area or needle triangles, where the
  // edge and normal directions in float lose their meaning): always tested exactly.
  std::uint8_t always_exact[kBlockLanes];
  double origin[3];
  double extent;       // largest |vertex - origin| coordinate over the block's triangles
  float lo[3], hi[3];  // float box of the block's triangles, rounded outwards
};

// Blocks of eight triangles, each compact in space (median splits of the centroids).
std::vector<TriangleBlock> build_triangle_blocks(const IndexedTriangles& geometry);

// The lanes of a block that may hold the triangle closest to p, from float distances each
// within block_distance2_slack of the exact squared distance. First lowers *upper2 (an upper
// bound of the squared answer, +inf for none) by the block's own upper bounds; then keeps
// the used lanes whose lower bound is at most min(*upper2, cull2), and the untrusted ones
// (always_exact) in any case. Returns a bit mask (bit k: lane k); lower2[k] is lane k's lower
// bound (-inf for an untrusted lane).
unsigned screen_block(const TriangleBlock& block, const Eigen::Vector3d& p, double cull2,
                      double* upper2, float lower2[kBlockLanes]);

// The rounding budget of the float distances for this p (see the .cpp).
double block_distance2_slack(const TriangleBlock& block, const Eigen::Vector3d& p);

}  // namespace tactile::geom::detail
