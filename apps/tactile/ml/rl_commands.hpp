#pragma once
// `tactile rl train|eval|baselines` as functions (ml/cmd_rl.cpp): the command parses its
// options into these structs; the pipeline's PPO stages fill them from the configuration
// and read the results from the return values.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tactile/rl/evaluate.hpp"
#include "tactile/rl/training_log.hpp"

namespace tactile::cli {

// Which environment, and for `pressure` which surface (written to DIR/env.json by `train`,
// the defaults of `eval`).
struct RlEnvChoice {
  std::string env = "reach";  // reach | pressure
  std::string surface = "3";  // a reference surface, unless mesh is given
  std::string mesh;
  bool incremental = false;
  bool thesis_observation = false;  // the thesis' 8 values, without the last command

  nlohmann::json to_json() const;
};

// Unset sizes come from the environment's training recipe (tactile/rl/training_recipe.hpp):
// `rl train --env pressure` alone trains the documented policy.
struct RlTrainOptions {
  RlEnvChoice env;
  std::optional<int> iterations;
  int envs = 1;
  std::optional<int> n_steps;
  std::uint64_t seed = 0;
  std::optional<double> log_std_init;
  std::string output;  // DIR: policy.pt, policy.json, env.json, training_log.csv, curves
};
// The log of every PPO update. Throws InputError for a missing output, sizes below 1 or an
// unknown environment (before any work).
std::vector<rl::UpdateLog> rl_train(const RlTrainOptions& options);

struct RlEvalOptions {
  RlEnvChoice env;
  std::string policy;  // a `rl train` folder
  int episodes = 10;
  std::uint64_t seed = 1000000;  // away from training seeds
  std::string json;              // optional: the result as JSON
};
// {"env", "environment", "policy", "seed", "episodes", "mean_episode_reward",
//  "mean_episode_length", "episode_rewards", "episode_lengths"}. Throws InputError for a
// policy of another observation or action size than the environment's.
nlohmann::json rl_eval(const RlEvalOptions& options);

struct RlBaselineOptions {
  RlEnvChoice env{"pressure", "3", "", false, false};
  int episodes = 200;
  std::uint64_t seed = 1000000;  // held-out episodes, as `eval`
  std::string json;              // optional: the result as JSON
};
// {"env", "episodes", "seed", "fixed_offset", "proportional", "integral"}, each controller
// with its tuned parameters and held-out mean episode reward and length.
nlohmann::json rl_baselines(const RlBaselineOptions& options);

}  // namespace tactile::cli
