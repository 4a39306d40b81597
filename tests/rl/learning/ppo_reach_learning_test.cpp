// Learning test (ctest label "learning"): PPO with its default options must clearly solve
// the reach task from scratch, fast.
#include <gtest/gtest.h>

#include <chrono>

#include "../rl_test_envs.hpp"
#include "tactile/rl/evaluate.hpp"
#include "tactile/rl/ppo.hpp"
#include "tactile/rl/training_log.hpp"
#include "tactile/rl/training_recipe.hpp"

namespace tactile::rl {
namespace {

// Random (unit Gaussian) policy: about -34 per 50-step episode; moving straight to the
// target and staying there: about -3.0 (reach_env.hpp).
constexpr double kSolvedMeanReward = -6.0;
constexpr double kWallBudgetSeconds = 30.0;

TEST(PpoLearning, SolvesReachFromScratchWithDefaultOptions) {
  const auto start = std::chrono::steady_clock::now();
  SyncVectorEnv envs = SyncVectorEnv::make(1, [](int) { return testing::make_reach(); });
  const TrainingRecipe recipe = training_recipe("reach");  // `rl train --env reach`'s defaults
  PpoOptions options;                                      // Stable-Baselines3's defaults
  options.n_steps = recipe.n_steps;
  options.log_std_init = recipe.log_std_init;
  options.seed = 1;
  PpoTrainer trainer(envs, options);
  trainer.learn(static_cast<std::int64_t>(recipe.iterations) * recipe.n_steps,
                [](const UpdateLog& l) { std::printf("%s\n", format_update_log(l).c_str()); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  auto eval_env = testing::make_reach();
  EvaluationOptions eval;
  eval.episodes = 50;
  eval.seed = 1000000;  // held-out episodes
  const EvaluationResult r = evaluate_policy(
      *eval_env, [&](const Obs& o) { return trainer.act(o); }, eval);
  std::printf("deterministic policy: mean episode reward %.3f over %d episodes, %.1f s\n",
              r.mean_episode_reward, eval.episodes, seconds);
  EXPECT_GT(r.mean_episode_reward, kSolvedMeanReward);
  EXPECT_LT(seconds, kWallBudgetSeconds);
}

}  // namespace
}  // namespace tactile::rl
