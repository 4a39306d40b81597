#pragma once
// What `tactile trajectory adjust` and `tactile experiment table-5.4` share: the
// controller that adjusts the waypoints (a trained policy directory, or the tuned
// proportional or integral baseline) and the adjustment's options on the command line.
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tactile/rl/policy.hpp"
#include "tactile/rl/pressure_baselines.hpp"
#include "tactile/rl/waypoint_adjustment.hpp"

namespace tactile::cli {

struct ControllerSettings {
  std::string policy;      // a `tactile rl train` directory
  std::string controller;  // "proportional" or "integral"
  // doc/results.md: the baselines tuned on surface 3's training episodes (proportional
  // a0 -0.5, gain 0.05; integral gain 0.15, its default when --gain is not given).
  double bias = -0.5;
  double gain = 0.05;
  bool gain_set = false;
  rl::AdjustmentOptions adjustment;
};

// --policy, --controller, --bias, --gain, --settle, --max-steps.
void add_controller_options(CLI::App& app, ControllerSettings& settings);

// The chosen controller, ready to act; the policy is loaded once. For a policy trained
// with `--incremental` or `--thesis-observation` (DIR/env.json), the adjustment's env
// takes that variant.
struct LoadedController {
  std::shared_ptr<const rl::SavedPolicy> policy;
  rl::PressureController act;
  rl::AdjustmentOptions adjustment;
  nlohmann::json description;  // {"kind": "policy"|"proportional", ...}
};

// Throws InputError("--policy", ...) when neither or both of --policy and --controller
// are given, what SavedPolicy::load throws for a missing or corrupt directory, and
// InputError(DIR, ...) for a policy of another observation or action size than the
// pressure env's on `surface`.
LoadedController load_controller(const ControllerSettings& settings,
                                 std::shared_ptr<const rl::PressureSurface> surface);

}  // namespace tactile::cli
