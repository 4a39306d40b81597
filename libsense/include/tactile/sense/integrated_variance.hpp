#pragma once
// Expected reduction of integrated variance (the "ALC" criterion of Cohn 1996; Seo et al.
// 2000; Gramacy 2020, "Surrogates", Section 6.2) for active probing: how much the posterior
// variance of the GP, summed over the probing footprint, would drop if one more touch
// observed the surface at a candidate point. Maximum variance (NextBestTouch's other
// criterion) picks where the surface is least known, which is usually the footprint's edge;
// this picks where a touch teaches the most about the whole footprint.
//
// A touch observes the value (the contact) and the gradient (the normal) of the signed
// distance, so a candidate is scored by that 4-vector observation, with the noise of
// geom::GpRegression: the posterior covariance between each of the 4 observations at the
// candidates' expected contact points and f at a subset of them (the integration points) is
// kept, with each candidate's 4 x 4 posterior covariance, and lowered by a rank-4 update per
// contact. Scoring every candidate costs O(10 m m_int) and a contact O(4 (4 n + m_int) m)
// for n contacts and m points (16 (4 n + m_int) m doubles of memory at most). The score of a
// value observation alone (the criterion before stop 24) is kept for comparison.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "tactile/geom/gp_regression.hpp"
#include "tactile/sense/incremental_gp_variance.hpp"

namespace tactile::sense {

class IntegratedVarianceReduction {
 public:
  // `points`: where candidates are scored; every k-th of them (k = ceil(m /
  // max_integration_points)) is an integration point. 256 by default: a rebuild after new
  // hyperparameters costs O(4 n m m_int), 156 ms with 1,024 (m_int = 677 of 1,353
  // candidates, 100 contacts) against the planner's budget of 100 ms a touch. Throws InputError("GP", ...) for no
  // points, a non-finite point, max_integration_points == 0, and what
  // IncrementalGpVariance throws.
  IntegratedVarianceReduction(const geom::GpHyperparameters& hyper,
                              std::vector<Eigen::Vector3d> points,
                              std::size_t max_integration_points = 256);

  // A contact at p (value + gradient observation).
  void add(const Eigen::Vector3d& p);

  // Mean over the integration points x_i of the drop of the posterior variance of f(x_i)
  // that a touch at points[j] would bring: the observation y_j = (f, grad f)(points[j])
  // with noise N = diag(value_noise^2, gradient_noise^2 x 3),
  //   sum_i c_ij^T (S_j + N)^-1 c_ij / m_int,
  // c_ij = cov(y_j, f(x_i)) and S_j = cov(y_j, y_j), both posterior.
  double reduction(std::size_t j) const;
  // The same for a value observation of f at points[j] alone:
  //   sum_i cov(f(x_i), f(p_j))^2 / (var f(p_j) + value_noise^2) / m_int.
  double value_reduction(std::size_t j) const;
  // Posterior variance of f at points[j].
  double variance(std::size_t j) const;
  // The mean posterior variance over the integration points.
  double integrated_variance() const;

  const std::vector<std::size_t>& integration_points() const { return integration_; }
  std::size_t size() const { return points_.size(); }
  int contacts() const { return model_.contacts(); }

 private:
  IncrementalGpVariance model_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<std::size_t> integration_;
  // Per observed component k (0: f, 1-3: the gradient) at the points:
  // L^-1 K(observations, y_k(points)), 4 rows per contact (capacity grows by doubling),
  std::array<Eigen::MatrixXd, 4> projected_;
  // and the posterior cov(y_k(points), f(integration points)), m x m_int.
  std::array<Eigen::MatrixXd, 4> covariance_;
  // Posterior cov(y(points_j), y(points_j)): row j holds the 4 x 4 block, column-major.
  Eigen::Matrix<double, Eigen::Dynamic, 16> own_;
};

}  // namespace tactile::sense
