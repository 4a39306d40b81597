#pragma once
// What `tactile trajectory adjust` and `tactile experiment table-5.4` share: the
// controller that adjusts the waypoints (a trained policy directory, or the tuned
// proportional baseline) and the adjustment's options on the command line.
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
  std::string controller;  // "proportional"
  // doc/results.md: the proportional baseline tuned on surface 3's training episodes.
  double bias = -0.5;
  double gain = 0.05;
  rl::AdjustmentOptions adjustment;
};

// --policy, --controller, --bias, --gain, --settle, --max-steps.
void add_controller_options(CLI::App& app, ControllerSettings& settings);

// The chosen controller, ready to act; the policy is loaded once. For a policy trained
// with `--incremental` (DIR/env.json), the adjustment's env takes the incremental variant.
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
