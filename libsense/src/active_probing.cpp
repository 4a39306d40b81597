// Active probing: reachability of vertical approaches, the incremental GP variance and the
// next-best-touch planner (active_probing.hpp).
#include "tactile/sense/active_probing.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>
#include <utility>

#include "tactile/geom/error.hpp"

namespace tactile::sense {
namespace {

// Covariance of one contact's 4 observations (value, gradient) with another's, d = p - q.
Eigen::Matrix4d block(const geom::Matern52& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = p - q;
  const double r = d.norm();
  const double g = k.g(r);
  Eigen::Matrix4d b;
  b(0, 0) = k.value(r);
  b.block<1, 3>(0, 1) = g * d.transpose();
  b.block<3, 1>(1, 0) = -g * d;
  b.block<3, 3>(1, 1) = g * Eigen::Matrix3d::Identity() - k.h(r) * d * d.transpose();
  return b;
}

}  // namespace

bool vertical_approach_reachable(const OpenManipulatorX& arm, const Eigen::Vector2d& xy,
                                 double z_top, double z_bottom, const ReachOptions& reach) {
  if (!xy.allFinite() || !std::isfinite(z_top) || !std::isfinite(z_bottom) ||
      !std::isfinite(reach.pitch_rad)) {
    throw InputError("reach", "approach point, heights and pitch must be finite");
  }
  if (z_top < z_bottom) throw InputError("reach", "z_top is below z_bottom");
  if (reach.heights < 2) throw InputError("reach", "at least 2 heights");
  if (!(reach.max_tilt_rad >= 0.0) || !std::isfinite(reach.max_tilt_rad)) {
    throw InputError("reach", "the tilt limit must be finite and >= 0");
  }
  for (int i = 0; i < reach.heights; ++i) {
    const double z = z_top + (z_bottom - z_top) * i / (reach.heights - 1);
    try {
      const IkResult ik = arm.inverse({xy.x(), xy.y(), z}, reach.pitch_rad);
      if (!ik.exact && std::abs(ik.pitch - reach.pitch_rad) > reach.max_tilt_rad) return false;
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
}

IncrementalGpVariance::IncrementalGpVariance(const geom::GpHyperparameters& hyper) : hyper_(hyper) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(hyper.length_scale) || !positive(hyper.signal_std)) {
    throw InputError("GP", "length scale and signal std must be finite and > 0");
  }
  if (!(hyper.value_noise >= 0.0) || !(hyper.gradient_noise >= 0.0) ||
      !std::isfinite(hyper.value_noise) || !std::isfinite(hyper.gradient_noise)) {
    throw InputError("GP", "noise levels must be finite and >= 0");
  }
  kernel_.length_scale = hyper.length_scale;
  kernel_.signal_std = hyper.signal_std;
}

void IncrementalGpVariance::add(const Eigen::Vector3d& p) {
  if (!p.allFinite()) throw InputError("GP", "contact point is not finite");
  const int n = 4 * contacts();
  if (factor_.rows() < n + 4) {
    Eigen::MatrixXd grown =
        Eigen::MatrixXd::Zero(std::max(16, 2 * (n + 4)), std::max(16, 2 * (n + 4)));
    grown.topLeftCorner(n, n) = factor_.topLeftCorner(n, n);
    factor_ = std::move(grown);
  }
  Eigen::Matrix4d own = block(kernel_, p, p);
  own(0, 0) += hyper_.value_noise * hyper_.value_noise;
  for (int k = 1; k < 4; ++k) own(k, k) += hyper_.gradient_noise * hyper_.gradient_noise;
  Eigen::Matrix4d schur = own;
  if (n > 0) {
    Eigen::MatrixXd k12(n, 4);
    for (int j = 0; j < contacts(); ++j) k12.block<4, 4>(4 * j, 0) = block(kernel_, points_[j], p);
    factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(k12);
    factor_.block(n, 0, 4, n) = k12.transpose();
    schur -= k12.transpose() * k12;
  }
  const double scale = own.diagonal().mean();
  double jitter = 0.0;
  for (;;) {
    Eigen::LLT<Eigen::Matrix4d> llt(schur + jitter * Eigen::Matrix4d::Identity());
    if (llt.info() == Eigen::Success) {
      factor_.block<4, 4>(n, n) = llt.matrixL();
      break;
    }
    jitter = jitter == 0.0 ? 1e-10 * scale : 10.0 * jitter;
    if (jitter > 1e-2 * scale) throw Error("GP", "the covariance is not positive definite");
  }
  points_.push_back(p);
}

Eigen::VectorXd IncrementalGpVariance::cross(const Eigen::Vector3d& x) const {
  Eigen::VectorXd k(4 * contacts());
  for (int j = 0; j < contacts(); ++j) {
    const Eigen::Vector3d d = x - points_[j];
    const double r = d.norm();
    k[4 * j] = kernel_.value(r);
    k.segment<3>(4 * j + 1) = kernel_.g(r) * d;
  }
  return k;
}

double IncrementalGpVariance::variance(const Eigen::Vector3d& x) const {
  return variances({x}).front();
}

std::vector<double> IncrementalGpVariance::variances(
    const std::vector<Eigen::Vector3d>& points) const {
  const double prior = kernel_.value(0.0);
  std::vector<double> out(points.size(), prior);
  const int n = 4 * contacts();
  if (n == 0 || points.empty()) return out;
  const auto L = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  constexpr std::size_t kBlock = 256;
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::size_t end = std::min(points.size(), begin + kBlock);
    Eigen::MatrixXd v(n, static_cast<Eigen::Index>(end - begin));
    for (std::size_t i = begin; i < end; ++i)
      v.col(static_cast<Eigen::Index>(i - begin)) = cross(points[i]);
    L.solveInPlace(v);
    for (std::size_t i = begin; i < end; ++i) {
      out[i] = std::max(0.0, prior - v.col(static_cast<Eigen::Index>(i - begin)).squaredNorm());
    }
  }
  return out;
}

