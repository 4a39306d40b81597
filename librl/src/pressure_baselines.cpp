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

TunedController best_on_grid(Env& env, const EvaluationOptions& tuning, double bias_step,
                             const std::vector<double>& gains) {
  if (!(bias_step > 0.0)) throw InputError("pressure baselines", "grid step must be positive");
  TunedController best;
  best.training.mean_episode_reward = -1.0;
  const int n = static_cast<int>(std::lround(1.0 / bias_step));
  for (double gain : gains) {
    for (int i = 0; i <= n; ++i) {
      ProportionalPressureController c;
      c.bias = -1.0 + i * bias_step;
      c.gain = gain;
      EvaluationResult r = evaluate_policy(env, c, tuning);
      if (r.mean_episode_reward > best.training.mean_episode_reward) {
        best.controller = c;
        best.training = std::move(r);
      }
    }
  }
  return best;
}

}  // namespace

TunedController tune_fixed_offset(Env& env, const EvaluationOptions& tuning, double step) {
  return best_on_grid(env, tuning, step, {0.0});
}

TunedController tune_proportional(Env& env, const EvaluationOptions& tuning, double bias_step) {
  return best_on_grid(env, tuning, bias_step, {0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0});
}

TunedIntegralController tune_integral(Env& env, const EvaluationOptions& tuning) {
  TunedIntegralController best;
  best.training.mean_episode_reward = -1.0;
  for (double gain : {0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5}) {
    IntegralPressureController c;
    c.gain = gain;
    EvaluationResult r = evaluate_policy(env, c, tuning);
    if (r.mean_episode_reward > best.training.mean_episode_reward) {
      best.controller = c;
      best.training = std::move(r);
    }
  }
  return best;
}

}  // namespace tactile::rl
