#pragma once
// Simulated texture data sets (thesis protocol, Section 5.4): for each of the textures
// 3a-3d, `trajectories` trajectories of 3 waypoints 1 cm apart, each executed `runs` times
// for training, `val_runs` times for validation and `test_runs` times for the test split
// (split by execution), with or without pressure adjustment.
// Shared by `tactile texture collect` and `tactile experiment section-5.5`.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sliding_waypoints.hpp"
#include "tactile/classify/dataset.hpp"
#include "tactile/sense/sliding_simulator.hpp"

namespace tactile::cli {

struct CollectOptions {
  bool adjust = true;
  int runs = 20;
  int val_runs = 5;
  int test_runs = 5;
  int trajectories = 3;
  std::vector<std::string> textures{"3a", "3b", "3c", "3d"};
  std::uint64_t seed = 1;
  // The module (MARG turn-on biases, hard and soft iron) of the whole data set; unset: drawn
  // from `seed`. A texture model learns these constants with the textures, so a live
  // session classifies well only with the same module (tactile ros session --device-seed).
  std::optional<std::uint64_t> device_seed;
  // Where the waypoints come from: "planned" (librl's planner on a probed reconstruction of
  // surface 3, adjusted per texture by `planning.controller` when `adjust`; the thesis'
  // chain) or "ideal" (the simulator's own placement: the band's indentation on the true
  // shape, or a modelled reconstruction error; sliding_simulator.hpp).
  std::string waypoints = "planned";
  PlannedSlidingOptions planning;              // its probing seed is set from `seed`
  sense::SlidingSimulationOptions simulation;  // seeds and adjustment are set per execution
};

// How hard the module pressed: the recorded barometer of every frame of a data set, counted
// in the bins below 5, 5-150, 150-250, 250-350 and above 350 counts (the levels of the
// thesis' reward and termination, Section 4.2.3: the report's, not the simulator's), and
// the frames the arm's drag held the face standing on the surface.
struct PressureShares {
  std::vector<double> edges{5.0, 150.0, 250.0, 350.0};
  std::vector<long> counts = std::vector<long>(5, 0);
  long frames = 0;
  long stuck_frames = 0;
  void add(double baro_counts, bool stuck);
  void merge(const PressureShares& other);
  // {"below_5": share, "5_150": ..., "150_250", "250_350", "above_350", "frames", "stuck"}.
  nlohmann::json to_json() const;
};

// Simulates every execution, writes DIR/<texture>_<trajectory>_<split>_<run>.csv and then
// DIR/manifest.json (libclassify's format; each recording is its own execution), and for
// planned waypoints DIR/waypoints.json (doc/formats.md). Returns the manifest; `shares`,
// when given, gets the pressure of every frame. Throws InputError for runs < 1, val_runs or
// test_runs < 0, trajectories < 1, another `waypoints` than "planned" or "ideal", and from
// the planning and the simulator.
classify::DatasetManifest collect_texture_dataset(const std::string& dir,
                                                  const CollectOptions& options,
                                                  PressureShares* shares = nullptr);

// --waypoints planned|ideal, the adjusting controller (--policy DIR, --controller NAME) and
// --test-runs (test executions per trajectory; shared by `texture collect` and
// `experiment section-5.5`).
void add_waypoint_options(CLI::App& app, CollectOptions& options);

// The seed of one execution (texture, trajectory, split, run) from the data set's seed.
std::uint64_t execution_seed(std::uint64_t seed, const std::string& texture, int trajectory,
                             int split, int run);

// The levels the adjustment aims at: the controller's band (librl's AdjustmentOptions), the
// target of the idealised placement of `--waypoints ideal`.
std::pair<double, double> controller_band();

}  // namespace tactile::cli
