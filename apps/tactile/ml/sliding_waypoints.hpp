#pragma once
// Sliding trajectories made the thesis' way (Sections 4.2.2, 4.3.2, 5.4; Figure 4.23):
// surface 3 is probed (simulated) and reconstructed once, and each trajectory's waypoints
// are planned on that estimate with librl's planner. Without adjustment the arm goes to the
// planned poses as they are (Eq 4.24 with a = 0: pos = p_i). With adjustment, each
// texture's waypoints are adjusted on that texture's true surface by a controller (a
// trained policy, or a tuned baseline) and the stored poses pose_i are slid through.
// doc/texture.md, "Where the waypoints come from".
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments.hpp"
#include "pressure_controller_cli.hpp"
#include "tactile/sense/sliding_simulator.hpp"

namespace tactile::cli {

struct PlannedSlidingOptions {
  ExperimentSettings probing;  // the reconstruction: --seed, 20 mm grid, noise profile
  std::string method = "hermite";
  // The adjusting controller; the tuned integral baseline unless a policy is given.
  ControllerSettings controller = default_controller();
  int waypoints = 3;         // per trajectory
  double spacing_mm = 10.0;  // between waypoints, on the estimate
  // With adjustment: executions per texture and trajectory, each adjusted on its own, and
  // the arm's repeatability along the normal applied to the planned point before that.
  int executions = 1;
  double repeatability_std_mm = 0.2;

  static ControllerSettings default_controller();
};

struct PlannedSliding {
  std::vector<sense::SlidingTrajectory> unadjusted;  // per trajectory, the planned poses
  // Per texture, per trajectory, per execution: the adjusted poses (filled only when asked
  // for).
  std::map<std::string, std::vector<std::vector<sense::SlidingTrajectory>>> adjusted;
  // The estimate, the waypoints, the first execution's adjustment per texture and
  // trajectory, and how every adjustment ended (waypoints.json).
  nlohmann::json summary;
};

// Plans `trajectories` trajectories on one reconstruction of surface 3; trajectory k starts
// where sense::thesis_trajectories' k-th does and runs along +x (across the ridges). With
// `adjust`, adjusts them on each of `textures`. Throws InputError("sliding plan", ...) when a
// trajectory keeps fewer than two reachable waypoints, and what probing, the planner and
// the controller throw.
PlannedSliding plan_sliding_trajectories(const std::vector<std::string>& textures, int trajectories,
                                         bool adjust, const PlannedSlidingOptions& options);

}  // namespace tactile::cli
