// `tactile rl train|eval|baselines|act`: PPO on an environment of librl, the evaluation
// of a saved policy, the tuned hand-made controllers, and a saved policy run on recorded
// observations (doc/rl.md). Environments: `reach` (the toy task) and `pressure` (the thesis'
// pressure control, Section 4.2.3, on a simulated probing session's reconstruction).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "line_plot.hpp"
#include "rl_commands.hpp"
#include "seed_study.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/rl/evaluate.hpp"
#include "tactile/rl/policy.hpp"
#include "tactile/rl/ppo.hpp"
#include "tactile/rl/pressure_baselines.hpp"
#include "tactile/rl/pressure_control_env.hpp"
#include "tactile/rl/reach_env.hpp"
#include "tactile/rl/time_limit.hpp"
#include "tactile/rl/training_log.hpp"
#include "tactile/rl/training_recipe.hpp"
#include "tactile/sense/numeric_table.hpp"

namespace tactile::cli {

nlohmann::json RlEnvChoice::to_json() const {
  return {{"env", env},
          {"surface", surface},
          {"mesh", mesh},
          {"incremental", incremental},
          {"thesis_observation", thesis_observation}};
}

namespace {

constexpr int kEpisodeSteps = 50;  // the thesis' episodes

// Builds environments; the pressure task's surface (probing simulation + reconstruction)
// is computed once and shared by every copy.
class EnvFactory {
 public:
  explicit EnvFactory(const RlEnvChoice& choice) : choice_(choice) {
    if (choice.env == "pressure") {
      const rl::PressureSurfaceOptions options = rl::PressureSurfaceOptions::defaults();
      surface_ = choice.mesh.empty() ? rl::PressureSurface::reference(choice.surface, options)
                                     : rl::PressureSurface::from_mesh_file(choice.mesh, options);
      std::printf(
          "pressure env: %zu waypoints on %s, reconstruction error along the axis "
          "%.2f mm RMS\n",
          surface_->waypoints().size(),
          choice.mesh.empty() ? ("surface " + choice.surface).c_str() : choice.mesh.c_str(),
          surface_->rms_gap_mm());
    } else if (choice.env != "reach") {
      throw InputError("rl",
                       "unknown environment '" + choice.env + "' (available: reach, pressure)");
    }
  }
  std::unique_ptr<rl::Env> make() const {
    if (choice_.env == "reach") {
      return std::make_unique<rl::TimeLimit>(std::make_unique<rl::ReachEnv>(), kEpisodeSteps);
    }
    rl::PressureControlOptions options;
    options.incremental = choice_.incremental;
    options.observe_command = !choice_.thesis_observation;
    return rl::make_pressure_env(surface_, options);
  }

