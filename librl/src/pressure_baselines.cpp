#include "tactile/rl/pressure_baselines.hpp"

#include <algorithm>
#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/rl/pressure_control_env.hpp"

namespace tactile::rl {

Action ProportionalPressureController::operator()(const Obs& obs) const {
  const double a = bias + gain * (obs(kBaro) - target) / 100.0;
  return Action::Constant(1, std::clamp(a, -1.0, 1.0));
}

Action IntegralPressureController::operator()(const Obs& obs) const {
  if (obs.size() <= kCommand) {
    throw InputError("integral controller", "the observation has no last command");
  }
  const double a = obs(kCommand) + gain * (obs(kBaro) - target) / 100.0;
  return Action::Constant(1, std::clamp(a, -1.0, 1.0));
}

namespace {

// The candidate with the highest mean episode reward on the tuning episodes (the first of
// equals). Tuned is TunedController or TunedIntegralController.
template <class Tuned, class Controller>
Tuned best_of(Env& env, const EvaluationOptions& tuning,
              const std::vector<Controller>& candidates) {
  Tuned best;
  best.training.mean_episode_reward = -1.0;
  for (const Controller& c : candidates) {
    EvaluationResult r = evaluate_policy(env, c, tuning);
    if (r.mean_episode_reward > best.training.mean_episode_reward) {
      best.controller = c;
      best.training = std::move(r);
    }
  }
  return best;
}

// a0 over [-1, 0] in steps of bias_step, for every gain.
std::vector<ProportionalPressureController> proportional_grid(double bias_step,
                                                              const std::vector<double>& gains) {
  if (!(bias_step > 0.0)) throw InputError("pressure baselines", "grid step must be positive");
  const int n = static_cast<int>(std::lround(1.0 / bias_step));
  std::vector<ProportionalPressureController> grid;
  for (double gain : gains) {
    for (int i = 0; i <= n; ++i) grid.push_back({-1.0 + i * bias_step, gain});
  }
  return grid;
}

}  // namespace

TunedController tune_fixed_offset(Env& env, const EvaluationOptions& tuning, double step) {
  return best_of<TunedController>(env, tuning, proportional_grid(step, {0.0}));
}

TunedController tune_proportional(Env& env, const EvaluationOptions& tuning, double bias_step) {
  return best_of<TunedController>(
      env, tuning,
      proportional_grid(bias_step, {0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0}));
}

TunedIntegralController tune_integral(Env& env, const EvaluationOptions& tuning) {
  std::vector<IntegralPressureController> grid;
  for (double gain : {0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5}) grid.push_back({gain});
  return best_of<TunedIntegralController>(env, tuning, grid);
}

}  // namespace tactile::rl
