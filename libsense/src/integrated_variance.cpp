// Expected reduction of integrated variance for active probing (integrated_variance.hpp).
#include "tactile/sense/integrated_variance.hpp"

#include <algorithm>
#include <utility>

#include "tactile/geom/error.hpp"

namespace tactile::sense {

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
  covariance_.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(integration_.size()));
  for (std::size_t i = 0; i < integration_.size(); ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      covariance_(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) =
          kernel.value((points_[j] - points_[integration_[i]]).norm());
    }
  }
  variance_ = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(m), kernel.value(0.0));
}

void IntegratedVarianceReduction::add(const Eigen::Vector3d& p) {
  model_.add(p);
  const int contact = model_.contacts() - 1;
  const Eigen::Index n = 4 * contact;
  const Eigen::Index m = static_cast<Eigen::Index>(points_.size());
  if (projected_.rows() < n + 4) {
    Eigen::MatrixXd grown(std::max<Eigen::Index>(16, 2 * (n + 4)), m);
    grown.topRows(n) = projected_.topRows(n);
    projected_ = std::move(grown);
  }
  // New rows of L^-1 K(obs, points): L22^-1 (K(new obs, points) - L21 (old rows)).
  Eigen::MatrixXd rows(4, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    rows.col(j) = model_.contact_cross(contact, points_[static_cast<std::size_t>(j)]);
  }
  const Eigen::MatrixXd factor = model_.factor_rows(contact);  // [L21 L22], 4 x (n + 4)
  if (n > 0) rows.noalias() -= factor.leftCols(n) * projected_.topRows(n);
  factor.rightCols<4>().triangularView<Eigen::Lower>().solveInPlace(rows);
  projected_.middleRows(n, 4) = rows;
  Eigen::MatrixXd at_integration(4, static_cast<Eigen::Index>(integration_.size()));
  for (std::size_t i = 0; i < integration_.size(); ++i) {
    at_integration.col(static_cast<Eigen::Index>(i)) =
        rows.col(static_cast<Eigen::Index>(integration_[i]));
  }
  covariance_.noalias() -= rows.transpose() * at_integration;
  variance_ -= rows.colwise().squaredNorm().transpose();
}

double IntegratedVarianceReduction::variance(std::size_t j) const {
  return std::max(0.0, variance_[static_cast<Eigen::Index>(j)]);
}

double IntegratedVarianceReduction::reduction(std::size_t j) const {
  const double noise = model_.hyperparameters().value_noise;
  const double denominator = variance(j) + noise * noise;
  if (!(denominator > 0.0)) return 0.0;  // a noise-free value already observed there
  return covariance_.row(static_cast<Eigen::Index>(j)).squaredNorm() / denominator /
         static_cast<double>(integration_.size());
}

double IntegratedVarianceReduction::integrated_variance() const {
  double sum = 0.0;
  for (std::size_t i : integration_) sum += variance(i);
  return sum / static_cast<double>(integration_.size());
}

}  // namespace tactile::sense
