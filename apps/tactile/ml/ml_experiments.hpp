#pragma once
// The experiments of tactile-ml as functions (as experiments.hpp for the others): the
// `tactile experiment` commands parse their options into these structs, the pipeline's
// stages fill them from the configuration.
#include <string>

#include "experiments.hpp"
#include "pressure_controller_cli.hpp"
#include "texture_collect.hpp"

namespace tactile::cli {

struct Table54Options {
  ExperimentSettings settings;
  ControllerSettings controller;
  std::string method = "hermite";
  std::string surfaces = "1,2,3,4,5";
};
// Throws InputError("--policy", ...) unless exactly one of a policy and a controller is set.
ExperimentFiles run_table54(const Table54Options& options);

// Section 5.5: texture data with and without pressure adjustment, the LSTM with and without
// the VAE encoder on each, the controls; writes into `output` (doc/formats.md
// "section-5.5.json"). `quick` shrinks every size for CI.
struct Section55Options {
  std::string output;
  bool quick = false;
  CollectOptions collect;
  // Measured in doc/results.md: centred windows and 64 units trained up to 60 epochs reach
  // >= 95 % with adjustment; 32 units, 20 epochs, raw windows stayed at 0.6.
  int hidden = 64;
  int epochs = 60;
  int patience = 10;
  int stride = 50;
  int threads = 1;  // measured: 2 threads cost 2.8x the CPU time of 1 on the shared machine
  std::uint64_t seed = 1;
  bool center = true;  // WindowOptions::center for the LSTM's windows
  // Gradient clipping (TrainOptions::max_grad_norm): without it seed 5 diverged three times
  // and stopped at 0.78 (doc/results.md).
  double max_grad_norm = 1.0;
};

ExperimentFiles run_section55(Section55Options options);

}  // namespace tactile::cli
