#include "tactile/eval/icp.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "icp_engine.hpp"
#include "point_normals.hpp"
#include "tactile/geom/error.hpp"
#include "umeyama.hpp"

namespace tactile::eval {
namespace detail {
namespace {

constexpr char kWhere[] = "ICP";
// Points per block of the parallel loops. Sums are formed per block and then added in
// block order, so results do not depend on the number of threads.
constexpr std::size_t kBlock = 2048;
constexpr std::size_t kMaxPoints = PointKdTree::kNone - 1;
// Relative eigenvalue floor of the linearised normal equations: directions the data do
// not constrain (sliding along a plane, spinning a sphere) get no update instead of a
// noise-driven one.
constexpr double kRankTolerance = 1e-10;
// Trust radius of the linearised step, in multiples of the current point-to-point RMS.
constexpr double kTrustRadius = 2.0;

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;

// Per-block partial sums of one iteration. Coordinates are relative to the current
// centroid c of the sampled compared points (p = m - c, q~ = q - c), which keeps the
// one-pass moments free of cancellation.
struct BlockSums {
  std::size_t kept = 0;
  double dist2 = 0.0;  // sum |m - q|^2 over kept pairs (reported RMS)
  double loss = 0.0;   // sum rho(r) over kept pairs (the minimised objective)
  double w = 0.0;      // sum of weights
  Eigen::Vector3d wp = Eigen::Vector3d::Zero();
  Eigen::Vector3d wq = Eigen::Vector3d::Zero();
  Eigen::Matrix3d wqp = Eigen::Matrix3d::Zero();  // sum w q~ p^T
  double wpp = 0.0;                               // sum w |p|^2
  Matrix7d h = Matrix7d::Zero();                  // linearised: sum w J^T J
  Vector7d g = Vector7d::Zero();                  // linearised: sum w J^T r

