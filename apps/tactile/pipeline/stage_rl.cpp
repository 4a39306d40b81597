// The PPO stages, through the functions of `tactile rl` (ml/rl_commands.hpp): train, then eval
// on the reach task (a smoke test of the learner) and on the thesis' pressure task
// (Section 5.2), with the tuned baselines beside the policy and the training curves of
// Figures 5.4 and 5.5.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "line_plot.hpp"
#include "ml/rl_commands.hpp"
#include "report_util.hpp"
#include "stage_functions.hpp"
#include "stage_log.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {
namespace {

// Mean episode reward per PPO update. The plot's axis starts at 0 and the reach task's
// rewards are negative: the cost (-reward) is drawn.
PlotSeries reward_curve(const std::vector<rl::UpdateLog>& logs) {
  PlotSeries s{"mean episode cost (-reward)", {}, {}};
  for (const rl::UpdateLog& l : logs) {
    if (!std::isfinite(l.mean_episode_reward)) continue;
    s.x.push_back(l.iteration);
    s.y.push_back(-l.mean_episode_reward);
  }
  return s;
}

StageOutputs stopped_early() {
  StageOutputs stopped;
  stopped.complete = false;
  return stopped;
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
std::vector<double> log_row(const std::vector<rl::UpdateLog>& logs, int iteration) {
  for (const rl::UpdateLog& l : logs) {
    if (l.iteration == iteration) return {l.mean_episode_reward, l.mean_episode_length};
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

RlEnvChoice pressure_env(const StageContext& c) {
  RlEnvChoice env;
  env.env = "pressure";
  env.surface = c.config.at("pressure.surface").get<std::string>();
  return env;
}

}  // namespace

StageOutputs run_rl_pressure_stage(const StageContext& c) {
  const auto& k = c.config;
  const std::string log = c.folder + "/log.txt";
  RlTrainOptions train;
  train.env = pressure_env(c);
  train.iterations = k.at("pressure.iterations").get<int>();
  train.seed = k.at("seed").get<std::uint64_t>();
  train.output = c.folder + "/policy";  // the policy of table-5.4 and section-5.5
  c.progress.step(0, 3, "PPO training on the pressure task");
  const std::vector<rl::UpdateLog> logs = with_output_to_log(log, [&] { return rl_train(train); });
  if (interrupt_requested()) return stopped_early();
  c.progress.step(1, 3, "evaluation on held-out waypoints");
  RlEvalOptions eval;
  eval.env = train.env;
  eval.policy = train.output;
  eval.episodes = k.at("pressure.eval_episodes").get<int>();
  eval.json = c.folder + "/evaluation.json";
  const nlohmann::json evaluation = with_output_to_log(log, [&] { return rl_eval(eval); });
  if (interrupt_requested()) return stopped_early();
  c.progress.step(2, 3, "tuned baselines");
  RlBaselineOptions tuned;
  tuned.env = train.env;
  tuned.episodes = eval.episodes;
  tuned.json = c.folder + "/baselines.json";
  const nlohmann::json baselines = with_output_to_log(log, [&] { return rl_baselines(tuned); });
  const std::string text = pressure_table(k, evaluation, baselines, log_row(logs, 12));
  geom::write_file_atomically(c.folder + "/rl-pressure.md",
                              [&](std::ostream& out) { out << text; });
  nlohmann::json table = {{"policy", evaluation}, {"baselines", baselines}};
  geom::write_file_atomically(c.folder + "/rl-pressure.json",
                              [&](std::ostream& out) { out << table.dump(2) << "\n"; });
  StageOutputs out;
  out.tables.push_back(
      {"Pressure control: PPO against tuned controllers", "rl-pressure.md", "rl-pressure.json"});
  for (const char* f : {"reward_curve.png", "episode_length_curve.png"}) {
    std::filesystem::copy_file(train.output + "/" + f, c.folder + "/" + f,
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
  RlTrainOptions train;
  train.env.env = "reach";
  train.iterations = k.at("rl.iterations").get<int>();
  train.envs = k.at("rl.envs").get<int>();
  train.n_steps = k.at("rl.n_steps").get<int>();
  train.seed = k.at("seed").get<std::uint64_t>();
  train.output = c.folder + "/policy";
  c.progress.step(0, 2, "PPO training");
  const std::vector<rl::UpdateLog> logs = with_output_to_log(log, [&] { return rl_train(train); });
  if (interrupt_requested()) return stopped_early();
  c.progress.step(1, 2, "evaluation of the saved policy");
  RlEvalOptions eval;
  eval.env = train.env;
  eval.policy = train.output;
  eval.episodes = k.at("rl.eval_episodes").get<int>();
  eval.json = c.folder + "/evaluation.json";
  const nlohmann::json evaluation = with_output_to_log(log, [&] { return rl_eval(eval); });

  const PlotSeries curve = reward_curve(logs);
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
