// Expected reduction of integrated variance for active probing (integrated_variance.hpp).
#include "tactile/sense/integrated_variance.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <utility>

#include "tactile/geom/error.hpp"

namespace tactile::sense {
namespace {

using Eigen::Index;

// Prior covariance of the value and gradient of f at p (rows) with f at x.
Eigen::Vector4d prior_with_value(const geom::Matern52& kernel, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = p - x;
  const double r = d.norm();
  Eigen::Vector4d k;
  k[0] = kernel.value(r);
  k.tail<3>() = -kernel.g(r) * d;  // cov(grad f(p), f(x)), gp_regression.hpp
  return k;
}

}  // namespace

IntegratedVarianceReduction::IntegratedVarianceReduction(const geom::GpHyperparameters& hyper,
                                                         std::vector<Eigen::Vector3d> points,
                                                         std::size_t max_integration_points)
    : model_(hyper), points_(std::move(points)) {
  if (points_.empty()) throw InputError("GP", "no points to integrate the variance over");
  if (max_integration_points == 0) throw InputError("GP", "no integration points allowed");
  for (const Eigen::Vector3d& p : points_) {
    if (!p.allFinite()) throw InputError("GP", "a point to integrate over is not finite");
  }
  const std::size_t m = points_.size();
  const std::size_t step = (m + max_integration_points - 1) / max_integration_points;
  for (std::size_t i = 0; i < m; i += step) integration_.push_back(i);
  const geom::Matern52& kernel = model_.kernel();
  const auto rows = static_cast<Index>(m);
  const auto cols = static_cast<Index>(integration_.size());
  for (Eigen::MatrixXd& c : covariance_) c.resize(rows, cols);
  tbb::parallel_for(
      tbb::blocked_range<Index>(0, cols, 16), [&](const tbb::blocked_range<Index>& r) {
        for (Index i = r.begin(); i != r.end(); ++i) {
          const Eigen::Vector3d& x = points_[integration_[static_cast<std::size_t>(i)]];
          for (Index j = 0; j < rows; ++j) {
            const Eigen::Vector4d k =
                prior_with_value(kernel, points_[static_cast<std::size_t>(j)], x);
            for (int c = 0; c < 4; ++c) covariance_[static_cast<std::size_t>(c)](j, i) = k[c];
          }
        }
      });
  // cov((f, grad f)(p), (f, grad f)(p)) = diag(phi(0), g(0), g(0), g(0)).
  Eigen::Matrix4d prior = Eigen::Matrix4d::Identity() * kernel.g(0.0);
  prior(0, 0) = kernel.value(0.0);
  own_.resize(rows, 16);
  for (Index j = 0; j < rows; ++j) own_.row(j) = prior.reshaped().transpose();
}

void IntegratedVarianceReduction::add(const Eigen::Vector3d& p) {
  model_.add(p);
  const int contact = model_.contacts() - 1;
  const Index n = 4 * contact;
  const auto m = static_cast<Index>(points_.size());
  const Eigen::MatrixXd factor = model_.factor_rows(contact);  // [L21 L22], 4 x (n + 4)
  std::array<Eigen::MatrixXd, 4> rows;  // the new 4 rows of each projected_[c]
  for (Eigen::MatrixXd& r : rows) r.resize(4, m);
  for (Index j = 0; j < m; ++j) {
    const Eigen::Matrix4d k = model_.contact_block(contact, points_[static_cast<std::size_t>(j)]);
    for (int c = 0; c < 4; ++c) rows[static_cast<std::size_t>(c)].col(j) = k.col(c);
  }
  Eigen::MatrixXd at_integration(4, static_cast<Index>(integration_.size()));
  // The four components are independent: one task each (the rank-4 updates of the m x m_int
  // covariances dominate a contact's cost).
  const auto update = [&](std::size_t c) {
    Eigen::MatrixXd& projected = projected_[c];
    if (projected.rows() < n + 4) {
      Eigen::MatrixXd grown(std::max<Index>(16, 2 * (n + 4)), m);
      grown.topRows(n) = projected.topRows(n);
      projected = std::move(grown);
    }
    // L22^-1 (K(new observations, y_c(points)) - L21 (the rows so far)).
    if (n > 0) rows[c].noalias() -= factor.leftCols(n) * projected.topRows(n);
    factor.rightCols<4>().triangularView<Eigen::Lower>().solveInPlace(rows[c]);
    projected.middleRows(n, 4) = rows[c];
  };
  update(0);  // the value component first: its rows at the integration points enter all four
  for (std::size_t i = 0; i < integration_.size(); ++i) {
    at_integration.col(static_cast<Index>(i)) = rows[0].col(static_cast<Index>(integration_[i]));
  }
  tbb::parallel_for(std::size_t{0}, std::size_t{4}, [&](std::size_t c) {
    if (c > 0) update(c);
    covariance_[c].noalias() -= rows[c].transpose() * at_integration;
  });
  for (Index j = 0; j < m; ++j) {
    Eigen::Matrix4d q;  // column c: the new rows of component c at point j
    for (int c = 0; c < 4; ++c) q.col(c) = rows[static_cast<std::size_t>(c)].col(j);
    own_.row(j) -= (q.transpose() * q).reshaped().transpose();
  }
}

double IntegratedVarianceReduction::variance(std::size_t j) const {
  return std::max(0.0, own_(static_cast<Index>(j), 0));
}

double IntegratedVarianceReduction::value_reduction(std::size_t j) const {
  const double noise = model_.hyperparameters().value_noise;
  const double denominator = variance(j) + noise * noise;
  if (!(denominator > 0.0)) return 0.0;  // a noise-free value already observed there
  return covariance_[0].row(static_cast<Index>(j)).squaredNorm() / denominator /
         static_cast<double>(integration_.size());
}

double IntegratedVarianceReduction::reduction(std::size_t j) const {
  const auto row = static_cast<Index>(j);
  const geom::GpHyperparameters& hyper = model_.hyperparameters();
  Eigen::Matrix4d s = own_.row(row).reshaped(4, 4);
  s(0, 0) += hyper.value_noise * hyper.value_noise;
  for (int c = 1; c < 4; ++c) s(c, c) += hyper.gradient_noise * hyper.gradient_noise;
  Eigen::Matrix4d gram;  // sum_i c_ij c_ij^T
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t b = a; b < 4; ++b) {
      gram(static_cast<Index>(a), static_cast<Index>(b)) =
          covariance_[a].row(row).dot(covariance_[b].row(row));
      gram(static_cast<Index>(b), static_cast<Index>(a)) =
          gram(static_cast<Index>(a), static_cast<Index>(b));
    }
  }
  // A noise-free touch where the surface is already known leaves S_j + N singular: the
  // pseudo-inverse (LDLT drops the null directions) gives the drop of the rest.
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(s);
  if (ldlt.info() != Eigen::Success) return value_reduction(j);
  const double drop = (ldlt.solve(gram)).trace();
  return std::max(0.0, drop) / static_cast<double>(integration_.size());
}

double IntegratedVarianceReduction::integrated_variance() const {
  double sum = 0.0;
  for (std::size_t i : integration_) sum += variance(i);
  return sum / static_cast<double>(integration_.size());
}

}  // namespace tactile::sense