  void add(const BlockSums& o) {
    kept += o.kept;
    dist2 += o.dist2;
    loss += o.loss;
    w += o.w;
    wp += o.wp;
    wq += o.wq;
    wqp += o.wqp;
    wpp += o.wpp;
    h += o.h;
    g += o.g;
  }
};

// The loss rho(r) of IRLS and its weight rho'(r) / r (Huber 1964; Tukey's biweight).
// For L2, rho = r^2 / 2 and w = 1.
double robust_loss(IcpOptions::Loss loss, double r, double scale) {
  const double a = std::abs(r);
  switch (loss) {
    case IcpOptions::Huber:
      return a <= scale ? 0.5 * r * r : scale * (a - 0.5 * scale);
    case IcpOptions::Tukey: {
      if (a >= scale) return scale * scale / 6.0;
      const double u = 1.0 - (a / scale) * (a / scale);
      return scale * scale / 6.0 * (1.0 - u * u * u);
    }
    case IcpOptions::L2:
      break;
  }
  return 0.5 * r * r;
}

double robust_weight(IcpOptions::Loss loss, double r, double scale) {
  const double a = std::abs(r);
  switch (loss) {
    case IcpOptions::Huber:
      return a <= scale ? 1.0 : scale / a;
    case IcpOptions::Tukey: {
      if (a >= scale) return 0.0;
      const double u = 1.0 - (a / scale) * (a / scale);
      return u * u;
    }
    case IcpOptions::L2:
      break;
  }
  return 1.0;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// The pose being estimated: m = scale * rotation * x + translation.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
  // this <- (x -> c + s' R' (x - c) + t') o this, then re-orthonormalised.
  void compose_about(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, double s,
                     const Eigen::Vector3d& t) {
    rotation = r * rotation;
    translation = c + s * (r * (translation - c)) + t;
    scale *= s;
    rotation = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
  }
  Eigen::Matrix4d matrix() const { return make_transform(rotation, translation, scale); }
};

// Solves the linearised normal equations H d = -g over the free parameters (locked ones
// stay 0) as a trust-region step (Levenberg-Marquardt, More 1978): the Gauss-Newton step
// when it moves the points by at most `radius` mm, else the damped step
// (H + lambda I) d = -g of length `radius`. The parameters are first expressed in mm of
// point motion (rotation and log-scale times the cloud's radius rho), so that one radius
// bounds all of them. Why: the closest-point pairs are only valid near the current pose;
// on weakly constrained problems (an extruded surface sliding along its axis, a sparse
// sample) the plain step can throw the cloud far away, e.g. 100 mm from 5 mm off.
// Directions with eigenvalues below kRankTolerance of the largest get no update.
Vector7d solve_trust_region(const Matrix7d& h, const Vector7d& g, const std::vector<int>& free,
                            double rho, double radius) {
  const int k = static_cast<int>(free.size());
  Vector7d delta = Vector7d::Zero();
  if (k == 0) return delta;
  const double unit[7] = {rho, rho, rho, 1.0, 1.0, 1.0, rho};  // parameter -> mm
  Eigen::MatrixXd hf(k, k);
  Eigen::VectorXd gf(k);
  for (int i = 0; i < k; ++i) {
    gf[i] = g[free[i]] / unit[free[i]];
    for (int j = 0; j < k; ++j) hf(i, j) = h(free[i], free[j]) / (unit[free[i]] * unit[free[j]]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hf);
  const Eigen::VectorXd& ev = eig.eigenvalues();
  const double floor = kRankTolerance * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::VectorXd proj = eig.eigenvectors().transpose() * gf;
  auto step_length = [&](double lambda) {
    double sum = 0.0;
    for (int i = 0; i < k; ++i) {
      if (ev[i] > floor) sum += (proj[i] / (ev[i] + lambda)) * (proj[i] / (ev[i] + lambda));
    }
    return std::sqrt(sum);
  };
  double lambda = 0.0;
  if (step_length(0.0) > radius) {
    // |d(lambda)| decreases monotonically; |d| <= |g| / lambda bounds the bracket.
    double lo = 0.0, hi = proj.norm() / radius;
    for (int it = 0; it < 100 && hi - lo > 1e-12 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (step_length(mid) > radius ? lo : hi) = mid;
    }
    lambda = hi;
  }
  Eigen::VectorXd coeff(k);
  for (int i = 0; i < k; ++i) coeff[i] = ev[i] > floor ? -proj[i] / (ev[i] + lambda) : 0.0;
  const Eigen::VectorXd df = eig.eigenvectors() * coeff;
  for (int i = 0; i < k; ++i) delta[free[i]] = df[i] / unit[free[i]];
  return delta;
}

void check_points(const std::vector<Eigen::Vector3d>& points, const char* which) {
  if (points.size() > kMaxPoints) {
    throw InputError(kWhere, std::string("the ") + which + " cloud has more than 2^32 - 2 points");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError(kWhere, std::string(which) + " point " + std::to_string(i) +
                                   " has a NaN or infinite coordinate");
    }
  }
}

}  // namespace

void validate_icp_options(const IcpOptions& o) {
  if (o.max_iterations < 0) throw InputError(kWhere, "max_iterations must be >= 0");
  if (!(o.rms_decrease >= 0.0) || !std::isfinite(o.rms_decrease)) {
    throw InputError(kWhere, "rms_decrease must be a finite number >= 0");
  }
  if (!(o.final_overlap > 0.0 && o.final_overlap <= 1.0)) {
    throw InputError(kWhere, "final_overlap must be in (0, 1]");
  }
  if (!(o.loss_scale_mm > 0.0) || !std::isfinite(o.loss_scale_mm)) {
    throw InputError(kWhere, "loss_scale_mm must be a finite number > 0");
  }
  if (!(o.max_correspondence_mm > 0.0)) {
    throw InputError(kWhere, "max_correspondence_mm must be > 0");
  }
  if (o.threads < 0) throw InputError(kWhere, "threads must be >= 0");
}

std::vector<std::size_t> sample_indices(std::size_t n, std::size_t limit, std::uint64_t seed) {
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  if (limit == 0 || limit >= n) return idx;
  // Partial Fisher-Yates with an exact bounded draw by rejection (the standard
  // distributions are not portable across libraries, and the same seed must give the
  // same sample everywhere).
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < limit; ++i) {
    const std::uint64_t span = n - i;
    const std::uint64_t cut = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % span;
    std::uint64_t x;
    do {
      x = rng();
    } while (x >= cut);
    std::swap(idx[i], idx[i + static_cast<std::size_t>(x % span)]);
  }
  idx.resize(limit);
  std::sort(idx.begin(), idx.end());
  return idx;
}

IcpEngine::IcpEngine(const geom::PointCloud& reference, bool with_normals)
    : points_(reference.points),
      tree_((check_points(reference.points, "reference"), reference.points)) {
  if (reference.size() < 3) throw InputError(kWhere, "the reference has fewer than 3 points");
  if (reference.has_normals()) {
    if (reference.normals.size() != reference.size()) {
      throw InputError(kWhere, "the reference has " + std::to_string(reference.normals.size()) +
                                   " normals for " + std::to_string(reference.size()) + " points");
    }
    for (std::size_t i = 0; i < reference.normals.size(); ++i) {
      if (!reference.normals[i].allFinite()) {
        throw InputError(kWhere, "reference normal " + std::to_string(i) + " is not finite");
      }
    }
  }
  if (!with_normals) return;
  if (reference.has_normals()) {
    normals_ = &reference.normals;
  } else {
    estimated_normals_ = estimate_normals(points_, tree_, 10);
    normals_ = &estimated_normals_;
  }
}

AlignmentResult IcpEngine::run(const std::vector<Eigen::Vector3d>& compared,
                               const Eigen::Matrix4d& initial, const IcpOptions& o) const {
  validate_icp_options(o);
  if (compared.empty()) throw InputError(kWhere, "the compared cloud is empty");
  check_points(compared, "compared");
  const SimilarityParts start = decompose_similarity(initial, "ICP initial transform");
  const bool plane = o.kind == IcpOptions::PointToPlane;
  if (plane && normals_ == nullptr) throw Error(kWhere, "engine built without normals");

  // The sampled compared points, contiguous.
  const std::vector<std::size_t> picked = sample_indices(compared.size(), o.sampling_limit, o.seed);
  const std::size_t n = picked.size();
  std::vector<Eigen::Vector3d> src(n);
  Eigen::Vector3d src_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    src[i] = compared[picked[i]];
    src_mean += src[i];
  }
  src_mean /= static_cast<double>(n);
  double src_radius = 0.0;  // RMS distance from the centroid: converts angles to mm
  for (const Eigen::Vector3d& p : src) src_radius += (p - src_mean).squaredNorm();
  src_radius = std::max(std::sqrt(src_radius / static_cast<double>(n)), 1e-9);