 private:
  RlEnvChoice choice_;
  std::shared_ptr<const rl::PressureSurface> surface_;
};

void add_env_options(CLI::App* app, RlEnvChoice& choice) {
  app->add_option("--env", choice.env, "environment: reach, pressure")->capture_default_str();
  app->add_option("--surface", choice.surface, "pressure: reference surface name")
      ->capture_default_str();
  app->add_option("--mesh", choice.mesh, "pressure: ground-truth mesh file instead (STL/OBJ/PLY)");
  app->add_flag("--incremental", choice.incremental,
                "pressure: the action moves from the last command, not from p_i");
  app->add_flag("--thesis-observation", choice.thesis_observation,
                "pressure: observe the thesis' 8 values only (no last command)");
}

// Figures 5.4 and 5.5: mean episode reward and length per training iteration.
void write_training_curves(const std::string& dir, const std::vector<rl::UpdateLog>& logs) {
  cli::PlotSeries reward{"mean episode reward", {}, {}}, length{"mean episode length", {}, {}};
  for (const rl::UpdateLog& l : logs) {
    if (!std::isfinite(l.mean_episode_reward)) continue;
    reward.x.push_back(l.iteration);
    reward.y.push_back(l.mean_episode_reward);
    length.x.push_back(l.iteration);
    length.y.push_back(l.mean_episode_length);
  }
  if (reward.x.empty()) return;  // no episode ended: nothing to draw
  cli::write_line_plot_png(dir + "/reward_curve.png", {reward},
                           {"Mean episode reward (Figure 5.4)", "iteration", "reward", 900, 600});
  cli::write_line_plot_png(dir + "/episode_length_curve.png", {length},
                           {"Mean episode length (Figure 5.5)", "iteration", "steps", 900, 600});
}

void print_progress(const rl::UpdateLog& log, int iterations, double elapsed_s) {
  const double eta = elapsed_s / log.iteration * (iterations - log.iteration);
  std::printf("%s | ETA %.0f s\n", rl::format_update_log(log).c_str(), eta);
  std::fflush(stdout);
}

}  // namespace

std::vector<rl::UpdateLog> rl_train(const RlTrainOptions& o) {
  if (o.output.empty()) throw InputError("rl train", "an output folder -o DIR is required");
  const rl::TrainingRecipe recipe = rl::training_recipe(o.env.env);  // unknown names fail here
  const int iterations = o.iterations.value_or(recipe.iterations);
  const int n_steps = o.n_steps.value_or(recipe.n_steps);
  const double log_std_init = o.log_std_init.value_or(recipe.log_std_init);
  if (iterations < 1 || o.envs < 1 || n_steps < 1) {
    throw InputError("rl train", "--iterations, --envs and --n-steps must be at least 1");
  }
  const EnvFactory factory(o.env);  // the pressure task's surface, once for every copy
  rl::SyncVectorEnv envs = rl::SyncVectorEnv::make(o.envs, [&](int) { return factory.make(); });
  rl::PpoOptions options;
  options.n_steps = n_steps;
  options.seed = o.seed;
  options.log_std_init = log_std_init;
  rl::PpoTrainer trainer(envs, options);
  std::printf("training: %d updates x %d steps x %d copies, initial log sigma %g, seed %llu\n",
              iterations, n_steps, o.envs, log_std_init, static_cast<unsigned long long>(o.seed));
  const auto start = std::chrono::steady_clock::now();
  std::vector<rl::UpdateLog> logs;
  for (int i = 0; i < iterations; ++i) {
    logs.push_back(trainer.iterate());
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_progress(logs.back(), iterations, elapsed);
  }
  trainer.save(o.output);
  rl::write_training_log_csv(o.output + "/training_log.csv", logs);
  write_training_curves(o.output, logs);
  geom::write_file_atomically(o.output + "/env.json",
                              [&](std::ostream& out) { out << o.env.to_json().dump(2) << "\n"; });
  std::printf(
      "policy written to %s (policy.pt, policy.json, env.json, training_log.csv, "
      "reward_curve.png, episode_length_curve.png)\n",
      o.output.c_str());
  return logs;
}

nlohmann::json rl_eval(const RlEvalOptions& o) {
  if (o.policy.empty()) throw InputError("rl eval", "a policy folder --policy DIR is required");
  if (o.episodes < 1) throw InputError("rl eval", "--episodes must be at least 1");
  const rl::SavedPolicy policy = rl::SavedPolicy::load(o.policy);
  const EnvFactory factory(o.env);
  std::unique_ptr<rl::Env> env = factory.make();
  if (policy.observation_size() != env->observation_space().size() ||
      policy.action_size() != env->action_space().size()) {
    throw InputError(o.policy, "policy for observations of size " +
                                   std::to_string(policy.observation_size()) + ", environment '" +
                                   o.env.env + "' has " +
                                   std::to_string(env->observation_space().size()));
  }
  rl::EvaluationOptions eval;
  eval.episodes = o.episodes;
  eval.seed = o.seed;
  const rl::EvaluationResult r = rl::evaluate_policy(
      *env, [&](const rl::Obs& obs) { return policy.act(obs); }, eval);
  std::printf("%d episodes: mean episode reward %.4f, mean episode length %.2f\n", o.episodes,
              r.mean_episode_reward, r.mean_episode_length);
  nlohmann::json j = {{"env", o.env.env},
                      {"environment", o.env.to_json()},
                      {"policy", o.policy},
                      {"seed", o.seed},
                      {"episodes", o.episodes},
                      {"mean_episode_reward", r.mean_episode_reward},
                      {"mean_episode_length", r.mean_episode_length}};
  for (const rl::EpisodeStats& e : r.episodes) {
    j["episode_rewards"].push_back(e.total_reward);
    j["episode_lengths"].push_back(e.length);
  }
  if (!o.json.empty()) {
    geom::write_file_atomically(o.json, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  }
  return j;
}

// The hand-made controllers of pressure_baselines.hpp, tuned on episodes 0..N-1 and
// evaluated on the held-out episodes SEED..SEED+N-1.
nlohmann::json rl_baselines(const RlBaselineOptions& o) {
  if (o.env.env != "pressure")
    throw InputError("rl baselines", "only --env pressure has baselines");
  if (o.episodes < 1) throw InputError("rl baselines", "--episodes must be at least 1");
  const EnvFactory factory(o.env);
  std::unique_ptr<rl::Env> env = factory.make();
  rl::EvaluationOptions tuning, held_out;
  tuning.episodes = held_out.episodes = o.episodes;
  tuning.seed = 0;
  held_out.seed = o.seed;
  nlohmann::json j = {{"env", o.env.to_json()}, {"episodes", o.episodes}, {"seed", o.seed}};
  const auto report = [&](const char* name, const rl::TunedController& t) {
    const rl::EvaluationResult r = rl::evaluate_policy(*env, t.controller, held_out);
    std::printf(
        "%-13s a0 %+.2f gain %.2f: held-out mean episode reward %.3f, length %.2f "
        "(tuning %.3f)\n",
        name, t.controller.bias, t.controller.gain, r.mean_episode_reward, r.mean_episode_length,
        t.training.mean_episode_reward);
    j[name] = {{"bias", t.controller.bias},
               {"gain", t.controller.gain},
               {"mean_episode_reward", r.mean_episode_reward},
               {"mean_episode_length", r.mean_episode_length}};
  };
  report("fixed_offset", rl::tune_fixed_offset(*env, tuning));
  report("proportional", rl::tune_proportional(*env, tuning));
  if (!o.env.thesis_observation) {  // integral action needs the last command
    const rl::TunedIntegralController t = rl::tune_integral(*env, tuning);
    const rl::EvaluationResult r = rl::evaluate_policy(*env, t.controller, held_out);
    std::printf("%-13s gain %.2f: held-out mean episode reward %.3f, length %.2f (tuning %.3f)\n",
                "integral", t.controller.gain, r.mean_episode_reward, r.mean_episode_length,
                t.training.mean_episode_reward);
    j["integral"] = {{"gain", t.controller.gain},
                     {"mean_episode_reward", r.mean_episode_reward},
                     {"mean_episode_length", r.mean_episode_length}};
  }
  if (!o.json.empty()) {
    geom::write_file_atomically(o.json, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  }
  return j;
}

namespace {

struct ActOptions {
  std::string policy;
  std::string observations;          // CSV, one observation per line
  std::vector<std::string> columns;  // the observation's columns in order (default: all but t)
  std::string output;
};

// The observation columns of `table`: the named ones, or every column but a time column.
std::vector<std::size_t> observation_columns(const sense::NumericTable& table,
                                             const ActOptions& o) {
  std::vector<std::size_t> picked;
  if (!o.columns.empty()) {
    for (const std::string& name : o.columns) picked.push_back(table.column(name, o.observations));
    return picked;
  }
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    if (table.columns[i] != "t") picked.push_back(i);
  }
  return picked;
}

// The saved policy's deterministic action for every recorded observation: to check a
// policy against a real robot's log, or to run it offline. A NaN (a dropped sample in the
// recording) is an error, not an action.
int run_act(const ActOptions& o) {
  if (o.policy.empty()) throw InputError("rl act", "a policy folder --policy DIR is required");
  if (o.observations.empty() || o.output.empty()) {
    throw InputError("rl act", "--observations F.csv and -o OUT.csv are required");
  }
  const rl::SavedPolicy policy = rl::SavedPolicy::load(o.policy);
  const sense::NumericTable table = sense::read_numeric_table(o.observations);
  const std::vector<std::size_t> columns = observation_columns(table, o);
  if (static_cast<int>(columns.size()) != policy.observation_size()) {
    throw InputError(o.observations, "has " + std::to_string(columns.size()) +
                                         " observation columns, the policy takes " +
                                         std::to_string(policy.observation_size()));
  }
  const bool has_time =
      std::find(table.columns.begin(), table.columns.end(), "t") != table.columns.end();
  std::ostringstream csv;
  csv.precision(17);
  csv << (has_time ? "t," : "");
  for (int k = 0; k < policy.action_size(); ++k) csv << (k ? ",action_" : "action_") << k;
  csv << "\n";
  rl::Obs obs(policy.observation_size());
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      obs(static_cast<Eigen::Index>(i)) = table.values(r, static_cast<Eigen::Index>(columns[i]));
      if (!std::isfinite(obs(static_cast<Eigen::Index>(i)))) {
        throw InputError(o.observations, "line " + std::to_string(r + 2) + ": column '" +
                                             table.columns[columns[i]] +
                                             "' is not a finite number");
      }
    }
    const rl::Action a = policy.act(obs);
    if (has_time) csv << table.col("t", o.observations)(r) << ",";
    for (Eigen::Index k = 0; k < a.size(); ++k) csv << (k ? "," : "") << a(k);
    csv << "\n";
  }
  const std::string text = csv.str();
  geom::write_file_atomically(o.output, [&](std::ostream& out) { out << text; });
  std::printf("%lld actions written to %s\n", static_cast<long long>(table.values.rows()),
              o.output.c_str());
  return 0;
}

// One seed of `rl train --seeds S`: trains into `folder`, then scores the policy on the
// held-out episodes that `rl eval` runs by default (seeds 1000000 + k, away from training).
SeedRun train_and_score(RlTrainOptions o, std::uint64_t seed, const std::string& folder,
                        int score_episodes) {
  o.seed = seed;
  o.output = folder;
  const std::vector<rl::UpdateLog> logs = rl_train(o);
  RlEvalOptions e;
  e.env = o.env;
  e.policy = folder;
  e.episodes = score_episodes;
  const nlohmann::json score = rl_eval(e);
  double final_reward = std::numeric_limits<double>::quiet_NaN();  // no episode ended
  for (auto it = logs.rbegin(); it != logs.rend(); ++it) {
    if (std::isfinite(it->mean_episode_reward)) {
      final_reward = it->mean_episode_reward;
      break;
    }
  }
  SeedRun r;
  r.values = {{"training_reward_last_update", final_reward},
              {"held_out_reward", score.at("mean_episode_reward").get<double>()},
              {"held_out_length", score.at("mean_episode_length").get<double>()}};
  return r;
}

// `eval` takes the environment the policy was trained on (DIR/env.json) unless told.
void default_env_from_policy(RlEvalOptions& o, const CLI::App& e) {
  if (o.policy.empty()) return;
  const std::string path = o.policy + "/env.json";
  std::ifstream in(path);
  if (!in) return;
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, "not valid JSON");
  }
  if (e.count("--env") == 0) o.env.env = j.value("env", o.env.env);
  if (e.count("--surface") == 0) o.env.surface = j.value("surface", o.env.surface);
  if (e.count("--mesh") == 0) o.env.mesh = j.value("mesh", o.env.mesh);
  if (e.count("--incremental") == 0) o.env.incremental = j.value("incremental", false);
  if (e.count("--thesis-observation") == 0) {
    o.env.thesis_observation = j.value("thesis_observation", false);
  }
}

}  // namespace

