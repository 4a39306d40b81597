#include "tactile/eval/placement_alignment.hpp"

#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "alignment_scoring.hpp"
#include "icp_engine.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// The local search around the start: ICP from the start and from the start shifted and
// turned by +-kStartOffsetSigmas sigma along and about each axis, the best fit_score kept. On a
// periodic surface (thesis surface 5) one ICP from a 3 mm error can settle in the neighbouring
// dimple's basin; a start on the other side of it does not.
constexpr double kStartOffsetSigmas = 1.0;
constexpr std::size_t kScoreSamples = 2000;
// The automatic alignment replaces the placement result when its ICP RMS is lower by more
// than this fraction: two ICPs that end in the same basin differ by rounding, not fit.
constexpr double kBetterFit = 0.01;

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) c += p;
  return points.empty() ? c : Eigen::Vector3d(c / static_cast<double>(points.size()));
}

Eigen::Vector3d apply(const Eigen::Matrix4d& m, const Eigen::Vector3d& p) {
  return m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>();
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// How the ICP result contradicts the placement uncertainty; empty when it does not.
std::string implausibility(const AlignmentResult& r, const Eigen::Matrix4d& nominal,
                           const Eigen::Vector3d& pivot, const PlacementUncertainty& u) {
  const double shift = (apply(r.matrix, pivot) - apply(nominal, pivot)).norm();
  if (u.sigma_mm > 0.0 && shift > u.max_sigmas * u.sigma_mm) {
    return "ICP moved the centroid " + number(shift) + " mm from the placement (more than " +
           number(u.max_sigmas) + " sigma)";
  }
  const Eigen::Matrix3d delta =
      r.matrix.topLeftCorner<3, 3>() * nominal.topLeftCorner<3, 3>().transpose();
  const double angle_deg = Eigen::AngleAxisd(delta).angle() / kDegToRad;
  if (u.sigma_deg > 0.0 && angle_deg > u.max_sigmas * u.sigma_deg) {
    return "ICP turned the data " + number(angle_deg) + " deg from the placement (more than " +
           number(u.max_sigmas) + " sigma)";
  }
  return {};
}

// The starts of the local search: `start`, `start` moved by +-offset_mm along x, y and z,
// and `start` turned by +-angle about x, y and z through `pivot` (in the reference frame):
// one step of the stated uncertainty along each of the six degrees of freedom.
std::vector<Eigen::Matrix4d> local_starts(const Eigen::Matrix4d& start,
                                          const Eigen::Vector3d& pivot, double offset_mm,
                                          double angle_rad) {
  std::vector<Eigen::Matrix4d> out{start};
  const Eigen::Vector3d at = apply(start, pivot);
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      if (offset_mm > 0.0) {
        Eigen::Matrix4d moved = start;
        moved(axis, 3) += sign * offset_mm;
        out.push_back(moved);
      }
      if (angle_rad > 0.0) {
        const Eigen::Matrix3d turn =
            Eigen::AngleAxisd(sign * angle_rad, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
        Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
        step.topLeftCorner<3, 3>() = turn;
        step.topRightCorner<3, 1>() = at - turn * at;
        out.push_back(step * start);
      }
    }
  }
  return out;
}

}  // namespace

Eigen::Matrix4d perturbed_placement(const Eigen::Matrix4d& nominal, const Eigen::Vector3d& pivot,
                                    const PlacementUncertainty& u) {
  if (!(u.sigma_mm >= 0.0) || !(u.sigma_deg >= 0.0) || !std::isfinite(u.sigma_mm) ||
      !std::isfinite(u.sigma_deg) || !(u.max_sigmas > 0.0)) {
    throw InputError("placement",
                     "the uncertainty must be finite sigmas >= 0 (and max_sigmas > 0)");
  }
  std::mt19937_64 rng(u.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Vector3d shift(u.sigma_mm * gauss(rng), u.sigma_mm * gauss(rng),
                              u.sigma_mm * gauss(rng));
  Eigen::Vector3d axis(gauss(rng), gauss(rng), gauss(rng));
  axis = axis.norm() > 0.0 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(u.sigma_deg * kDegToRad * gauss(rng), axis).toRotationMatrix();
  // The error acts in the reference frame about where the object's centroid sits.
  const Eigen::Vector3d at = apply(nominal, pivot);
  Eigen::Matrix4d error = Eigen::Matrix4d::Identity();
  error.topLeftCorner<3, 3>() = turn;
  error.topRightCorner<3, 1>() = at - turn * at + shift;
  return error * nominal;
}

AlignmentResult placement_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                                const Eigen::Matrix4d& nominal, const PlacementUncertainty& u,
                                const CoarseOptions& coarse, const IcpOptions& icp_options) {
  if (compared.empty()) throw InputError("placement", "the compared cloud has no points");
  detail::validate_icp_options(icp_options);
  const Eigen::Vector3d pivot = centroid(compared.points);
  const Eigen::Matrix4d start = perturbed_placement(nominal, pivot, u);
  tbb::task_arena arena(icp_options.threads > 0 ? icp_options.threads : tbb::task_arena::automatic);
  AlignmentResult r = arena.execute([&] {
    const detail::IcpEngine engine(reference, icp_options.kind == IcpOptions::PointToPlane);
    const std::vector<Eigen::Vector3d> sample =
        detail::score_sample(compared.points, kScoreSamples, u.seed);
    AlignmentResult best;
    double best_score = INFINITY;
    for (const Eigen::Matrix4d& from : local_starts(start, pivot, kStartOffsetSigmas * u.sigma_mm,
                                                    kStartOffsetSigmas * u.sigma_deg * kDegToRad)) {
      AlignmentResult candidate = engine.run(compared.points, from, icp_options);
      const double score =
          detail::fit_score(sample, engine.tree(), candidate.matrix, coarse.overlap);
      if (score < best_score) {
        best_score = score;
        best = std::move(candidate);
      }
    }
    return best;
  });
  const std::string label =
      "placement (" + number(u.sigma_mm) + " mm, " + number(u.sigma_deg) + " deg)";
  // The automatic alignment (no start needed) competes: the local search can stop in a
  // wrong basin next to its start (surface 5 reconstructed from a poorly controlled second
  // pass: ICP RMS 2.26 mm where the right basin gives 1.02), and no threshold on the pose
  // tells that from a good result. The lower ICP RMS wins, both being poses a user can get.
  AlignmentResult fallback = auto_align(compared, reference, coarse, icp_options);
  const std::string note = implausibility(r, nominal, pivot, u);
  if (fallback.rms_mm < (1.0 - kBetterFit) * r.rms_mm) {
    fallback.method = label + " -> " + fallback.method;
    fallback.fallback = "the automatic alignment fits better (ICP RMS " + number(fallback.rms_mm) +
                        " mm against " + number(r.rms_mm) + ")" + (note.empty() ? "" : "; " + note);
    return fallback;
  }
  // Kept. A pose far outside the stated uncertainty is reported: the placement was wrong,
  // or the shape lets ICP move freely (a bump turned about its axis) at no cost in fit.
  r.method = label + " + " + r.method + (note.empty() ? "" : " (" + note + ")");
  return r;
}

}  // namespace tactile::eval
