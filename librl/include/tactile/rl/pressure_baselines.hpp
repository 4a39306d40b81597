#pragma once
// Hand-made controllers for the pressure-control task, the yardsticks a learnt policy must
// beat (issue 6, "How it is checked"): functions of the observation, like the policy, each
// tuned by grid search on training episodes.
//   fixed offset:  a = a0 (the same press for every waypoint; Eq 4.24's offset a0 * 5 mm);
//   proportional:  a = clamp(a0 + gain * (baro - target) / 100, -1, 1), on the barometer
//                  error (a > 0 retreats, so a positive gain backs off when pressing hard);
//   integral:      a = clamp(a_prev + gain * (baro - target) / 100, -1, 1), a_prev the last
//                  command the env reports (obs(kCommand)): the classic answer to an
//                  unknown per-waypoint offset, and the strongest hand-made yardstick.
#include <functional>
#include <vector>

#include "tactile/rl/env.hpp"
#include "tactile/rl/evaluate.hpp"

namespace tactile::rl {

struct ProportionalPressureController {
  double bias = -0.5;     // a0
  double gain = 0.0;      // per 100 counts of error
  double target = 200.0;  // counts, the middle of the optimal band [150, 250]

  Action operator()(const Obs& obs) const;  // obs(kBaro) is the barometer level
};

struct TunedController {
  ProportionalPressureController controller;  // gain 0 for the fixed offset
  EvaluationResult training;                  // on the tuning episodes
};

// Integral action in velocity form: the last command carries the integral of the error.
struct IntegralPressureController {
  double gain = 0.15;     // per 100 counts of error and step (tuned on surface 3)
  double target = 200.0;  // counts
  // Throws InputError when obs has no kCommand component (observe_command = false).
  Action operator()(const Obs& obs) const;
};

struct TunedIntegralController {
  IntegralPressureController controller;
  EvaluationResult training;
};

// The best a0 on a grid over [-1, 0] in steps of `step` (mean episode reward over
// `tuning`'s episodes). Throws InputError for step <= 0, and like evaluate_policy.
TunedController tune_fixed_offset(Env& env, const EvaluationOptions& tuning, double step = 0.02);

// The best (a0, gain) on a grid: a0 over [-1, 0] in steps of `bias_step`, gain over
// {0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1, 1.5, 2}. Throws like tune_fixed_offset.
TunedController tune_proportional(Env& env, const EvaluationOptions& tuning,
                                  double bias_step = 0.05);

// The best gain on {0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.75, 1, 1.5}. Throws like
// evaluate_policy and like the controller.
TunedIntegralController tune_integral(Env& env, const EvaluationOptions& tuning);

}  // namespace tactile::rl
