// Posterior variance of a GP observed by value and gradient at contacts, one contact at a
// time (incremental_gp_variance.hpp).
#include "tactile/sense/incremental_gp_variance.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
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

Eigen::Vector4d IncrementalGpVariance::contact_cross(int j, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d d = x - points_[static_cast<std::size_t>(j)];
  const double r = d.norm();
  Eigen::Vector4d k;
  k[0] = kernel_.value(r);
  k.tail<3>() = kernel_.g(r) * d;
  return k;
}

Eigen::Matrix4d IncrementalGpVariance::contact_block(int j, const Eigen::Vector3d& x) const {
  return block(kernel_, points_[static_cast<std::size_t>(j)], x);
}

Eigen::MatrixXd IncrementalGpVariance::factor_rows(int j) const {
  return factor_.block(4 * j, 0, 4, 4 * j + 4);
}

Eigen::VectorXd IncrementalGpVariance::cross(const Eigen::Vector3d& x) const {
  Eigen::VectorXd k(4 * contacts());
  for (int j = 0; j < contacts(); ++j) k.segment<4>(4 * j) = contact_cross(j, x);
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

}  // namespace tactile::sense
