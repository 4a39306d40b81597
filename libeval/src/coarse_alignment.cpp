#include "tactile/eval/coarse_alignment.hpp"

#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "alignment_scoring.hpp"
#include "feature_alignment.hpp"
#include "icp_engine.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr char kWhere[] = "coarse alignment";
// Derived voxel: sized so that the reference keeps about this many keypoints (a surface
// sampled at spacing s with n points covers about n s^2, so v = s sqrt(n / target)),
// and never below the spacing. RANSAC's cost grows with the keypoint count, and a few
// hundred keypoints describe an object well enough for a coarse pose.
constexpr double kTargetKeypoints = 300.0;
constexpr double kNormalRadiusVoxels = 2.0;
constexpr double kFeatureRadiusVoxels = 5.0;
constexpr double kRansacInlierVoxels = 2.5;
constexpr std::size_t kSpacingSamples = 2000;
// Screening round of coarse_with_engine.
constexpr int kScreenIterations = 10;
constexpr std::size_t kScreenSamples = 300;
constexpr std::size_t kFinalists = 3;

void check_cloud(const geom::PointCloud& cloud, const char* which) {
  if (cloud.size() < 3) {
    throw InputError(kWhere, std::string("the ") + which + " cloud has fewer than 3 points");
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) {
      throw InputError(kWhere, std::string(which) + " point " + std::to_string(i) +
                                   " has a NaN or infinite coordinate");
    }
  }
}

void validate(const CoarseOptions& o) {
  if (!o.try_principal_axes && !o.try_features) {
    throw InputError(kWhere, "both strategies are switched off");
  }
  if (!(o.overlap > 0.0 && o.overlap <= 1.0)) throw InputError(kWhere, "overlap must be in (0, 1]");
  if (!(o.voxel_mm >= 0.0) || !std::isfinite(o.voxel_mm)) {
    throw InputError(kWhere, "voxel_mm must be a finite number >= 0");
  }
  if (!(o.feature_radius_mm >= 0.0) || !std::isfinite(o.feature_radius_mm)) {
    throw InputError(kWhere, "feature_radius_mm must be a finite number >= 0");
  }
  if (o.ransac_iterations < 1) throw InputError(kWhere, "ransac_iterations must be >= 1");
  if (o.refine_iterations < 0) throw InputError(kWhere, "refine_iterations must be >= 0");
  if (o.threads < 0) throw InputError(kWhere, "threads must be >= 0");
}

// Centroid and principal axes (columns, by decreasing variance, right-handed).
struct PrincipalFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

PrincipalFrame principal_frame(const std::vector<Eigen::Vector3d>& points) {
  PrincipalFrame f;
  for (const Eigen::Vector3d& p : points) f.centroid += p;
  f.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - f.centroid) * (p - f.centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending
  for (int i = 0; i < 3; ++i) f.axes.col(i) = eig.eigenvectors().col(2 - i);
  if (f.axes.determinant() < 0.0) f.axes.col(2) = -f.axes.col(2);
  return f;
}

