#include "texture_collect.hpp"

#include <cstdio>
#include <filesystem>
#include <tuple>

#include "report_util.hpp"
#include "tactile/classify/series.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/rl/waypoint_adjustment.hpp"
#include "tactile/sense/recording_csv.hpp"

namespace tactile::cli {

std::uint64_t execution_seed(std::uint64_t seed, const std::string& texture, int trajectory,
                             int split, int run) {
  // FNV-1a over the identifying fields: distinct, reproducible seeds per execution.
  std::uint64_t h = 1469598103934665603ULL ^ seed;
  auto mix = [&h](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xFF;
      h *= 1099511628211ULL;
    }
  };
  for (char c : texture) mix(static_cast<unsigned char>(c));
  mix(static_cast<std::uint64_t>(trajectory));
  mix(static_cast<std::uint64_t>(split));
  mix(static_cast<std::uint64_t>(run));
  return h;
}

std::pair<double, double> controller_band() {
  const rl::AdjustmentOptions a;
  return {a.band_min_counts, a.band_max_counts};
}

void PressureShares::add(double baro, bool stuck) {
  std::size_t bin = 0;
  while (bin < edges.size() && baro >= edges[bin]) ++bin;
  ++counts[bin];
  ++frames;
  stuck_frames += stuck;
}

void PressureShares::merge(const PressureShares& other) {
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += other.counts[i];
  frames += other.frames;
  stuck_frames += other.stuck_frames;
}

nlohmann::json PressureShares::to_json() const {
  const double n = frames > 0 ? static_cast<double>(frames) : 1.0;
  return {{"below_5", counts[0] / n}, {"5_150", counts[1] / n},     {"150_250", counts[2] / n},
          {"250_350", counts[3] / n}, {"above_350", counts[4] / n}, {"frames", frames},
          {"stuck", stuck_frames / n}};
}

void add_waypoint_options(CLI::App& app, CollectOptions& o) {
  app.add_option("--test-runs", o.test_runs, "test executions per trajectory")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--waypoints", o.waypoints,
                 "planned: librl's planner on a probed reconstruction of surface 3, adjusted "
                 "by the controller; ideal: the simulator's own placement")
      ->check(CLI::IsMember({"planned", "ideal"}))
      ->capture_default_str();
  app.add_option("--policy", o.planning.controller.policy,
                 "adjust with this trained policy (tactile rl train --env pressure) instead of "
                 "the tuned integral controller");
  app.add_option("--controller", o.planning.controller.controller,
                 "the baseline that adjusts when no --policy is given")
      ->check(CLI::IsMember({"proportional", "integral"}))
      ->capture_default_str();
}

classify::DatasetManifest collect_texture_dataset(const std::string& dir, const CollectOptions& o,
                                                  PressureShares* shares) {
  if (o.runs < 1) throw InputError("--runs", "needs at least one training execution");
  if (o.val_runs < 0) throw InputError("--val-runs", "must not be negative");
  if (o.test_runs < 0) throw InputError("--test-runs", "must not be negative");
  if (o.trajectories < 1) throw InputError("--trajectories", "needs at least one trajectory");
  if (o.waypoints != "planned" && o.waypoints != "ideal")
    throw InputError("--waypoints", "must be planned or ideal, not '" + o.waypoints + "'");
  const bool planned = o.waypoints == "planned";
  PlannedSliding plan;
  if (planned) {
    PlannedSlidingOptions p = o.planning;
    p.probing.seed = execution_seed(o.seed, "3", 0, 11, 0);  // one reconstruction per data set
    p.executions = o.runs + o.val_runs + o.test_runs;        // each adjusts on its own
    p.repeatability_std_mm = o.simulation.adjustment.repeatability_std_mm;
    plan = plan_sliding_trajectories(o.textures, o.trajectories, o.adjust, p);
  }
  const std::vector<sense::SlidingTrajectory> paths = sense::thesis_trajectories(o.trajectories);
  std::filesystem::create_directories(dir);
  classify::DatasetManifest m;
  m.channels = classify::marg_baro_channels();
  m.classes = o.textures;
  m.rate_hz = o.simulation.motion.rate_hz;
  m.source = std::string("tactile texture collect (sliding simulator), adjustment ") +
             (o.adjust ? "on" : "off") + ", " + o.waypoints + " waypoints, seed " +
             std::to_string(o.seed) +
             (o.device_seed ? ", device seed " + std::to_string(*o.device_seed) : "");
  for (const std::string& texture : o.textures) {
    for (int k = 0; k < o.trajectories; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const char* split_names[] = {"train", "val", "test"};
      const classify::Split splits[] = {classify::Split::Train, classify::Split::Val,
                                        classify::Split::Test};
      const int counts[] = {o.runs, o.val_runs, o.test_runs};
      int execution = 0;  // index over this texture's and trajectory's executions
      for (int split = 0; split < 3; ++split) {
        for (int run = 1; run <= counts[split]; ++run, ++execution) {
          const sense::SlidingTrajectory& path =
              !planned   ? paths[kk]
              : o.adjust ? plan.adjusted.at(texture)[kk][static_cast<std::size_t>(execution)]
                         : plan.unadjusted[kk];
          sense::SlidingSimulationOptions sim = o.simulation;
          sim.adjustment.on = o.adjust;
          std::tie(sim.adjustment.target_min_counts, sim.adjustment.target_max_counts) =
              controller_band();
          sim.seed = execution_seed(o.seed, texture, k, split, run);
          // One reconstruction per trajectory, shared by the four textures (the same shape printed
          // four times): a per-texture error would let the barometer profile name the texture.
          sim.reconstruction_seed = execution_seed(o.seed, "", k, 9, 0);
          // One module and one session per data set: the MARG biases are shared.
          sim.device_seed = o.device_seed.value_or(execution_seed(o.seed, "", 0, 7, 0));
          const sense::SlidingSimulation s = sense::simulate_sliding(texture, path, sim);
          char name[96];
          std::snprintf(name, sizeof name, "%s_%s_%s_%02d.csv", texture.c_str(), path.name.c_str(),
                        split_names[split], run);
          sense::write_recording_csv((std::filesystem::path(dir) / name).string(), s.recording);
          if (shares)
            for (std::size_t i = 0; i < s.recording.frames.size(); ++i)
              shares->add(s.recording.frames[i].baro, s.stuck[i]);
          classify::DatasetEntry e;
          e.file = name;
          e.label = texture;
          e.split = splits[split];
          e.trajectory = path.name;
          e.adjustment = o.adjust;
          e.seed = sim.seed;
          e.execution = std::string(name).substr(0, std::string(name).size() - 4);
          e.tags["run"] = std::to_string(run);
          m.recordings.push_back(e);
        }
      }
    }
  }
  if (planned) write_json((std::filesystem::path(dir) / "waypoints.json").string(), plan.summary);
  classify::write_manifest((std::filesystem::path(dir) / "manifest.json").string(), m);
  return m;
}

}  // namespace tactile::cli
