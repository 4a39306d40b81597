#pragma once
// Posterior variance of a GP observed by value and gradient at contacts, grown one contact
// at a time (active probing, doc/probing.md "Active probing").
//
// The posterior variance of a GP depends on where it was observed, not on the observed
// values, so only the contacts' positions are kept: one value observation (the signed
// distance, 0) and one gradient observation (the normal) per contact, the kernel and noise
// of geom::GpRegression (Matern 5/2, gp_regression.hpp), and a Cholesky factor grown by a
// 4-row block per contact (O(n^2) per contact instead of O(n^3)).
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/gp_regression.hpp"

namespace tactile::sense {

// Posterior variance of a zero-mean GP with the Matern 5/2 kernel, observed by value and
// gradient at each added point (noise as in the hyperparameters), grown one contact at a
// time. Equal to geom::GpRegression(...).variance() on the same observation points.
class IncrementalGpVariance {
 public:
  // Throws InputError("GP", ...) for non-positive length scale or signal std, or negative
  // noise.
  explicit IncrementalGpVariance(const geom::GpHyperparameters& hyper);

  // Adds a contact at p (value + gradient observation): extends the factor by a 4 x 4
  // block (jitter on that block when its Schur complement is not positive definite).
  // Throws InputError("GP", ...) for a non-finite point.
  void add(const Eigen::Vector3d& p);
  double variance(const Eigen::Vector3d& x) const;
  std::vector<double> variances(const std::vector<Eigen::Vector3d>& points) const;
  int contacts() const { return static_cast<int>(points_.size()); }
  const geom::GpHyperparameters& hyperparameters() const { return hyper_; }
  const geom::Matern52& kernel() const { return kernel_; }

  // Covariances of f(x) with contact j's 4 observations (value, gradient x, y, z).
  Eigen::Vector4d contact_cross(int j, const Eigen::Vector3d& x) const;
  // Covariances of contact j's 4 observations (rows) with the value and gradient of f at x
  // (columns, the same order); column 0 is contact_cross(j, x).
  Eigen::Matrix4d contact_block(int j, const Eigen::Vector3d& x) const;
  // Contact j's 4 rows of the lower Cholesky factor L of the observations' covariance
  // (4 x 4 (j + 1)): [L21 L22], L22 lower triangular.
  Eigen::MatrixXd factor_rows(int j) const;

 private:
  // Covariances of f(x) with the observations, 4 per contact (value, gradient x, y, z).
  Eigen::VectorXd cross(const Eigen::Vector3d& x) const;

  geom::GpHyperparameters hyper_;
  geom::Matern52 kernel_;
  std::vector<Eigen::Vector3d> points_;
  Eigen::MatrixXd factor_;  // capacity >= 4 n; the top-left 4n x 4n block is L
};

}  // namespace tactile::sense
