#pragma once
// Simulated texture data sets (thesis protocol, Section 5.4): for each of the textures
// 3a-3d, `trajectories` trajectories of 3 waypoints 1 cm apart, each executed `runs` times
// for training and `val_runs` times for validation, with or without pressure adjustment.
// Shared by `tactile texture collect` and `tactile experiment section-5.5`.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "sliding_waypoints.hpp"
#include "tactile/classify/dataset.hpp"
#include "tactile/sense/sliding_simulator.hpp"

namespace tactile::cli {

struct CollectOptions {
  bool adjust = true;
  int runs = 25;
  int val_runs = 5;
  int trajectories = 3;
  std::vector<std::string> textures{"3a", "3b", "3c", "3d"};
  std::uint64_t seed = 1;
  // Where the waypoints come from: "planned" (librl's planner on a probed reconstruction of
  // surface 3, adjusted per texture by `planning.controller` when `adjust`; the thesis'
  // chain) or "ideal" (the simulator's own placement: the band's indentation on the true
  // shape, or a modelled reconstruction error; sliding_simulator.hpp).
  std::string waypoints = "planned";
  PlannedSlidingOptions planning;              // its probing seed is set from `seed`
  sense::SlidingSimulationOptions simulation;  // seeds and adjustment are set per execution
};

// Simulates every execution, writes DIR/<texture>_<trajectory>_<split>_<run>.csv and then
// DIR/manifest.json (libclassify's format; each recording is its own execution), and for
// planned waypoints DIR/waypoints.json (doc/formats.md). Returns the manifest. Throws
// InputError for runs < 1, val_runs < 0, trajectories < 1, another `waypoints` than
// "planned" or "ideal", and from the planning and the simulator.
classify::DatasetManifest collect_texture_dataset(const std::string& dir,
                                                  const CollectOptions& options);

// --waypoints planned|ideal and the adjusting controller (--policy DIR, --controller NAME).
void add_waypoint_options(CLI::App& app, CollectOptions& options);

// The seed of one execution (texture, trajectory, split, run) from the data set's seed.
std::uint64_t execution_seed(std::uint64_t seed, const std::string& texture, int trajectory,
                             int split, int run);

}  // namespace tactile::cli
