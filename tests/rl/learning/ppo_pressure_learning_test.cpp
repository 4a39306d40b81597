// Learning test (ctest label "learning"): PPO, trained with the pressure task's recipe
// (training_recipe.hpp: what `tactile rl train --env pressure` runs with no options), learns
// the thesis' pressure control from scratch on the default environment (surface 3's
// simulated reconstruction) for 4 of 5 seeds, and beats the tuned fixed offset and the tuned
// proportional controller on held-out waypoints (issue 6, "How it is checked"). The tuned integral
// controller is printed next to them: the strongest hand-made yardstick (doc/results.md).
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>

#include "tactile/rl/evaluate.hpp"
#include "tactile/rl/ppo.hpp"
#include "tactile/rl/pressure_baselines.hpp"
#include "tactile/rl/pressure_control_env.hpp"
#include "tactile/rl/training_log.hpp"
#include "tactile/rl/training_recipe.hpp"

namespace tactile::rl {
namespace {

// The targets, for at least 4 of the 5 seeds.
constexpr double kMinMeanReward = 40.0;  // of 50
constexpr double kMinMeanLength = 45.0;  // of 50
constexpr int kSeeds = 5;
constexpr int kMinSeedsReaching = 4;
// The 3 minutes of wall time on 2 cores, checked as this process's CPU time: the
// shared CI machine is often loaded (wall 166-216 s per seed at a load of 8 on 2 cores,
// about 45 s on an idle one).
constexpr double kCpuBudgetSeconds = 180.0;

std::shared_ptr<const PressureSurface> default_surface() {
  static const auto surface = PressureSurface::reference("3", PressureSurfaceOptions::defaults());
  return surface;
}

EvaluationOptions held_out() {
  EvaluationOptions o;
  o.episodes = 100;
  o.seed = 1000000;
  return o;
}

EvaluationResult train_and_evaluate(std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  SyncVectorEnv envs =
      SyncVectorEnv::make(1, [](int) { return make_pressure_env(default_surface()); });
  // Stable-Baselines3's defaults but for the recipe's fields, exactly as `rl train` builds them.
  const TrainingRecipe recipe = training_recipe("pressure");
  PpoOptions options;
  options.n_steps = recipe.n_steps;
  options.log_std_init = recipe.log_std_init;
  options.seed = seed;
  PpoTrainer trainer(envs, options);
  trainer.learn(static_cast<std::int64_t>(recipe.iterations) * recipe.n_steps,
                [](const UpdateLog& l) {
                  if (l.iteration % 20 == 0) std::printf("%s\n", format_update_log(l).c_str());
                });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  auto env = make_pressure_env(default_surface());
  const EvaluationResult r = evaluate_policy(
      *env, [&](const Obs& o) { return trainer.act(o); }, held_out());
  std::printf(
      "seed %llu: deterministic policy %.2f reward, %.2f length, trained in %.0f s (%.0f s CPU)\n",
      static_cast<unsigned long long>(seed), r.mean_episode_reward, r.mean_episode_length, seconds,
      cpu_seconds);
  EXPECT_LT(cpu_seconds, kCpuBudgetSeconds) << "seed " << seed;
  return r;
}

TEST(PpoPressureLearning, LearnsPressureControlAndBeatsTunedControllers) {
  auto env = make_pressure_env(default_surface());
  EvaluationOptions tuning;
  tuning.episodes = 50;
  tuning.seed = 0;
  const TunedController fixed = tune_fixed_offset(*env, tuning);
  const TunedController proportional = tune_proportional(*env, tuning, 0.1);
  const TunedIntegralController integral = tune_integral(*env, tuning);
  const double fixed_score =
      evaluate_policy(*env, fixed.controller, held_out()).mean_episode_reward;
  const double proportional_score =
      evaluate_policy(*env, proportional.controller, held_out()).mean_episode_reward;
  const double integral_score =
      evaluate_policy(*env, integral.controller, held_out()).mean_episode_reward;
  std::printf(
      "fixed offset %.2f: %.2f; proportional (%.2f, gain %.2f): %.2f; integral (gain %.2f): "
      "%.2f\n",
      fixed.controller.bias, fixed_score, proportional.controller.bias,
      proportional.controller.gain, proportional_score, integral.controller.gain, integral_score);
  int reaching = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const EvaluationResult r = train_and_evaluate(static_cast<std::uint64_t>(seed));
    if (r.mean_episode_reward >= kMinMeanReward && r.mean_episode_length >= kMinMeanLength) {
      ++reaching;
    }
    EXPECT_GT(r.mean_episode_reward, fixed_score) << "seed " << seed;
    EXPECT_GT(r.mean_episode_reward, proportional_score) << "seed " << seed;
  }
  EXPECT_GE(reaching, kMinSeedsReaching)
      << "seeds reaching " << kMinMeanReward << " reward and " << kMinMeanLength << " length";
}

}  // namespace
}  // namespace tactile::rl