  // Parameters of the linearised solve: rotation (3), translation (3), log scale.
  const bool locks[6] = {o.lock_rx, o.lock_ry, o.lock_rz, o.lock_tx, o.lock_ty, o.lock_tz};
  std::vector<int> free;
  bool any_lock = false;
  for (int i = 0; i < 6; ++i) {
    if (!locks[i]) free.push_back(i);
    any_lock = any_lock || locks[i];
  }
  if (o.adjust_scale) free.push_back(6);
  const bool closed_form = !plane && !any_lock;

  // Buffers reused by every iteration.
  std::vector<Eigen::Vector3d> moved(n);
  std::vector<std::uint32_t> match(n, PointKdTree::kNone);
  std::vector<double> dist2(n);
  std::vector<double> scratch;
  if (o.final_overlap < 1.0) scratch.reserve(n);
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<BlockSums> partial(blocks);
  const double max2 = o.max_correspondence_mm * o.max_correspondence_mm;

  Pose pose;
  pose.rotation = start.rotation;
  pose.translation = start.translation;
  pose.scale = start.scale;

  struct Snapshot {
    Pose pose;
    double criterion = std::numeric_limits<double>::infinity();  // RMS of r
    double rms = 0.0;                                            // RMS of |m - q|
    std::size_t kept = 0;
  } best;

