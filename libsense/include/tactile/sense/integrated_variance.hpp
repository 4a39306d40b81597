#pragma once
// Expected reduction of integrated variance (the "ALC" criterion of Cohn 1996; Seo et al.
// 2000; Gramacy 2020, "Surrogates", Section 6.2) for active probing: how much the posterior
// variance of the GP, summed over the probing footprint, would drop if one more touch
// observed the surface at a candidate point. Maximum variance (NextBestTouch's other
// criterion) picks where the surface is least known, which is usually the footprint's edge;
// this picks where a touch teaches the most about the whole footprint.
//
// The posterior covariance of f between fixed points (the candidates' expected contact
// points) and a subset of them (the integration points) is kept and lowered by a rank-4
// update per contact (its value and gradient observations, the kernel and noise of
// geom::GpRegression), so scoring every candidate costs O(m m_int) and each contact
// O((4 n + m_int) m) for n contacts and m points. A candidate is scored by a value
// observation with the value noise (the gradient a real touch adds is left out of the score,
// which would cost four times as much; the covariance update after the touch includes it).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "tactile/geom/gp_regression.hpp"
#include "tactile/sense/incremental_gp_variance.hpp"

namespace tactile::sense {

class IntegratedVarianceReduction {
 public:
  // `points`: where candidates are scored; every k-th of them (k = ceil(m /
  // max_integration_points)) is an integration point. Throws InputError("GP", ...) for no
  // points, a non-finite point, max_integration_points == 0, and what
  // IncrementalGpVariance throws.
  IntegratedVarianceReduction(const geom::GpHyperparameters& hyper,
                              std::vector<Eigen::Vector3d> points,
                              std::size_t max_integration_points = 1024);

  // A contact at p (value + gradient observation).
  void add(const Eigen::Vector3d& p);

  // Mean over the integration points x_i of the drop of the posterior variance of f(x_i)
  // that a value observation of f at points[j] (std value_noise) would bring:
  //   sum_i cov(f(x_i), f(p_j))^2 / (var f(p_j) + value_noise^2) / m_int.
  double reduction(std::size_t j) const;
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
  // L^-1 K(observations, points): 4 rows per contact (capacity grows by doubling).
  Eigen::MatrixXd projected_;
  Eigen::MatrixXd covariance_;  // m x m_int: posterior cov(f(points), f(integration points))
  Eigen::VectorXd variance_;    // m: posterior var f(points)
};

}  // namespace tactile::sense
