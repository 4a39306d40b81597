// The texture stage: `tactile experiment section-5.5` (ml/experiment_section55.cpp) with
// options from the configuration: simulated sliding data sets on waypoints planned on a
// probed estimate of surface 3, with and without the adjustment by rl-pressure's policy
// (kept in the stage folder as data-adjusted/ and data-unadjusted/), the LSTM with and
// without the VAE encoder on each, the controls, the 2 x 2 table beside the thesis',
// confusion matrices (Figures 5.10, 5.11) and the signal plots of Figures 5.7-5.9.
#include "ml/ml_experiments.hpp"
#include "stage_functions.hpp"
#include "stage_log.hpp"

namespace tactile::cli::pipeline {

StageOutputs run_section55_stage(const StageContext& c) {
  const auto& k = c.config;
  Section55Options o;
  o.output = c.folder;
  o.seed = k.at("seed").get<std::uint64_t>();
  o.collect.runs = k.at("texture.runs").get<int>();
  o.collect.val_runs = k.at("texture.val_runs").get<int>();
  o.collect.test_runs = k.at("texture.test_runs").get<int>();
  o.collect.trajectories = k.at("texture.trajectories").get<int>();
  o.hidden = k.at("texture.hidden").get<int>();
  o.epochs = k.at("texture.epochs").get<int>();
  o.patience = k.at("texture.patience").get<int>();
  o.stride = k.at("texture.stride").get<int>();
  o.center = k.at("texture.center").get<bool>();
  // The thesis' chain: rl-pressure's policy adjusts the waypoints planned on the estimate.
  o.collect.planning.controller.policy = c.upstream_folders.at("rl-pressure") + "/policy";
  c.progress.step(0, 1, "sliding data with and without adjustment, LSTM and VAE encoder");
  const ExperimentFiles files =
      with_output_to_log(c.folder + "/log.txt", [&] { return run_section55(o); });
  c.progress.step(1, 1);
  return listed_outputs(files);
}

}  // namespace tactile::cli::pipeline