NextBestTouch::NextBestTouch(const OpenManipulatorX& arm, std::vector<Eigen::Vector2d> candidates,
                             double z_top, double z_bottom, const geom::GpHyperparameters& hyper,
                             const ReachOptions& reach)
    : candidates_(std::move(candidates)), model_(hyper) {
  if (candidates_.empty()) throw InputError("planner", "no candidate approach points");
  reachable_.resize(candidates_.size());
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (!candidates_[i].allFinite()) {
      throw InputError("planner", "candidate " + std::to_string(i) + " is not finite");
    }
    reachable_[i] = vertical_approach_reachable(arm, candidates_[i], z_top, z_bottom, reach);
  }
  used_.assign(candidates_.size(), false);
  heights_.assign(candidates_.size(), 0.5 * (z_top + z_bottom));
  stddev_.assign(candidates_.size(), 0.0);
}

void NextBestTouch::set_heights(std::vector<double> heights) {
  if (heights.size() != candidates_.size()) {
    throw InputError("planner", "one height per candidate");
  }
  for (double z : heights) {
    if (!std::isfinite(z)) throw InputError("planner", "heights must be finite");
  }
  heights_ = std::move(heights);
}

void NextBestTouch::set_hyperparameters(const geom::GpHyperparameters& hyper) {
  IncrementalGpVariance model(hyper);
  for (const Eigen::Vector3d& p : contacts_) model.add(p);
  model_ = std::move(model);
}

void NextBestTouch::add_contact(const Eigen::Vector3d& p) {
  model_.add(p);
  contacts_.push_back(p);
}

void NextBestTouch::mark_used(std::size_t candidate) {
  if (candidate >= candidates_.size()) throw InputError("planner", "no such candidate");
  used_[candidate] = true;
}

std::optional<std::size_t> NextBestTouch::next() {
  std::vector<std::size_t> open;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    stddev_[i] = 0.0;
    if (!reachable_[i] || used_[i]) continue;
    open.push_back(i);
    points.emplace_back(candidates_[i].x(), candidates_[i].y(), heights_[i]);
  }
  if (open.empty()) return std::nullopt;
  const std::vector<double> var = model_.variances(points);
  std::size_t best = 0;
  for (std::size_t k = 0; k < open.size(); ++k) {
    stddev_[open[k]] = std::sqrt(var[k]);
    if (var[k] > var[best]) best = k;
  }
  return open[best];
}

}  // namespace tactile::sense