Command add_rl_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("rl", "Train (PPO) and evaluate control policies");
  app->require_subcommand(1);
  auto train = std::make_shared<RlTrainOptions>();
  CLI::App* t = app->add_subcommand(
      "train",
      "Train a PPO policy from scratch. The defaults are the environment's recipe (doc/rl.md): "
      "--env pressure trains 120 updates x 2048 steps from log sigma -1, 48.0-49.2 of 50 over "
      "five seeds in about 35 s of CPU");
  add_env_options(t, train->env);
  t->add_option("--iterations", train->iterations,
                "PPO updates [the environment's recipe: pressure 120, reach 20]");
  t->add_option("--envs", train->envs, "parallel copies of the environment")->capture_default_str();
  t->add_option("--n-steps", train->n_steps, "steps per copy per update [recipe: 2048]");
  t->add_option("--log-std-init", train->log_std_init,
                "initial log sigma of the policy [recipe: pressure -1, reach 0]");
  t->add_option("--seed", train->seed, "seed of everything random")->capture_default_str();
  t->add_option("-o,--output", train->output, "output folder (policy.pt, policy.json, log)");
  auto study = std::make_shared<SeedStudyOptions>();
  add_seed_study_options(*t, *study);
  auto score_episodes = std::make_shared<int>(10);
  t->add_option("--score-episodes", *score_episodes,
                "seed study: held-out episodes that score each seed's policy (as rl eval)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  auto eval = std::make_shared<RlEvalOptions>();
  CLI::App* e = app->add_subcommand("eval", "Evaluate a saved policy's deterministic action");
  e->add_option("--policy", eval->policy, "policy folder written by `rl train`");
  add_env_options(e, eval->env);
  e->add_option("--episodes", eval->episodes, "episodes to run")->capture_default_str();
  e->add_option("--seed", eval->seed, "episode k is reset with SEED + k")->capture_default_str();
  e->add_option("--json", eval->json, "write mean_episode_reward, mean_episode_length, episodes");
  auto baselines = std::make_shared<RlBaselineOptions>();
  CLI::App* b = app->add_subcommand(
      "baselines", "Tune and evaluate the fixed-offset and proportional pressure controllers");
  add_env_options(b, baselines->env);
  b->add_option("--episodes", baselines->episodes, "tuning and held-out episodes")
      ->capture_default_str();
  b->add_option("--seed", baselines->seed, "held-out episode k is reset with SEED + k")
      ->capture_default_str();
  b->add_option("--json", baselines->json, "write both controllers and their scores");
  auto act = std::make_shared<ActOptions>();
  CLI::App* a = app->add_subcommand(
      "act", "Run a saved policy's deterministic action on recorded observations (CSV)");
  a->add_option("--policy", act->policy, "policy folder written by `rl train`");
  a->add_option("--observations", act->observations,
                "CSV with a header, one observation per line (a column t is kept as time)");
  a->add_option("--columns", act->columns,
                "the observation's columns in order (default: all but t)")
      ->delimiter(',');
  a->add_option("-o,--output", act->output, "CSV of the actions (t, action_0, ...)");
  Command merge = add_seed_merge_command(*app);
  return {app, [train, eval, baselines, act, t, e, b, a, study, score_episodes, merge] {
            if (t->parsed() && study->active()) {
              return run_seed_study(
                  *study, study_identity(*t, "rl train"), train->seed, train->output,
                  [&](std::size_t, std::uint64_t seed, const std::string& folder) {
                    return train_and_score(*train, seed, folder, *score_episodes);
                  });
            }
            if (t->parsed()) {
              rl_train(*train);
              return 0;
            }
            if (merge.app->parsed()) return merge.run();
            if (b->parsed()) {
              rl_baselines(*baselines);
              return 0;
            }
            if (a->parsed()) return run_act(*act);
            default_env_from_policy(*eval, *e);
            rl_eval(*eval);
            return 0;
          }};
}

}  // namespace tactile::cli
