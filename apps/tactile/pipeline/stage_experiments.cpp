// Stages of the simulated reconstruction experiments: they run `tactile experiment
// table-5.1|sensitivity` in process (experiment_*.cpp), so the pipeline's numbers are those
// of the commands.
#include <filesystem>
#include <sstream>

#include "experiments.hpp"
#include "in_process.hpp"
#include "stage_functions.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {

namespace fs = std::filesystem;

std::string argument(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  return value.dump();
}

void require_success(int rc, const std::string& stage, const std::string& log_path) {
  if (rc != 0) {
    throw Error(stage,
                "the stage's command exited with " + std::to_string(rc) + "; see " + log_path);
  }
}

namespace {

std::vector<std::string> experiment_arguments(const StageContext& c) {
  const auto& k = c.config;
  return {"--seed",
          argument(k.at("seed")),
          "--spacing",
          argument(k.at("probing.spacing_mm")),
          "--noise",
          argument(k.at("probing.noise")),
          "--resolution",
          argument(k.at("surfaces.resolution_mm")),
          "--eval-samples",
          argument(k.at("evaluation.points")),
          "--align",
          argument(k.at("evaluation.align")),
          "--threads",
          std::to_string(c.threads),
          "--method",
          argument(k.at("reconstruction.method")),
          "-o",
          c.folder};
}

// `tactile experiment NAME ...` in process, its output into the stage's log.txt.
void run_experiment(const StageContext& c, const std::vector<std::string>& args) {
  const std::string log = c.folder + "/log.txt";
  require_success(run_subcommand(add_experiment_command, args, log), args.at(1), log);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

StageOutputs run_table51_stage(const StageContext& c) {
  std::vector<std::string> args = {"experiment", "table-5.1"};
  for (const std::string& a : experiment_arguments(c)) args.push_back(a);
  for (const std::string& a :
       {std::string("--surfaces"), argument(c.config.at("surfaces.names")),
        std::string("--surface2-offset"), argument(c.config.at("surfaces.surface2_offset_mm")),
        std::string("--compare-method"), argument(c.config.at("reconstruction.compare_method")),
        std::string("--keep-recordings")}) {
    args.push_back(a);
  }
  c.progress.step(0, 1, "probing, reconstruction and evaluation");
  run_experiment(c, args);

  StageOutputs out;
  out.tables.push_back({"Table 5.1 in simulation (thesis beside)", "table-5.1.md", "table.json"});
  for (const std::string& n : split_list(c.config.at("surfaces.names").get<std::string>())) {
    const std::string name = "surface" + n;
    const fs::path dir(c.folder);
    // The recording is only the input of the reconstruction: large, and the report shows
    // the meshes. The truth and the plan stay.
    fs::remove(dir / name / "recording.csv");
    if (fs::exists(dir / (name + "_c2m.png"))) {
      out.figures.push_back({name + "_c2m.png", "Surface " + n +
                                                    ": cloud-to-mesh distance of the "
                                                    "reconstruction to the truth"});
    }
    if (fs::exists(dir / (name + "_reconstruction.stl"))) {
      out.meshes.push_back({"Surface " + n, name + "_reconstruction.stl", name + "/truth.stl"});
    }
  }
  c.progress.step(1, 1);
  return out;
}

namespace {

std::vector<std::string> kinect_arguments(const StageContext& c) {
  std::vector<std::string> args = experiment_arguments(c);
  for (const std::string& a :
       {std::string("--kinect-distance"), argument(c.config.at("kinect.distance_mm")),
        std::string("--kinect-tilt"), argument(c.config.at("kinect.tilt_deg"))}) {
    args.push_back(a);
  }
  return args;
}

void add_heat_maps(StageOutputs& out, const StageContext& c, const std::vector<std::string>& names,
                   const std::string& suffix, const std::string& what) {
  for (const std::string& name : names) {
    if (fs::exists(fs::path(c.folder) / (name + suffix))) {
      out.figures.push_back({name + suffix, name + ": " + what});
    }
  }
}

}  // namespace

// Table 5.4: the first pass again (table-5.1's seeds), then aligned approaches whose
// pressure rl-pressure's policy (upstream) adjusts.
StageOutputs run_table54_stage(const StageContext& c) {
  std::vector<std::string> args = {"experiment", "table-5.4"};
  for (const std::string& a : experiment_arguments(c)) args.push_back(a);
  for (const std::string& a :
       {std::string("--surfaces"), argument(c.config.at("surfaces.names")), std::string("--policy"),
        c.upstream_folders.at("rl-pressure") + "/policy"}) {
    args.push_back(a);
  }
  c.progress.step(0, 1, "first pass, aligned approaches with pressure adjustment, evaluation");
  const std::string log = c.folder + "/log.txt";
  require_success(run_subcommand(
                      [](CLI::App& root) {
                        return add_table54_command(*root.add_subcommand("experiment", ""));
                      },
                      args, log),
                  "table-5.4", log);
  StageOutputs out;
  out.tables.push_back(
      {"Table 5.4 in simulation: alignment and pressure adjustment (thesis "
       "and first pass beside)",
       "table-5.4.md", "table.json"});
  c.progress.step(1, 1);
  return out;
}

// Table 5.2 and Figure 5.1: the tactile side is table-5.1's table.json (upstream stage).
StageOutputs run_table52_stage(const StageContext& c) {
  std::vector<std::string> args = {"experiment", "table-5.2"};
  for (const std::string& a : kinect_arguments(c)) args.push_back(a);
  args.push_back("--surfaces");
  args.push_back(argument(c.config.at("surfaces.names")));
  args.push_back("--tactile");
  args.push_back(c.upstream_folders.at("table-5.1") + "/table.json");
  c.progress.step(0, 1, "simulated Kinect clouds and their evaluation");
  run_experiment(c, args);
  StageOutputs out;
  out.tables.push_back(
      {"Table 5.2 in simulation: Kinect vs truth (thesis beside)", "table-5.2.md", "table.json"});
  out.figures.push_back({"figure-5.1.png", "Figure 5.1: tactile and Kinect mean distances"});
  std::vector<std::string> names;
  for (const std::string& n : split_list(c.config.at("surfaces.names").get<std::string>())) {
    names.push_back("surface" + n);
  }
  add_heat_maps(out, c, names, "_kinect_c2m.png", "cloud-to-mesh distance of the Kinect cloud");
  c.progress.step(1, 1);
  return out;
}

// Table 5.3: the everyday objects, tactile vs Kinect (and both vs the truth).
StageOutputs run_table53_stage(const StageContext& c) {
  std::vector<std::string> args = {"experiment", "table-5.3"};
  for (const std::string& a : kinect_arguments(c)) args.push_back(a);
  args.push_back("--objects");
  args.push_back(argument(c.config.at("objects.names")));
  c.progress.step(0, 1, "probing and Kinect views of the objects");
  run_experiment(c, args);
  StageOutputs out;
  out.tables.push_back(
      {"Table 5.3 in simulation: tactile vs Kinect (thesis beside)", "table-5.3.md", "table.json"});
  const std::vector<std::string> names =
      split_list(c.config.at("objects.names").get<std::string>());
  add_heat_maps(out, c, names, "_tactile_c2m.png", "tactile reconstruction vs truth");
  add_heat_maps(out, c, names, "_kinect_c2m.png", "Kinect cloud vs truth");
  c.progress.step(1, 1);
  return out;
}

StageOutputs run_sensitivity_stage(const StageContext& c) {
  std::vector<std::string> args = {"experiment", "sensitivity"};
  for (const std::string& a : experiment_arguments(c)) args.push_back(a);
  for (const std::string& a :
       {std::string("--surfaces"), argument(c.config.at("sensitivity.surfaces")),
        std::string("--spacings"), argument(c.config.at("sensitivity.spacings_mm")),
        std::string("--tilts"), argument(c.config.at("sensitivity.tilts_deg"))}) {
    args.push_back(a);
  }
  c.progress.step(0, 1, "spacings and orientation noise");
  run_experiment(c, args);
  StageOutputs out;
  out.tables.push_back(
      {"Sensitivity: grid spacing and orientation noise", "sensitivity.md", "sensitivity.json"});
  out.figures.push_back({"sensitivity_spacing.png", "Mean C2M against the grid spacing"});
  out.figures.push_back(
      {"sensitivity_orientation.png", "Mean C2M against the orientation noise of the normals"});
  c.progress.step(1, 1);
  return out;
}

}  // namespace tactile::cli::pipeline
