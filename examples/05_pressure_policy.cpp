// Example 05: load a trained pressure-control policy (thesis Section 4.2.3, PPO) and let it
// act: the simulated OpenMANIPULATOR-X holds the tactile module on a waypoint of a
// reconstructed surface and the policy moves it along the estimated normal to keep the
// barometer in the optimal band [150, 250] counts.
//
//   example_05_pressure_policy POLICY_DIR [STEPS]
//
// POLICY_DIR is what `tactile rl train --env pressure -o POLICY_DIR` writes (policy.json and
// policy.pt; testdata/policies/pressure_tiny is a tiny one, see its README.md). Nothing is
// trained here: SavedPolicy::act evaluates the saved network with Eigen.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "tactile/geom/error.hpp"
#include "tactile/rl/policy.hpp"
#include "tactile/rl/pressure_control_env.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s POLICY_DIR [STEPS]\n", argv[0]);
    return 2;
  }
  using namespace tactile;
  try {
    const rl::SavedPolicy policy = rl::SavedPolicy::load(argv[1]);
    const int steps = argc == 3 ? std::atoi(argv[2]) : 10;

    // The environment the policy was trained on: thesis surface 3, probed in simulation
    // and reconstructed (the waypoints carry the reconstruction's error), 50-step episodes.
    const auto surface =
        rl::PressureSurface::reference("3", rl::PressureSurfaceOptions::defaults());
    const std::unique_ptr<rl::Env> env = rl::make_pressure_env(surface);
    if (env->observation_space().size() != policy.observation_size()) {
      throw InputError(argv[1], "the policy observes " + std::to_string(policy.observation_size()) +
                                    " values, the pressure environment gives " +
                                    std::to_string(env->observation_space().size()));
    }

    rl::Obs obs = env->reset(/*seed=*/1).first;
    double total = 0.0;
    for (int t = 0; t < steps; ++t) {
      const rl::Action action = policy.act(obs);  // deterministic (mean) action in [-1, 1]
      const rl::StepResult step = env->step(action);
      total += step.reward;
      // Observation 4 is the barometer (counts above the unloaded module).
      std::printf("step %2d  action %+.4f  barometer %7.2f  reward %.3f\n", t, action[0],
                  step.obs[4], step.reward);
      if (step.terminated || step.truncated) break;
      obs = step.obs;
    }
    std::printf("total reward %.3f\n", total);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
