#pragma once
// The training recipe of each environment of `tactile rl train`: how many PPO updates, of
// how many steps, from which initial log sigma. `rl train --env NAME` with no options runs
// exactly this, and the learning tests (tests/rl/learning/) train with it, so a change of
// the recipe moves the command's defaults and its check together.
//   reach:    20 updates x 2048 steps, log sigma 0 (SB3's default): about -3.5 per episode
//             (random -34, optimal -3.0; PpoLearning.*).
//   pressure: 120 updates x 2048 steps, log sigma -1 (sigma 0.37, 1.8 mm: SB3's sigma 1 is
//             +-5 mm on a band 1 mm wide, and most early episodes end at once): 46.6-48.7
//             of 50 over five seeds in 30-35 s of CPU (doc/results.md, "Pressure control").
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::rl {

struct TrainingRecipe {
  int iterations = 20;        // PPO updates
  int n_steps = 2048;         // steps per copy of the environment per update
  double log_std_init = 0.0;  // initial log sigma of the policy
};

// The recipe of environment `env` ("reach", "pressure"); InputError for another name.
inline TrainingRecipe training_recipe(const std::string& env) {
  if (env == "reach") return TrainingRecipe{20, 2048, 0.0};
  if (env == "pressure") return TrainingRecipe{120, 2048, -1.0};
  throw InputError("rl", "unknown environment '" + env + "' (available: reach, pressure)");
}

}  // namespace tactile::rl
