// The texture stage: `tactile experiment section-5.5` in process (ml/experiment_section55.cpp):
// simulated sliding data sets on waypoints planned on a probed estimate of surface 3, with
// and without the adjustment by rl-pressure's policy (kept in the stage
// folder as data-adjusted/ and data-unadjusted/), the LSTM with and without the VAE
// encoder on each, the 2 x 2 table beside the thesis', confusion matrices (Figures 5.10,
// 5.11) and the signal plots of Figures 5.7-5.9.
#include <filesystem>

#include "commands.hpp"
#include "in_process.hpp"
#include "stage_functions.hpp"

namespace tactile::cli::pipeline {

StageOutputs run_section55_stage(const StageContext& c) {
  const auto& k = c.config;
  std::vector<std::string> args = {"experiment", "section-5.5", "--seed", argument(k.at("seed"))};
  for (const char* key :
       {"runs", "val_runs", "trajectories", "hidden", "epochs", "patience", "stride"}) {
    std::string flag = std::string("--") + key;
    for (char& ch : flag) ch = ch == '_' ? '-' : ch;
    args.push_back(flag);
    args.push_back(argument(k.at(std::string("texture.") + key)));
  }
  args.push_back(k.at("texture.center").get<bool>() ? "--center" : "--no-center");
  // The thesis' chain: rl-pressure's policy adjusts the waypoints planned on the estimate.
  args.push_back("--policy");
  args.push_back(c.upstream_folders.at("rl-pressure") + "/policy");
  args.push_back("-o");
  args.push_back(c.folder);
  c.progress.step(0, 1, "sliding data with and without adjustment, LSTM and VAE encoder");
  const std::string log = c.folder + "/log.txt";
  require_success(run_subcommand(
                      [](CLI::App& root) {
                        return add_section55_command(*root.add_subcommand("experiment", ""));
                      },
                      args, log),
                  "section-5.5", log);
  StageOutputs out;
  out.tables.push_back(
      {"Section 5.5 in simulation: texture recognition, with/without "
       "adjustment x plain/encoder (thesis beside)",
       "section-5.5.md", "section-5.5.json"});
  const std::pair<const char*, const char*> figures[] = {
      {"confusion-adjusted-plain.png", "Figure 5.10: confusion matrix, with adjustment, LSTM"},
      {"confusion-adjusted-encoder.png",
       "Figure 5.11: confusion matrix, with adjustment, LSTM + VAE encoder"},
      {"confusion-unadjusted-plain.png", "Confusion matrix without adjustment, LSTM"},
      {"confusion-unadjusted-encoder.png",
       "Confusion matrix without adjustment, LSTM + VAE encoder"},
      {"fig-5.7-baro-adjusted.png", "Figure 5.7: barometer while sliding, with adjustment"},
      {"fig-5.8-baro-unadjusted.png", "Figure 5.8: barometer while sliding, without adjustment"},
      {"fig-5.9-acc-x.png", "Figure 5.9: accelerometer x while sliding"},
      {"fig-5.9-gyro-y.png", "Figure 5.9: gyroscope y while sliding"},
      {"fig-5.9-mag-x.png", "Figure 5.9: magnetometer x while sliding"},
  };
  for (const auto& [file, caption] : figures) {
    if (std::filesystem::exists(std::filesystem::path(c.folder) / file)) {
      out.figures.push_back({file, caption});
    }
  }
  c.progress.step(1, 1);
  return out;
}

}  // namespace tactile::cli::pipeline
