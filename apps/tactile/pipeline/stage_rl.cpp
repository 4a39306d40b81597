// The PPO stages, in process (ml/cmd_rl.cpp): `tactile rl train` then `tactile rl eval`
// on the reach task (a smoke test of the learner) and on the thesis' pressure task
// (Section 5.2), with the tuned baselines beside the policy and the training curves of
// Figures 5.4 and 5.5.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "in_process.hpp"
#include "line_plot.hpp"
#include "report_util.hpp"
#include "stage_functions.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {
namespace {

// The rows of training_log.csv (librl's training_log.hpp: iteration, ...,
// mean_episode_reward (column 10), mean_episode_length (11), ...).
std::vector<std::vector<double>> read_training_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot read the training log");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string field;
    std::vector<double> v;
    while (std::getline(fields, field, ',')) v.push_back(std::stod(field));
    if (v.size() < 11) throw Error(path, "a line has fewer than 11 columns");
    rows.push_back(std::move(v));
  }
  return rows;
}

// Mean episode reward per PPO update. The plot's axis starts at 0 and the reach task's
// rewards are negative: the cost (-reward) is drawn.
PlotSeries reward_curve(const std::string& path) {
  PlotSeries s{"mean episode cost (-reward)", {}, {}};
  for (const std::vector<double>& v : read_training_log(path)) {
    s.x.push_back(v[0]);
    s.y.push_back(-v[9]);
  }
  return s;
}

StageOutputs stopped_early() {
  StageOutputs stopped;
  stopped.complete = false;
  return stopped;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    throw Error(path, "not valid JSON");
  }
  return j;
}

std::string fixed(const nlohmann::json& value, int digits = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value.get<double>();
  return s.str();
}

// The training statistics (mean reward and length of the last 100 episodes) after
// `iteration` updates; empty when training was shorter.
std::vector<double> log_row(const std::string& path, int iteration) {
  for (const std::vector<double>& v : read_training_log(path)) {
    if (static_cast<int>(v[0]) == iteration) return {v[9], v[10]};
  }
  return {};
}

std::string pressure_table(const nlohmann::json& k, const nlohmann::json& evaluation,
                           const nlohmann::json& baselines, const std::vector<double>& at12) {
  std::ostringstream md;
  md << "# Pressure control with PPO (Section 5.2, Figures 5.4-5.5)\n\n"
     << "Surface " << k.at("pressure.surface").get<std::string>() << "'s simulated reconstruction, "
     << k.at("pressure.iterations").dump() << " PPO updates of 2048 steps, seed "
     << k.at("seed").dump() << "; deterministic actions on " << evaluation.at("episodes").dump()
     << " held-out episodes (at most 50 reward and 50 steps; doc/rl.md).\n\n"
     << "| controller | mean episode reward | mean episode length |\n| --- | --- | --- |\n"
     << "| PPO policy (this run) | " << fixed(evaluation.at("mean_episode_reward")) << " | "
     << fixed(evaluation.at("mean_episode_length")) << " |\n";
  const std::pair<const char*, const char*> rows[] = {{"fixed_offset", "best fixed offset"},
                                                      {"proportional", "tuned proportional"},
                                                      {"integral", "tuned integral"}};
  for (const auto& [key, name] : rows) {
    if (!baselines.contains(key)) continue;
    md << "| " << name << " | " << fixed(baselines.at(key).at("mean_episode_reward")) << " | "
       << fixed(baselines.at(key).at("mean_episode_length")) << " |\n";
  }
  md << "| thesis, real robot after 12 updates (Section 5.2) | ~12 | ~30 |\n";
  if (!at12.empty()) {
    md << "| this run's training statistics after 12 updates | " << fixed(at12[0]) << " | "
       << fixed(at12[1]) << " |\n";
  }
  return md.str();
}

}  // namespace

