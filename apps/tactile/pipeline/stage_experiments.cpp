// Stages of the simulated reconstruction experiments: they call the experiments' functions
// (experiments.hpp, ml/ml_experiments.hpp) with options from the configuration, so the
// pipeline's numbers are those of `tactile experiment ...`, and list in the report what the
// experiment says it wrote.
#include <string>

#include "experiments.hpp"
#include "ml/ml_experiments.hpp"
#include "stage_functions.hpp"
#include "stage_log.hpp"

namespace tactile::cli::pipeline {
namespace {

ExperimentSettings experiment_settings(const StageContext& c) {
  const auto& k = c.config;
  ExperimentSettings s;
  s.seed = k.at("seed").get<std::uint64_t>();
  s.spacing = k.at("probing.spacing_mm").get<double>();
  s.noise.profile = k.at("probing.noise").get<std::string>();
  s.resolution = k.at("surfaces.resolution_mm").get<double>();
  s.eval_samples = k.at("evaluation.points").get<std::size_t>();
  s.align = k.at("evaluation.align").get<std::string>();
  s.threads = c.threads;
  s.output = c.folder;
  return s;
}

KinectViewSettings kinect_settings(const StageContext& c) {
  KinectViewSettings k;
  k.distance_mm = c.config.at("kinect.distance_mm").get<double>();
  k.tilt_deg = c.config.at("kinect.tilt_deg").get<double>();
  return k;
}

std::string text(const StageContext& c, const char* key) {
  return c.config.at(key).get<std::string>();
}

// Runs one experiment with its output in the stage's log.txt; lists what it wrote.
template <class Options>
StageOutputs run_logged(const StageContext& c, ExperimentFiles (*run)(const Options&),
                        const Options& options, const std::string& what) {
  c.progress.step(0, 1, what);
  const ExperimentFiles files =
      with_output_to_log(c.folder + "/log.txt", [&] { return run(options); });
  c.progress.step(1, 1);
  return listed_outputs(files);
}

}  // namespace

StageOutputs listed_outputs(const ExperimentFiles& files) {
  StageOutputs out;
  for (const ExperimentFiles::Table& t : files.tables) {
    out.tables.push_back({t.title, t.markdown, t.json});
  }
  for (const ExperimentFiles::Figure& f : files.figures) out.figures.push_back({f.file, f.caption});
  for (const ExperimentFiles::MeshPair& m : files.meshes) {
    out.meshes.push_back({m.name, m.reconstruction, m.truth});
  }
  return out;
}

StageOutputs run_table51_stage(const StageContext& c) {
  Table51Options o;
  o.settings = experiment_settings(c);
  o.method = text(c, "reconstruction.method");
  o.compare_method = text(c, "reconstruction.compare_method");
  o.surfaces = text(c, "surfaces.names");
  o.surface2_offset = c.config.at("surfaces.surface2_offset_mm").get<double>();
  // The report shows the meshes beside their truth; the recordings (large, only the
  // reconstruction's input) are not kept.
  o.keep_truth = true;
  return run_logged(c, &run_table51, o, "probing, reconstruction and evaluation");
}

// Table 5.4: the first pass again (table-5.1's seeds), then aligned approaches whose
// pressure rl-pressure's policy (upstream) adjusts.
StageOutputs run_table54_stage(const StageContext& c) {
  Table54Options o;
  o.settings = experiment_settings(c);
  o.method = text(c, "reconstruction.method");
  o.surfaces = text(c, "surfaces.names");
  o.controller.policy = c.upstream_folders.at("rl-pressure") + "/policy";
  return run_logged(c, &run_table54, o,
                    "first pass, aligned approaches with pressure adjustment, evaluation");
}

// Table 5.2 and Figure 5.1: the tactile side is table-5.1's table.json (upstream stage).
StageOutputs run_table52_stage(const StageContext& c) {
  Table52Options o;
  o.settings = experiment_settings(c);
  o.kinect = kinect_settings(c);
  o.method = text(c, "reconstruction.method");
  o.surfaces = text(c, "surfaces.names");
  o.tactile_table = c.upstream_folders.at("table-5.1") + "/table.json";
  return run_logged(c, &run_table52, o, "simulated Kinect clouds and their evaluation");
}

// Table 5.3: the everyday objects, tactile vs Kinect (and both vs the truth).
StageOutputs run_table53_stage(const StageContext& c) {
  Table53Options o;
  o.settings = experiment_settings(c);
  o.kinect = kinect_settings(c);
  o.method = text(c, "reconstruction.method");
  o.objects = text(c, "objects.names");
  return run_logged(c, &run_table53, o, "probing and Kinect views of the objects");
}

StageOutputs run_sensitivity_stage(const StageContext& c) {
  SensitivityOptions o;
  o.settings = experiment_settings(c);
  o.method = text(c, "reconstruction.method");
  o.surfaces = text(c, "sensitivity.surfaces");
  o.spacings = text(c, "sensitivity.spacings_mm");
  o.tilts = text(c, "sensitivity.tilts_deg");
  return run_logged(c, &run_sensitivity, o, "spacings and orientation noise");
}

}  // namespace tactile::cli::pipeline
