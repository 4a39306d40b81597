#pragma once
// Iterative closest point registration of a compared point set onto a reference cloud,
// with CloudCompare's options (max iterations, RMS-decrease stop, final overlap, random
// sampling limit, scale, rotation/translation locks) but without its default subsampling
// bias, plus point-to-plane and robust losses. Maths, option mapping and limits:
// doc/alignment.md.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct IcpOptions {
  // PointToPoint: minimise sum w |M c - q|^2, solved in closed form each iteration
  // (weighted Umeyama/Horn). PointToPlane: minimise sum w (n_q . (M c - q))^2, solved by
  // one linearised (small-angle) Gauss-Newton step per iteration; converges in far fewer
  // iterations on smooth surfaces. q is the closest reference point, n_q its normal.
  enum Kind { PointToPoint, PointToPlane } kind = PointToPlane;
  // Transform updates at most (CloudCompare -ITER). 0 evaluates the initial pose only.
  int max_iterations = 50;
  // Stop when the objective's RMS equivalent sqrt(2 sum rho(r) / kept) (for L2 the RMS of
  // the residual being minimised, over the kept pairs) decreases by less than this
  // between two iterations, in mm: CloudCompare's absolute criterion (-MIN_ERROR_DIFF).
  // An increase also stops; the best pose seen is returned.
  double rms_decrease = 1e-6;
  // Fraction (0, 1] of the sampled compared points kept each iteration, the closest ones
  // (trimmed ICP): CloudCompare's "final overlap" (-OVERLAP p, as p / 100).
  double final_overlap = 1.0;
  // 0: use every compared point (default: no subsampling bias). > 0: a deterministic
  // random subset of this many compared points (seeded by `seed`), CloudCompare's
  // -RANDOM_SAMPLING_LIMIT. The reference is never subsampled.
  std::size_t sampling_limit = 0;
  // Also estimate an isotropic scale (similarity ICP, CloudCompare -ADJUST_SCALE).
  bool adjust_scale = false;
  // Locks remove a parameter from the solve. Rotations are about the reference-frame
  // axes through the current centroid of the compared points; a locked translation keeps
  // that centroid's coordinate. Locking two rotation axes confines the rotation to the
  // third (CloudCompare's SKIP_RYZ/SKIP_RXZ/SKIP_RXY); locking all three keeps the
  // initial rotation. Any lock makes point-to-point use the linearised solve.
  bool lock_rx = false, lock_ry = false, lock_rz = false;
  bool lock_tx = false, lock_ty = false, lock_tz = false;
  // Robust loss by iteratively reweighted least squares: weights from the residuals of
  // the current iteration, with the fixed scale loss_scale_mm (Huber's k, Tukey's c).
  enum Loss { L2, Huber, Tukey } loss = L2;
  double loss_scale_mm = 1.0;
  int threads = 0;         // 0: all cores (TBB default); n > 0: at most n threads
  std::uint64_t seed = 1;  // for sampling_limit
  // Pairs farther apart than this (mm) are dropped before trimming.
  double max_correspondence_mm = std::numeric_limits<double>::infinity();
};

// "point", "plane" <-> IcpOptions::Kind; "l2", "huber", "tukey" <-> IcpOptions::Loss. The
// parsers throw InputError(where, "unknown ICP kind 'X' (valid: point, plane)") and the like.
IcpOptions::Kind parse_icp_kind(const std::string& name, const std::string& where = "--icp-kind");
const char* to_string(IcpOptions::Kind kind);
std::vector<std::string> icp_kind_names();
IcpOptions::Loss parse_icp_loss(const std::string& name, const std::string& where = "--icp-loss");
const char* to_string(IcpOptions::Loss loss);
std::vector<std::string> icp_loss_names();

// Registers `compared` (mm) onto `reference`, starting from `initial` (compared ->
// reference; a rigid or similarity matrix). Closest points come from a k-d tree built
// once on the reference. Point-to-plane uses reference.normals when present (the sign does
// not matter), else estimates them by PCA of the 10 nearest neighbours.
// Returns matrix (compared -> reference), scale, rms_mm (point-to-point RMS over the kept
// pairs at the returned pose), iterations, method "icp point-to-point" or "icp
// point-to-plane", converged (the RMS criterion was met before max_iterations), overlap
// (kept / sampled compared points). residuals_mm stays empty (use the distance module
// for per-point values). The same inputs and options give the same bits whatever the
// thread count.
// Throws InputError("ICP", reason) for an empty or non-finite compared set, a reference
// with fewer than 3 points, a non-finite point or normal, normals not one per point,
// more than 2^32 - 2 points, an option out of range (max_iterations < 0, rms_decrease
// < 0, final_overlap outside (0, 1], loss_scale_mm or max_correspondence_mm <= 0,
// threads < 0), an initial matrix that is not a similarity (decompose_similarity), or
// fewer than 3 pairs within max_correspondence_mm at the initial pose.
AlignmentResult icp(const std::vector<Eigen::Vector3d>& compared, const geom::PointCloud& reference,
                    const Eigen::Matrix4d& initial, const IcpOptions& options = {});

}  // namespace tactile::eval
