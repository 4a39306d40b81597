// The registry of the pipeline's stages. One line per stage in pipeline_stages(); each
// stage's run function lives in stage_*.cpp and calls the toolkit's existing commands.
#include "stage.hpp"
#include "stage_functions.hpp"

namespace tactile::cli::pipeline {

std::atomic<bool>& interrupt_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

const std::vector<Stage>& pipeline_stages() {
  // name, title, configuration keys, upstream stages, version, run function.
  static const std::vector<Stage> stages = {
      {"table-5.1",
       "Table 5.1: probe, reconstruct and evaluate the synthetic surfaces",
       {"seed", "surfaces.", "probing.", "reconstruction.", "evaluation."},
       {},
       1,
       run_table51_stage},
      {"sensitivity",
       "Reconstruction error against grid spacing and orientation noise",
       {"seed", "surfaces.resolution_mm", "probing.noise", "reconstruction.method", "evaluation.",
        "sensitivity."},
       {},
       1,
       run_sensitivity_stage},
      {"table-5.2",
       "Table 5.2 and Figure 5.1: simulated Kinect clouds of the surfaces against the truth",
       {"seed", "surfaces.", "probing.", "reconstruction.method", "evaluation.", "kinect."},
       {"table-5.1"},
       1,
       run_table52_stage},
      {"table-5.3",
       "Table 5.3: the everyday objects, tactile against Kinect",
       {"seed", "surfaces.resolution_mm", "probing.", "reconstruction.method", "evaluation.",
        "kinect.", "objects."},
       {},
       1,
       run_table53_stage},
      {"rl-reach",
       "PPO training and evaluation on the reach task",
       {"seed", "rl."},
       {},
       1,
       run_rl_reach_stage},
      {"rl-pressure",
       "PPO on the pressure task (Section 5.2, Figures 5.4-5.5) against tuned controllers",
       {"seed", "pressure."},
       {},
       1,
       run_rl_pressure_stage},
      {"table-5.4",
       "Table 5.4: probing with alignment and pressure adjustment by the trained policy",
       {"seed", "surfaces.names", "surfaces.resolution_mm", "probing.", "reconstruction.method",
        "evaluation."},
       {"rl-pressure"},
       1,
       run_table54_stage},
      {"section-5.5",
       "Section 5.5: texture data with and without adjustment, LSTM with and without the "
       "VAE encoder",
       {"seed", "texture."},
       {"rl-pressure"},
       1,
       run_section55_stage},
  };
  return stages;
}

}  // namespace tactile::cli::pipeline
