#pragma once
// Active probing (issue 21, doc/probing.md "Active probing"): the next best touch from a
// Gaussian-process implicit surface's posterior variance, among candidate approach points
// the arm reaches with the module's normal within its tilt limit.
//
// The posterior variance of a GP depends on where it was observed, not on the observed
// values, so the planner keeps only the contacts' positions: one value observation (the
// signed distance, 0) and one gradient observation (the normal) per contact, the kernel
// and noise of geom::GpRegression (Matern 5/2, gp_regression.hpp), and a Cholesky factor
// grown by a 4-row block per contact (O(n^2) per contact instead of O(n^3)).
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

#include "tactile/geom/gp_regression.hpp"
#include "tactile/sense/omx_kinematics.hpp"

namespace tactile::sense {

struct ReachOptions {
  double pitch_rad = M_PI_2;  // requested tool pitch: straight down, as the simulator asks
  // Largest deviation of the reachable pitch from the requested one, i.e. of the module's
  // axis from vertical: 10 degrees of the compliant module's 35 degree tilt stop, leaving
  // 25 degrees for the surface's own slope.
  double max_tilt_rad = 10.0 * M_PI / 180.0;
  int heights = 5;  // heights sampled along the descent, both ends included (>= 2)
};

// True when the arm puts the contact point at (xy, z) for every sampled z from z_top
// (hover) down to z_bottom (the deepest descent) with a tool pitch within
// reach.max_tilt_rad of reach.pitch_rad. Throws InputError("reach", ...) for non-finite
// input, z_top < z_bottom, heights < 2 or a negative tilt limit.
bool vertical_approach_reachable(const OpenManipulatorX& arm, const Eigen::Vector2d& xy,
                                 double z_top, double z_bottom, const ReachOptions& reach = {});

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

 private:
  // Covariances of f(x) with the observations, 4 per contact (value, gradient x, y, z).
  Eigen::VectorXd cross(const Eigen::Vector3d& x) const;

  geom::GpHyperparameters hyper_;
  geom::Matern52 kernel_;
  std::vector<Eigen::Vector3d> points_;
  Eigen::MatrixXd factor_;  // capacity >= 4 n; the top-left 4n x 4n block is L
};

// The next best touch among fixed candidate approach points (vertical descents at xy).
class NextBestTouch {
 public:
  // Candidates are screened once with vertical_approach_reachable(arm, xy, z_top,
  // z_bottom, reach); the others are never chosen. Heights (the expected contact height
  // at each candidate, mm) start at (z_top + z_bottom) / 2 until set_heights(). Throws
  // InputError("planner", ...) for no candidates or a non-finite one, and what
  // vertical_approach_reachable and IncrementalGpVariance throw.
  NextBestTouch(const OpenManipulatorX& arm, std::vector<Eigen::Vector2d> candidates, double z_top,
                double z_bottom, const geom::GpHyperparameters& hyper,
                const ReachOptions& reach = {});

  const std::vector<Eigen::Vector2d>& candidates() const { return candidates_; }
  const std::vector<bool>& reachable() const { return reachable_; }
  const std::vector<bool>& used() const { return used_; }

  // Throws InputError("planner", ...) when the size differs from the candidates' or a
  // height is not finite.
  void set_heights(std::vector<double> heights);
  // Rebuilds the variance model with new hyperparameters from the contacts so far.
  void set_hyperparameters(const geom::GpHyperparameters& hyper);
  void add_contact(const Eigen::Vector3d& p);
  // A candidate that was probed (with or without contact) is not chosen again.
  void mark_used(std::size_t candidate);

  // The reachable, unused candidate of the largest posterior variance at (xy, height)
  // (ties: the lowest index); nullopt when none is left.
  std::optional<std::size_t> next();
  // Posterior std (mm) at the candidates, as last computed by next() (0 for the
  // unreachable or used ones).
  const std::vector<double>& last_stddev() const { return stddev_; }
  const IncrementalGpVariance& model() const { return model_; }

 private:
  std::vector<Eigen::Vector2d> candidates_;
  std::vector<bool> reachable_;
  std::vector<bool> used_;
  std::vector<double> heights_;
  std::vector<double> stddev_;
  std::vector<Eigen::Vector3d> contacts_;
  IncrementalGpVariance model_;
};

}  // namespace tactile::sense