// The 24 rotations of the cube: signed permutation matrices with determinant +1. PCA
// fixes each axis only up to sign, and up to order when two variances are close, so the
// map from one principal frame to the other is one of these.
std::vector<Eigen::Matrix3d> cube_rotations() {
  std::vector<Eigen::Matrix3d> out;
  std::array<int, 3> perm{0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) m(r, perm[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0.0) out.push_back(m);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

// Median distance from a point to its nearest other point (on a seeded sample).
double median_spacing(const std::vector<Eigen::Vector3d>& points, const detail::PointKdTree& tree,
                      std::uint64_t seed) {
  const std::vector<std::size_t> idx = detail::sample_indices(points.size(), kSpacingSamples, seed);
  std::vector<double> d;
  d.reserve(idx.size());
  for (std::size_t i : idx) {
    std::uint32_t nn[2];
    double d2[2];
    tree.k_nearest(points[i], 2, nn, d2);
    d.push_back(std::sqrt(d2[1]));
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

struct Candidate {
  Eigen::Matrix4d pose;
  std::string method;
};

std::vector<Candidate> candidates(const geom::PointCloud& compared,
                                  const geom::PointCloud& reference,
                                  const detail::IcpEngine& engine, const CoarseOptions& o) {
  std::vector<Candidate> out;
  if (o.try_principal_axes) {
    const PrincipalFrame fc = principal_frame(compared.points);
    const PrincipalFrame fr = principal_frame(reference.points);
    const std::vector<Eigen::Matrix3d> rotations = cube_rotations();
    for (std::size_t k = 0; k < rotations.size(); ++k) {
      const Eigen::Matrix3d r = fr.axes * rotations[k] * fc.axes.transpose();
      out.push_back({make_transform(r, fr.centroid - r * fc.centroid),
                     "principal axes " + std::to_string(k + 1) + "/24"});
    }
  }
  if (o.try_features) {
    const double spacing = median_spacing(reference.points, engine.tree(), o.seed);
    detail::FeatureAlignmentParams p;
    p.voxel_mm = o.voxel_mm > 0.0
                     ? o.voxel_mm
                     : spacing * std::max(1.0, std::sqrt(reference.size() / kTargetKeypoints));
    p.normal_radius_mm = kNormalRadiusVoxels * p.voxel_mm;
    p.feature_radius_mm =
        o.feature_radius_mm > 0.0 ? o.feature_radius_mm : kFeatureRadiusVoxels * p.voxel_mm;
    p.max_correspondence_mm = kRansacInlierVoxels * p.voxel_mm;
    p.iterations = o.ransac_iterations;
    p.seed = o.seed;
    const detail::FeatureAlignment f =
        detail::align_by_features(compared.points, reference.points, p);
    if (f.found) out.push_back({f.pose, "fpfh + ransac"});
  }
  return out;
}

// Open surfaces often match themselves upside down (thesis surface 3 under a half turn
// about y: same points, opposite normals), which RMS alone cannot tell apart. With normals
// on both sides, a pose is "flipped" when the rotated compared normals disagree with their
// nearest reference normals on average; flipped poses rank after all others.
bool flips_normals(const geom::PointCloud& compared, const geom::PointCloud& reference,
                   const detail::PointKdTree& tree, const Eigen::Matrix4d& pose,
                   std::uint64_t seed) {
  if (!compared.has_normals() || !reference.has_normals()) return false;
  const Eigen::Matrix3d rotation = pose.topLeftCorner<3, 3>();
  double agreement = 0.0;
  for (std::size_t i : detail::sample_indices(compared.size(), kScreenSamples, seed)) {
    std::uint32_t nearest;
    double d2;
    tree.k_nearest(rotation * compared.points[i] + pose.topRightCorner<3, 1>(), 1, &nearest, &d2);
    agreement += (rotation * compared.normals[i]).dot(reference.normals[nearest]);
  }
  return agreement < 0.0;
}

// A coarse hypothesis after its short ICP.
struct Hypothesis {
  AlignmentResult result;
  std::string method;
  bool flipped = false;
};

bool better(const Hypothesis& a, const Hypothesis& b) {
  if (a.flipped != b.flipped) return !a.flipped;
  return a.result.rms_mm < b.result.rms_mm;
}

// The refined finalists of the coarse stage, best first. Two rounds: every candidate gets a
// quick screening ICP on a small sample; the best few continue with the full short ICP.
// Most of the 24 axis hypotheses are plainly wrong after a few iterations, so screening
// them cheaply saves most of the time.
std::vector<Hypothesis> coarse_finalists(const geom::PointCloud& compared,
                                         const geom::PointCloud& reference,
                                         const detail::IcpEngine& engine, const CoarseOptions& o) {
  IcpOptions screen;
  screen.kind = IcpOptions::PointToPlane;
  screen.max_iterations = std::min(o.refine_iterations, kScreenIterations);
  screen.final_overlap = o.overlap;
  screen.sampling_limit = kScreenSamples;
  screen.seed = o.seed;
  IcpOptions refine = screen;
  refine.max_iterations = o.refine_iterations;
  refine.sampling_limit = o.refine_sampling_limit;

  const auto flipped = [&](const Eigen::Matrix4d& pose) {
    return flips_normals(compared, reference, engine.tree(), pose, o.seed);
  };
  std::vector<Hypothesis> screened;
  for (const Candidate& c : candidates(compared, reference, engine, o)) {
    AlignmentResult r = engine.run(compared.points, c.pose, screen);
    const bool f = flipped(r.matrix);
    screened.push_back({std::move(r), c.method, f});
  }
  if (screened.empty()) throw InputError(kWhere, "no strategy produced a candidate pose");
  // Stable: ties keep the candidate order (axes hypotheses first, then features).
  std::stable_sort(screened.begin(), screened.end(), better);
  std::vector<Hypothesis> finalists;
  for (std::size_t k = 0; k < std::min(kFinalists, screened.size()); ++k) {
    AlignmentResult r = engine.run(compared.points, screened[k].result.matrix, refine);
    r.iterations += screened[k].result.iterations;
    const bool f = flipped(r.matrix);
    finalists.push_back({std::move(r), screened[k].method, f});
  }
  std::stable_sort(finalists.begin(), finalists.end(), better);
  return finalists;
}

AlignmentResult coarse_with_engine(const geom::PointCloud& compared,
                                   const geom::PointCloud& reference,
                                   const detail::IcpEngine& engine, const CoarseOptions& o) {
  Hypothesis best = coarse_finalists(compared, reference, engine, o).front();
  best.result.method = "coarse: " + best.method;
  return best.result;
}

// Every finalist of the coarse stage gets the full ICP; the best fit_score wins (poses that
// flip the normals last). Hypotheses within kTieTolerance of the winner's score whose pose
// lies more than max(kTieMinOffsetMm, kTieOffsetScores x the winner's score) away are
// reported as ties: the data cannot tell them apart (a periodic surface, a symmetric part).
constexpr double kTieTolerance = 0.05;
constexpr double kTieMinOffsetMm = 1.0;
constexpr double kTieOffsetScores = 5.0;
constexpr std::size_t kScoreSamples = 2000;

AlignmentResult refine_hypotheses(const geom::PointCloud& compared, const detail::IcpEngine& engine,
                                  std::vector<Hypothesis> finalists, const CoarseOptions& coarse,
                                  const IcpOptions& icp_options) {
  const std::vector<Eigen::Vector3d> sample =
      detail::score_sample(compared.points, kScoreSamples, coarse.seed);
  std::vector<double> score(finalists.size());
  for (std::size_t k = 0; k < finalists.size(); ++k) {
    AlignmentResult fine = engine.run(compared.points, finalists[k].result.matrix, icp_options);
    fine.iterations += finalists[k].result.iterations;
    finalists[k].result = std::move(fine);
    score[k] = detail::fit_score(sample, engine.tree(), finalists[k].result.matrix, coarse.overlap);
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < finalists.size(); ++k) {
    const bool flip_k = finalists[k].flipped, flip_b = finalists[best].flipped;
    if (flip_k != flip_b ? !flip_k : score[k] < score[best]) best = k;
  }
  AlignmentResult out = finalists[best].result;
  out.method = "auto (coarse: " + finalists[best].method + ") + " + out.method;
  const double min_offset = std::max(kTieMinOffsetMm, kTieOffsetScores * score[best]);
  for (std::size_t k = 0; k < finalists.size(); ++k) {
    if (k == best || finalists[k].flipped != finalists[best].flipped) continue;
    if (score[k] > (1.0 + kTieTolerance) * score[best]) continue;
    const double offset = detail::pose_offset(sample, out.matrix, finalists[k].result.matrix);
    if (offset <= min_offset) continue;  // the same pose, reached from another start
    if (out.tied_hypotheses == 0 || offset < out.tie_offset_mm) out.tie_offset_mm = offset;
    ++out.tied_hypotheses;
  }
  return out;
}

tbb::task_arena make_arena(int threads) {
  return tbb::task_arena(threads > 0 ? threads : tbb::task_arena::automatic);
}

}  // namespace

AlignmentResult coarse_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                             const CoarseOptions& options) {
  validate(options);
  check_cloud(compared, "compared");
  check_cloud(reference, "reference");
  tbb::task_arena arena = make_arena(options.threads);
  return arena.execute([&] {
    const detail::IcpEngine engine(reference, true);
    return coarse_with_engine(compared, reference, engine, options);
  });
}

AlignmentResult auto_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                           const CoarseOptions& coarse_options, const IcpOptions& icp_options) {
  validate(coarse_options);
  detail::validate_icp_options(icp_options);
  check_cloud(compared, "compared");
  check_cloud(reference, "reference");
  tbb::task_arena arena = make_arena(icp_options.threads);
  return arena.execute([&] {
    const detail::IcpEngine engine(reference, true);
    return refine_hypotheses(compared, engine,
                             coarse_finalists(compared, reference, engine, coarse_options),
                             coarse_options, icp_options);
  });
}

}  // namespace tactile::eval
