#pragma once
// The thesis' own octree metrics (Section 4.1.8, Eqs 4.18-4.22), reported as
// `thesis_octree`. They are NOT what CloudCompare prints (CloudCompare reports the mean and
// std of per-point distances, see distance_stats.hpp); doc/metrics.md compares the two.
//
// What the thesis says, equation by equation, with A the compared (reconstructed) set and B
// the reference set (the original surface's cloud, or points of the original mesh):
//   4.18  H(A, B) = max{h(A, B), h(B, A)}                     (symmetric Hausdorff)
//   4.19  h(A, B) = max_{a in A} min_{b in B} |a - b|         (directed Hausdorff)
//   Both sets are partitioned by one octree; A_i, B_i are the points of A and B in cell i.
//   In each cell a pair (a_i in A_i, b_i in B_i) realises H(A_i, B_i).
//   4.20  u_i = (b_i - a_i) / |b_i - a_i|,  CC_i = H(A_i, B_i) u_i,
//         CC = | sum_{i=1..k} CC_i / k |                      (C/C: norm of the mean vector)
//   4.21  uCM_i = H(A_i, B_i),  uCM = sum_{i=1..k} uCM_i / k  (unsigned C/M: mean of values)
//   4.22  sCM = | sum_{i=1..k} H(A_i, B_i) n_i / k |          (signed C/M), n_i the unit
//         normal of the mesh at b_i.
//
// Interpretations we had to make (the text leaves them open):
//   - k counts the cells that hold points of BOTH sets: a cell with only one of them has no
//     Hausdorff distance. Cells with one set only are counted apart (compared_only_cells,
//     reference_only_cells), not averaged.
//   - The mesh enters as points on it (B = samples of the reference mesh, given by the
//     caller); the same per-cell H(A_i, B_i) then gives 4.20 and 4.21, as in the thesis where
//     C/C and C/M use the same partition.
//   - The realising pair: if h(A_i, B_i) >= h(B_i, A_i), a_i is the point of A_i farthest
//     from B_i and b_i its nearest point in B_i; otherwise b_i is the point of B_i farthest
//     from A_i and a_i its nearest point in A_i. Ties: lowest index. CC_i = b_i - a_i (a zero
//     vector when H = 0).
//   - n_i (4.22) is the reference normal at b_i: given per reference point, or, for a mesh,
//     the angle-weighted pseudo-normal of the mesh feature closest to b_i (the face normal
//     for a sample inside a face). Taken literally, 4.22 multiplies the non-negative
//     H(A_i, B_i) by n_i without looking at the side of a_i, so it carries no sign and
//     cancels on closed or curved surfaces (e.g. ~0 on a sphere); we implement it as
//     written and report the mean vector as well.
//   - The octree: the bounding box of A and B together, made cubic and enlarged by 1% about
//     its centre (as CloudCompare's octrees); at level L its side is split into 2^L cells,
//     cell = floor((p - min) / cell_size) per axis. Cells are visited in Morton order and
//     every sum is compensated, so the result is deterministic.
//   - The default level is CloudCompare's "best level" for comparing two octrees
//     (DgmOctree::findBestLevelForComparisonWithOctree, which the thesis relied on: "the
//     octree level is automatically specified by CloudCompare"): the level L in
//     1..maxLevel-1 minimising |A| |B| / cells_B(L) / 1000 + (cells of A not in B)(L), first
//     minimum on ties; maxLevel = 5 when a set has fewer than 16 points, 10 when both have
//     fewer than 2,000,000, else 21. CloudCompare uses that level for speed only; here it
//     also sets the partition of the metric.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::eval {

struct ThesisOctreeOptions {
  int level = 0;    // 1..21; 0 = CloudCompare's best level (above)
  int threads = 0;  // TBB threads; 0 = all
};

struct ThesisOctreeMetrics {
  double c2c = 0.0;           // Eq 4.20, mm
  double c2m_unsigned = 0.0;  // Eq 4.21, mm
  double c2m_signed = 0.0;    // Eq 4.22, mm (0 when no reference normals were given)
  int level = 0;              // octree level used
  std::size_t cells = 0;      // k: cells holding points of both sets
  std::size_t compared_only_cells = 0;
  std::size_t reference_only_cells = 0;
  Eigen::Vector3d c2c_vector = Eigen::Vector3d::Zero();         // sum CC_i / k (4.20)
  Eigen::Vector3d c2m_signed_vector = Eigen::Vector3d::Zero();  // sum H_i n_i / k (4.22)
};

// Metrics of `compared` against reference points. `reference_normals`: empty (then
// c2m_signed = 0) or one unit normal per reference point. Throws InputError("thesis_octree",
// ...) for an empty set, a non-finite coordinate, a normals count that differs from the
// points count, a level outside 0..21 or threads < 0.
ThesisOctreeMetrics thesis_octree_metrics(const std::vector<Eigen::Vector3d>& compared,
                                          const std::vector<Eigen::Vector3d>& reference,
                                          const std::vector<Eigen::Vector3d>& reference_normals,
                                          const ThesisOctreeOptions& options = {});

// Metrics of `compared` against a reference mesh given through `reference_samples` (points
// on it); n_i from the mesh's pseudo-normals at b_i. Throws as above, and the InputErrors
// of an invalid mesh.
ThesisOctreeMetrics thesis_octree_metrics(const std::vector<Eigen::Vector3d>& compared,
                                          const geom::Mesh& reference,
                                          const std::vector<Eigen::Vector3d>& reference_samples,
                                          const ThesisOctreeOptions& options = {});

// CloudCompare's best octree level for comparing `compared` with `reference` (above).
// Throws InputError("thesis_octree", ...) for an empty set or a non-finite coordinate.
int cloudcompare_best_level(const std::vector<Eigen::Vector3d>& compared,
                            const std::vector<Eigen::Vector3d>& reference);

}  // namespace tactile::eval
