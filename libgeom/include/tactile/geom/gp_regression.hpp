#pragma once
// Gaussian-process regression in R^3 with value and gradient observations (Rasmussen &
// Williams 2006, Sections 2.2, 5.4 and 9.4; Solak et al. 2003 for derivative
// observations). The building block of GpImplicitSurface (gp_implicit_surface.hpp).
//
// Kernel: Matern 5/2, k(x, y) = phi(r), r = |x - y|, a = sqrt(5) / l,
//   phi(r) = s^2 (1 + a r + a^2 r^2 / 3) exp(-a r)
// (twice differentiable, so gradient observations are well defined). With d = x - y,
//   g(r) = s^2 (a^2 / 3) (1 + a r) exp(-a r),   h(r) = s^2 (a^4 / 3) exp(-a r),
//   cov(f(x),  f(y))   = phi(r)
//   cov(f(x),  df(y))  =  g d              (row: d/dy_j of phi)
//   cov(df(x), f(y))   = -g d
//   cov(df(x), df(y))  =  g I - h d d^T    (-Hessian of phi in x)
// all smooth at r = 0. Observations y (values and gradient components, stacked) have
// independent Gaussian noise of std `value_noise` (units of f) and `gradient_noise`
// (units of f per mm). With K the covariance of the observations (noise on its diagonal)
// and L L^T = K (Cholesky):
//   mean(x)     = k_*(x)^T K^-1 y
//   var(x)      = phi(0) - |L^-1 k_*(x)|^2
//   log p(y)    = -y^T K^-1 y / 2 - sum log L_ii - N log(2 pi) / 2      (Eq 2.30 of R&W)
// Cost: N = (values + 3 gradients) observations, O(N^2) memory, O(N^3) for the
// factorisation, O(N) per predicted mean and O(N^2) per predicted variance. Measured on
// this project's 2-core machine: doc/reconstruction.md, section "GPIS".
#include <Eigen/Core>
#include <vector>

namespace tactile::geom {

struct GpHyperparameters {
  double length_scale = 20.0;    // l (mm)
  double signal_std = 1.0;       // s (units of f)
  double value_noise = 0.05;     // std of a value observation (units of f)
  double gradient_noise = 0.02;  // std of each gradient component (units of f per mm)
};

// The Matern 5/2 kernel above, with its derivatives.
struct Matern52 {
  double length_scale = 20.0;
  double signal_std = 1.0;
  double value(double r) const;  // phi(r)
  double g(double r) const;      // g(r) above
  double h(double r) const;      // h(r) above
};

// Observations: values f(p) = v at `value_points`, gradients grad f(q) = w at
// `gradient_points` (may be empty; the sets may differ).
struct GpObservations {
  std::vector<Eigen::Vector3d> value_points;
  std::vector<double> values;
  std::vector<Eigen::Vector3d> gradient_points;
  std::vector<Eigen::Vector3d> gradients;
  int size() const { return static_cast<int>(value_points.size() + 3 * gradient_points.size()); }
};

class GpRegression {
 public:
  // Factorises K with Cholesky. When K is not numerically positive definite, a jitter
  // of 1e-10 * mean(diag K) is added to the diagonal and multiplied by 10 until it is
  // (at most 1e-4 * mean(diag K)). Throws InputError("GP", reason) for no observations,
  // mismatched sizes, non-finite data or non-positive hyperparameters; Error("GP", ...)
  // when even the largest jitter fails.
  GpRegression(GpObservations observations, const GpHyperparameters& hyper);

  // Posterior mean of f at x.
  double mean(const Eigen::Vector3d& x) const;
  // Posterior mean of f and its gradient at x (the gradient of the mean).
  double mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const;
  // Posterior variance of f at x (>= 0).
  double variance(const Eigen::Vector3d& x) const;
  // The same at many points, in blocks (one triangular solve with many right-hand sides:
  // several times faster than point by point).
  std::vector<double> variances(const std::vector<Eigen::Vector3d>& points) const;
  // log p(y | hyperparameters), Eq 2.30 of Rasmussen & Williams.
  double log_marginal_likelihood() const { return log_likelihood_; }
  const GpHyperparameters& hyperparameters() const { return hyper_; }
  const GpObservations& observations() const { return obs_; }
  // Jitter added to the diagonal of K (0 when none was needed).
  double jitter() const { return jitter_; }
  int size() const { return obs_.size(); }

 private:
  // Covariances between f(x) and each observation, in observation order.
  Eigen::VectorXd cross_covariance(const Eigen::Vector3d& x) const;

  GpObservations obs_;
  GpHyperparameters hyper_;
  Matern52 kernel_;
  Eigen::MatrixXd chol_;   // lower factor L
  Eigen::VectorXd alpha_;  // K^-1 y
  double log_likelihood_ = 0.0;
  double jitter_ = 0.0;
};

struct GpFitOptions {
  // Search ranges (log-uniform) for the hyperparameters fitted by marginal likelihood.
  double min_length_scale = 2.0;  // mm
  double max_length_scale = 200.0;
  double min_signal_std = 0.01;
  double max_signal_std = 1000.0;
  // The noise levels too (value_noise, gradient_noise), within these ranges; otherwise
  // they stay as given in `initial`.
  bool fit_noise = false;
  double min_value_noise = 0.005;  // units of f (mm for GPIS)
  double max_value_noise = 2.0;
  double min_gradient_noise = 1e-3;  // per component; 1e-3 ~ 0.08 degrees, 0.25 ~ 20
  double max_gradient_noise = 0.25;
  int sweeps = 1;  // alternating golden-section searches over each log parameter
  int golden_steps = 8;
  int nelder_mead_steps = 40;  // then Nelder-Mead in the log parameters (twice as many with
                               // the noise)
  double tolerance = 1e-3;     // of the simplex (log units) and of log p(y)
};

// Maximises log p(y) over length_scale and signal_std (and, with fit_noise, the two noise
// levels; otherwise noise fixed as given in `initial`): golden-section searches on each log
// parameter in turn, each started from a scan of 9 values over its range, then Nelder-Mead
// in the log parameters from there (about 60-100 factorisations for two parameters, about
// twice that for four). Returns the best hyperparameters; the regression built from them
// is GpRegression(observations, result).
GpHyperparameters fit_hyperparameters(const GpObservations& observations,
                                      const GpHyperparameters& initial,
                                      const GpFitOptions& options = {});

}  // namespace tactile::geom
