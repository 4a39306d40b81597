#pragma once
// Active probing (issue 21, doc/probing.md "Active probing"): the next best touch from a
// Gaussian-process implicit surface's posterior (the expected reduction of its integrated
// variance, or its variance), among candidate approach points the arm reaches with the
// module's normal within its tilt limit.
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

#include "tactile/geom/gp_regression.hpp"
#include "tactile/sense/incremental_gp_variance.hpp"
#include "tactile/sense/integrated_variance.hpp"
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

// How NextBestTouch ranks the candidates.
enum class TouchCriterion {
  // The largest expected reduction of the posterior variance integrated over every
  // candidate's point by a touch there: its value and gradient observations
  // (IntegratedVarianceReduction::reduction; the default since stop 24).
  IntegratedVariance,
  // The same for a value observation alone (IntegratedVarianceReduction::value_reduction;
  // the default of stop 22).
  IntegratedValueVariance,
  // The largest posterior variance at the candidate itself.
  Variance,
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
                const ReachOptions& reach = {},
                TouchCriterion criterion = TouchCriterion::IntegratedVariance);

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

  // The reachable, unused candidate of the best score at (xy, height) (ties: the lowest
  // index); nullopt when none is left. The integrated criterion integrates over every
  // candidate's point, reachable or not, used or not.
  std::optional<std::size_t> next();
  // Posterior std (mm) at the candidates, as last computed by next() (0 for the
  // unreachable or used ones).
  const std::vector<double>& last_stddev() const { return stddev_; }
  const IncrementalGpVariance& model() const { return model_; }
  TouchCriterion criterion() const { return criterion_; }
  // The mean posterior variance of f over the candidates' points (IntegratedVarianceReduction's
  // integration points), whichever criterion ranks: how well the footprint is known (a
  // stopping rule can watch it).
  double integrated_variance() { return integrated().integrated_variance(); }

 private:
  // The integrated-variance model for the current heights, hyperparameters and contacts
  // (rebuilt lazily after either of the first two changed).
  const IntegratedVarianceReduction& integrated();

  std::vector<Eigen::Vector2d> candidates_;
  std::vector<bool> reachable_;
  std::vector<bool> used_;
  std::vector<double> heights_;
  std::vector<double> stddev_;
  std::vector<Eigen::Vector3d> contacts_;
  IncrementalGpVariance model_;
  TouchCriterion criterion_;
  std::optional<IntegratedVarianceReduction> integrated_;
};

}  // namespace tactile::sense
