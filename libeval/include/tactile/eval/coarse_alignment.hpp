#pragma once
// Automatic coarse alignment, which replaces the thesis' manual "point pairs picking"
// step: two strategies are tried and the better one kept, then ICP refines it.
//   (a) centroids and principal axes, with the 24 proper rotations that map one set of
//       axes onto the other (sign and order of the axes are not determined by PCA);
//   (b) FPFH features on voxel-downsampled clouds matched by RANSAC with pre-rejection
//       (Rusu et al. 2009, Buch et al. 2013; our own code, libeval/src/fpfh.hpp and
//       ransac_prerejective.hpp).
// Every candidate pose gets a quick screening ICP (point-to-plane, trimmed to `overlap`);
// the best three continue with a short ICP, and the lowest trimmed RMS wins.
// Details, the derived voxel size and the limits (symmetric shapes): doc/alignment.md.
#include <cstdint>

#include "tactile/eval/icp.hpp"
#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct CoarseOptions {
  bool try_principal_axes = true;  // strategy (a)
  bool try_features = true;        // strategy (b)
  // Voxel edge for the feature strategy (mm); 0 derives it from the reference, whose
  // median nearest-neighbour spacing s and size n give v = s * max(1, sqrt(n / 300)):
  // about 300 keypoints on the reference.
  double voxel_mm = 0.0;
  // FPFH radius (mm); 0 = 5 voxels. Normals for FPFH use a radius of 2 voxels.
  double feature_radius_mm = 0.0;
  int ransac_iterations = 2000;  // RANSAC iterations (all are run)
  // Fraction of compared points that have a counterpart in the reference: the short
  // ICPs keep this closest fraction (trimmed ICP) when scoring. 1 when the compared data
  // lie wholly on the reference (a reconstruction against its STL); lower it for two
  // partially overlapping scans.
  double overlap = 1.0;
  int refine_iterations = 30;                // short ICP of the best three candidates
  std::size_t refine_sampling_limit = 1000;  // compared points used by that short ICP
  int threads = 0;                           // 0: all cores
  std::uint64_t seed = 1;                    // sampling and RANSAC
};

// Coarse pose of `compared` in the reference frame (mm), without a starting guess.
// Returns the best candidate after its short ICP: matrix (compared -> reference), rms_mm
// and overlap of that short ICP on the sampled points, iterations, and method naming the
// winning strategy, e.g. "coarse: principal axes 7/24" or "coarse: fpfh + ransac".
// Deterministic for a given seed (both strategies are seeded).
// Throws InputError("coarse alignment", reason) when a cloud has fewer than 3 points or
// a non-finite coordinate, both strategies are switched off, an option is out of range
// (overlap outside (0, 1], voxel_mm or feature_radius_mm < 0, ransac_iterations < 1,
// refine_iterations < 0, threads < 0), or no strategy produced a candidate.
AlignmentResult coarse_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                             const CoarseOptions& options = {});

// The coarse stage, then a full ICP with `icp_options` from each of its (up to three)
// refined hypotheses, sharing one k-d tree of the reference. The hypotheses are scored
// alike, by the RMS distance of the closest `overlap` fraction of a sample of compared
// points; the lowest wins (poses that flip the normals last). Hypotheses that score within
// 5 % of the winner at a clearly different pose are counted in tied_hypotheses (the
// periodic ambiguity of surface 5, doc/alignment.md). Returns the winner's ICP result,
// with method "auto (coarse: <strategy>) + icp point-to-plane" (or point-to-point).
// Throws as coarse_align and icp do.
AlignmentResult auto_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                           const CoarseOptions& coarse_options = {},
                           const IcpOptions& icp_options = {});

}  // namespace tactile::eval