  AlignmentResult result;
  result.method = plane ? "icp point-to-plane" : "icp point-to-point";
  double previous = std::numeric_limits<double>::infinity();
  for (int iteration = 0;; ++iteration) {
    // 1. Closest reference point of every moved point (the costly part), seeded with the
    // previous match.
    const Eigen::Matrix3d a = pose.scale * pose.rotation;
    const Eigen::Vector3d t = pose.translation;
    tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
      const std::size_t end = std::min(n, (b + 1) * kBlock);
      for (std::size_t i = b * kBlock; i < end; ++i) {
        moved[i] = a * src[i] + t;
        match[i] = tree_.nearest(moved[i], &dist2[i], match[i]);
      }
    });

    // 2. Which pairs are kept: within the max distance, then the closest fraction.
    double keep2 = max2;
    if (o.final_overlap < 1.0) {
      scratch.clear();
      for (double d : dist2) {
        if (d <= max2) scratch.push_back(d);
      }
      const std::size_t want = static_cast<std::size_t>(std::ceil(o.final_overlap * n));
      if (!scratch.empty() && want < scratch.size()) {
        const std::size_t k = std::max<std::size_t>(want, 1) - 1;
        std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end());
        keep2 = scratch[k];
      }
    }

    // 3. Residuals, robust weights and the sums of the solve, per block.
    const Eigen::Vector3d c = a * src_mean + t;  // rotation centre of the update
    tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
      BlockSums s;
      const std::size_t end = std::min(n, (b + 1) * kBlock);
      for (std::size_t i = b * kBlock; i < end; ++i) {
        if (!(dist2[i] <= keep2)) continue;
        const Eigen::Vector3d& q_abs = points_[match[i]];
        const Eigen::Vector3d p = moved[i] - c;
        const Eigen::Vector3d q = q_abs - c;
        double r;
        Eigen::Vector3d nq;
        if (plane) {
          nq = (*normals_)[match[i]];
          r = nq.dot(p - q);
        } else {
          r = std::sqrt(dist2[i]);
        }
        ++s.kept;
        s.dist2 += dist2[i];
        s.loss += robust_loss(o.loss, r, o.loss_scale_mm);
        const double w = robust_weight(o.loss, r, o.loss_scale_mm);
        if (w == 0.0) continue;
        s.w += w;
        if (closed_form) {
          s.wp += w * p;
          s.wq += w * q;
          s.wqp += w * q * p.transpose();
          s.wpp += w * p.squaredNorm();
        } else if (plane) {
          Vector7d j;
          j << p.cross(nq), nq, nq.dot(p);
          s.h.selfadjointView<Eigen::Lower>().rankUpdate(j, w);
          s.g += (w * r) * j;
        } else {
          // Point-to-point, linearised: e = p + w x p + t + sigma p - q.
          Eigen::Matrix<double, 3, 7> j;
          j << -skew(p), Eigen::Matrix3d::Identity(), p;
          s.h.noalias() += w * j.transpose() * j;
          s.g.noalias() += w * j.transpose() * (p - q);
        }
      }
      partial[b] = s;
    });
    BlockSums total;
    for (const BlockSums& s : partial) total.add(s);

    if (total.kept < 3) {
      if (iteration == 0) {
        throw InputError(kWhere,
                         "fewer than 3 compared points have a reference point within "
                         "max_correspondence_mm at the initial pose");
      }
      break;  // diverged: keep the best pose seen
    }
    // RMS-equivalent of the objective: sqrt(2 sum rho / kept), the RMS of r for L2.
    const double criterion = std::sqrt(2.0 * total.loss / static_cast<double>(total.kept));
    if (criterion < best.criterion) {
      best.pose = pose;
      best.criterion = criterion;
      best.rms = std::sqrt(total.dist2 / static_cast<double>(total.kept));
      best.kept = total.kept;
    }
    if (iteration > 0 && !(previous - criterion >= o.rms_decrease && previous > criterion)) {
      result.converged = true;
      break;
    }
    if (iteration == o.max_iterations || !(total.w > 0.0)) break;
    previous = criterion;

    // 4. The update, applied about c.
    if (closed_form) {
      PairMoments m;
      m.mean_src = total.wp / total.w;
      m.mean_dst = total.wq / total.w;
      m.covariance = total.wqp / total.w - m.mean_dst * m.mean_src.transpose();
      m.variance_src = total.wpp / total.w - m.mean_src.squaredNorm();
      const SimilarityParts step = umeyama(m, o.adjust_scale);
      // In centred coordinates q~ = s R p + t~, i.e. x -> c + s R (x - c) + t~.
      pose.compose_about(c, step.rotation, step.scale, step.translation);
    } else {
      if (plane) total.h = total.h.selfadjointView<Eigen::Lower>();
      const double radius = kTrustRadius * std::sqrt(total.dist2 / static_cast<double>(total.kept));
      const Vector7d d =
          solve_trust_region(total.h, total.g, free, pose.scale * src_radius, radius);
      const Eigen::Vector3d omega = d.head<3>();
      const double angle = omega.norm();
      const Eigen::Matrix3d r = angle > 0.0
                                    ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                    : Eigen::Matrix3d::Identity();
      pose.compose_about(c, r, std::exp(d[6]), d.segment<3>(3));
    }
    result.iterations = iteration + 1;
  }

  result.matrix = best.pose.matrix();
  result.scale = best.pose.scale;
  result.rms_mm = best.rms;
  result.overlap = static_cast<double>(best.kept) / static_cast<double>(n);
  return result;
}

}  // namespace detail

AlignmentResult icp(const std::vector<Eigen::Vector3d>& compared, const geom::PointCloud& reference,
                    const Eigen::Matrix4d& initial, const IcpOptions& options) {
  detail::validate_icp_options(options);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] {
    const detail::IcpEngine engine(reference, options.kind == IcpOptions::PointToPlane);
    return engine.run(compared, initial, options);
  });
}

}  // namespace tactile::eval