StageOutputs run_rl_pressure_stage(const StageContext& c) {
  const auto& k = c.config;
  const std::string log = c.folder + "/log.txt";
  const std::string policy = c.folder + "/policy";
  const std::vector<std::string> env = {"--env", "pressure", "--surface",
                                        argument(k.at("pressure.surface"))};
  const auto with_env = [&](std::vector<std::string> args) {
    args.insert(args.begin() + 2, env.begin(), env.end());
    return args;
  };
  c.progress.step(0, 3, "PPO training on the pressure task");
  require_success(run_subcommand(add_rl_command,
                                 with_env({"rl", "train", "--iterations",
                                           argument(k.at("pressure.iterations")), "--log-std-init",
                                           "-1", "--seed", argument(k.at("seed")), "-o", policy}),
                                 log),
                  "rl-pressure", log);
  if (interrupt_requested()) return stopped_early();
  c.progress.step(1, 3, "evaluation on held-out waypoints");
  const std::string eval_json = c.folder + "/evaluation.json";
  const std::string episodes = argument(k.at("pressure.eval_episodes"));
  require_success(run_subcommand(add_rl_command,
                                 with_env({"rl", "eval", "--policy", policy, "--episodes", episodes,
                                           "--json", eval_json}),
                                 log),
                  "rl-pressure", log);
  if (interrupt_requested()) return stopped_early();
  c.progress.step(2, 3, "tuned baselines");
  const std::string baselines_json = c.folder + "/baselines.json";
  require_success(
      run_subcommand(
          add_rl_command,
          with_env({"rl", "baselines", "--episodes", episodes, "--json", baselines_json}), log),
      "rl-pressure", log);
  const nlohmann::json evaluation = read_json(eval_json);
  const nlohmann::json baselines = read_json(baselines_json);
  const std::string text =
      pressure_table(k, evaluation, baselines, log_row(policy + "/training_log.csv", 12));
  geom::write_file_atomically(c.folder + "/rl-pressure.md",
                              [&](std::ostream& out) { out << text; });
  nlohmann::json table = {{"policy", evaluation}, {"baselines", baselines}};
  geom::write_file_atomically(c.folder + "/rl-pressure.json",
                              [&](std::ostream& out) { out << table.dump(2) << "\n"; });
  StageOutputs out;
  out.tables.push_back(
      {"Pressure control: PPO against tuned controllers", "rl-pressure.md", "rl-pressure.json"});
  for (const char* f : {"reward_curve.png", "episode_length_curve.png"}) {
    std::filesystem::copy_file(policy + "/" + f, c.folder + "/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  out.figures.push_back({"reward_curve.png", "Figure 5.4: mean episode reward per PPO update"});
  out.figures.push_back(
      {"episode_length_curve.png", "Figure 5.5: mean episode length per PPO update"});
  out.summary = {{"mean_episode_reward", evaluation.at("mean_episode_reward")},
                 {"mean_episode_length", evaluation.at("mean_episode_length")}};
  c.progress.step(3, 3);
  return out;
}

StageOutputs run_rl_reach_stage(const StageContext& c) {
  const auto& k = c.config;
  const std::string log = c.folder + "/log.txt";
  const std::string policy = c.folder + "/policy";
  c.progress.step(0, 2, "PPO training");
  require_success(
      run_subcommand(
          add_rl_command,
          {"rl", "train", "--env", "reach", "--iterations", argument(k.at("rl.iterations")),
           "--envs", argument(k.at("rl.envs")), "--n-steps", argument(k.at("rl.n_steps")), "--seed",
           argument(k.at("seed")), "-o", policy},
          log),
      "rl-reach", log);
  if (interrupt_requested()) return stopped_early();
  c.progress.step(1, 2, "evaluation of the saved policy");
  const std::string eval_json = c.folder + "/evaluation.json";
  require_success(run_subcommand(add_rl_command,
                                 {"rl", "eval", "--env", "reach", "--policy", policy, "--episodes",
                                  argument(k.at("rl.eval_episodes")), "--json", eval_json},
                                 log),
                  "rl-reach", log);
  const nlohmann::json evaluation = read_json(eval_json);

  const PlotSeries curve = reward_curve(policy + "/training_log.csv");
  write_line_plot_png(
      c.folder + "/rl_reach_training.png", {curve},
      {"PPO on the reach task", "PPO update", "mean episode cost (-reward)", 900, 600});
  std::ostringstream md;
  md << "# PPO on the reach task\n\n"
     << "The toy task of librl (doc/rl.md); the thesis' pressure task (Table 5.4) follows "
        "with its environment.\n\n"
     << "| quantity | this run |\n| --- | --- |\n"
     << "| PPO updates | " << k.at("rl.iterations").dump() << " |\n"
     << "| steps per update | " << k.at("rl.envs").get<int>() * k.at("rl.n_steps").get<int>()
     << " |\n"
     << "| mean episode reward, first update | " << -curve.y.front() << " |\n"
     << "| mean episode reward, last update | " << -curve.y.back() << " |\n"
     << "| evaluation episodes | " << evaluation.at("episodes").dump() << " |\n"
     << "| mean episode reward, saved policy | " << evaluation.at("mean_episode_reward").dump()
     << " |\n";
  const std::string text = md.str();
  geom::write_file_atomically(c.folder + "/rl-reach.md", [&](std::ostream& out) { out << text; });
  StageOutputs out;
  out.tables.push_back({"PPO on the reach task", "rl-reach.md", "evaluation.json"});
  out.figures.push_back({"rl_reach_training.png", "Mean episode cost (-reward) per PPO update"});
  out.summary = {{"mean_episode_reward", evaluation.at("mean_episode_reward")}};
  c.progress.step(2, 2);
  return out;
}

}  // namespace tactile::cli::pipeline
