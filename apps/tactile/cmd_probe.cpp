// tactile probe: a simulated probing session on a ground-truth mesh -> a real-format
// recording (CSV) + its grid plan, for `tactile reconstruct --recording` (doc/simulators.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "active_probing_cli.hpp"
#include "commands.hpp"
#include "report_util.hpp"
#include "simulation_options.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/probing_simulator.hpp"
#include "tactile/sense/recording_csv.hpp"

namespace tactile::cli {
namespace {

struct ProbeOptions {
  std::string mesh;
  std::string surface;
  std::string grid;
  double spacing = 20.0;
  int rows = 0;
  int cols = 0;
  std::string at = "150,0";
  bool as_is = false;
  std::optional<double> module_offset;
  std::uint64_t seed = 1;
  NoiseSettings noise;
  double resolution = 1.0;
  std::string output;
  bool active = false;  // --active: the next best touch instead of the grid
  int budget = 0;       // approaches in all (seed included); 0: the grid's count
  ActiveProbingOptions probing;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json approaches_json(const sense::ProbingSimulation& s) {
  nlohmann::json list = nlohmann::json::array();
  for (const sense::ApproachTruth& a : s.approaches) {
    list.push_back({{"row", a.row},
                    {"col", a.col},
                    {"contact", a.contact},
                    {"case_touched", a.case_touched},
                    {"exact_pitch", a.exact_pitch},
                    {"pitch_rad", a.pitch_rad},
                    {"face_centre_mm", vec(a.face_centre)},
                    {"normal", vec(a.normal)},
                    {"indentation_mm", a.indentation_mm},
                    {"force_N", a.force_N},
                    {"baro_counts", a.baro_counts},
                    {"support_fraction", a.support_fraction},
                    {"tilt_limited", a.tilt_limited},
                    {"t_hold_s", {a.t_hold_begin, a.t_hold_end}}});
  }
  const sense::MargBiases& b = s.marg_biases;
  return {{"approaches", list},
          {"marg_biases",
           {{"acc_mps2", vec(b.acc_mps2)},
            {"gyro_radps", vec(b.gyro_radps)},
            {"hard_iron_uT", vec(b.hard_iron_uT)}}}};
}

geom::Mesh probed_mesh(const ProbeOptions& o) {
  if (o.mesh.empty() == o.surface.empty()) {
    throw InputError("probe", "give either --mesh FILE or --surface NAME");
  }
  geom::Mesh mesh;
  if (!o.mesh.empty()) {
    mesh = geom::read_mesh(o.mesh);
  } else {
    geom::ReferenceSurfaceOptions surface;
    surface.resolution_mm = o.resolution;
    mesh = geom::make_reference_surface(o.surface, surface);
  }
  if (o.as_is) return mesh;
  sense::SurfacePlacement placement;
  placement.centre_xy_mm = parse_xy(o.at, "--at");
  return sense::place_on_table(mesh, placement);
}

// --active: the seed and the next best touches over the grid's footprint; writes the
// recording, the contacts (for `tactile reconstruct --method gpis --contacts`), the truth,
// the approaches and active.json (the order, the planning times).
int run_active_probe(const ProbeOptions& o, const geom::Mesh& mesh, const sense::GridPlan& plan) {
  ProbingArea area;
  area.lo = area.hi = plan.points.front().xy;
  for (const sense::GridPoint& p : plan.points) {
    area.lo = area.lo.cwiseMin(p.xy);
    area.hi = area.hi.cwiseMax(p.xy);
  }
  const int budget = o.budget > 0 ? o.budget : static_cast<int>(plan.points.size());
  ActiveProbingOptions probing = o.probing;
  probing.order_seed = o.seed;
  const ActiveProbingRun run = run_active_probing(mesh, area, plan.module_offset, budget,
                                                  simulation_options(o.noise, o.seed), probing);
  nlohmann::json chosen = nlohmann::json::array();
  for (std::size_t i = 0; i < run.chosen.size(); ++i) {
    const Eigen::Vector2d& xy = run.candidates[run.chosen[i]];
    chosen.push_back({{"xy_mm", {xy.x(), xy.y()}}, {"plan_ms", 1000.0 * run.plan_seconds[i]}});
  }
  std::size_t reachable = 0;
  for (bool r : run.reachable) reachable += r;
  const nlohmann::json summary = {
      {"order", probing.order},
      {"criterion", probing.criterion},
      {"budget", budget},
      {"seed_grid", probing.seed_grid},
      {"area_mm", {{"lo", {area.lo.x(), area.lo.y()}}, {"hi", {area.hi.x(), area.hi.y()}}}},
      {"candidates", run.candidates.size()},
      {"reachable_candidates", reachable},
      {"chosen", chosen},
      {"contacts", run.contacts.size()},
      {"hyperparameters",
       {{"length_scale_mm", run.hyper.length_scale}, {"signal_std_mm", run.hyper.signal_std}}},
      {"refits", run.refits},
      {"refit_s", run.refit_seconds}};
  std::filesystem::create_directories(o.output);
  const std::filesystem::path dir(o.output);
  geom::StagedOutputs outputs;
  outputs.stage((dir / "recording.csv").string(), [&](const std::string& tmp) {
    sense::write_recording_csv(tmp, run.simulation.recording);
  });
  outputs.stage((dir / "contacts.csv").string(),
                [&](const std::string& tmp) { geom::write_contact_list_csv(tmp, run.contacts); });
  outputs.stage((dir / "truth.stl").string(),
                [&](const std::string& tmp) { geom::write_mesh(tmp, mesh); });
  outputs.stage((dir / "approaches.json").string(),
                [&](const std::string& tmp) { write_json(tmp, approaches_json(run.simulation)); });
  outputs.stage((dir / "active.json").string(),
                [&](const std::string& tmp) { write_json(tmp, summary); });
  outputs.commit();
  double plan_max = 0.0;
  for (double t : run.plan_seconds) plan_max = std::max(plan_max, t);
  std::printf(
      "%zu approaches (%d seed, %zu chosen of %zu reachable candidates), %zu contacts; "
      "planning at most %.1f ms per touch\n",
      run.simulation.approaches.size(),
      static_cast<int>(run.simulation.approaches.size() - run.chosen.size()), run.chosen.size(),
      reachable, run.contacts.size(), 1000.0 * plan_max);
  std::printf("wrote %s/{recording.csv, contacts.csv, truth.stl, approaches.json, active.json}\n",
              o.output.c_str());
  return 0;
}

int run_probe(const ProbeOptions& o) {
  const geom::Mesh mesh = probed_mesh(o);
  sense::GridPlan plan = o.grid.empty() ? sense::centred_grid_plan(mesh, o.spacing, o.rows, o.cols)
                                        : sense::read_grid_plan(o.grid);
  if (o.module_offset) plan.module_offset = *o.module_offset;
  if (o.active) return run_active_probe(o, mesh, plan);
  if (o.budget > 0) throw InputError("--budget", "needs --active");
  const sense::ProbingSimulation simulation =
      sense::simulate_probing(mesh, plan, simulation_options(o.noise, o.seed));

  std::filesystem::create_directories(o.output);
  const std::filesystem::path dir(o.output);
  geom::StagedOutputs outputs;
  outputs.stage((dir / "recording.csv").string(), [&](const std::string& tmp) {
    sense::write_recording_csv(tmp, simulation.recording);
  });
  outputs.stage((dir / "plan.json").string(),
                [&](const std::string& tmp) { sense::write_grid_plan(tmp, simulation.plan); });
  outputs.stage((dir / "truth.stl").string(),
                [&](const std::string& tmp) { geom::write_mesh(tmp, mesh); });
  outputs.stage((dir / "approaches.json").string(),
                [&](const std::string& tmp) { write_json(tmp, approaches_json(simulation)); });
  outputs.commit();

  std::size_t contacts = 0;
  std::size_t blocked = 0;
  for (const auto& a : simulation.approaches) {
    contacts += a.contact;
    blocked += a.case_touched;
  }
  const auto& frames = simulation.recording.frames;
  std::printf("%zu grid points, %zu contacts, %zu blocked by the case; %zu frames, %.1f s\n",
              simulation.approaches.size(), contacts, blocked, frames.size(),
              frames.empty() ? 0.0 : frames.back().t);
  std::printf("wrote %s/{recording.csv, plan.json, truth.stl, approaches.json}\n",
              o.output.c_str());
  return 0;
}

}  // namespace

Command add_probe_command(CLI::App& parent) {
  auto o = std::make_shared<ProbeOptions>();
  CLI::App* app = parent.add_subcommand(
      "probe",
      "Simulated probing of a mesh: OMX arm, compliant module, MARG and barometer -> "
      "recording CSV + grid plan");
  auto* mesh = app->add_option("--mesh", o->mesh, "ground-truth mesh (STL/PLY/OBJ, mm)")
                   ->check(CLI::ExistingFile);
  auto* surface = app->add_option("--surface", o->surface,
                                  "or a reference surface (tactile make-surface --list)");
  mesh->excludes(surface);
  auto* grid = app->add_option("--grid", o->grid, "grid plan JSON (base frame, mm)")
                   ->check(CLI::ExistingFile);
  auto* spacing = app->add_option("--spacing", o->spacing,
                                  "or a centred grid over the mesh with this spacing (mm)")
                      ->capture_default_str();
  grid->excludes(spacing);
  app->add_option("--rows", o->rows, "rows of the centred grid (along y; default: as many as fit)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--cols", o->cols, "columns of the centred grid (along x)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--at", o->at, "X,Y (mm): centre of the mesh's footprint in the base frame")
      ->capture_default_str();
  app->add_flag("--as-is", o->as_is, "take the mesh's coordinates as base-frame coordinates");
  app->add_option("--module-offset", o->module_offset,
                  "mm the module sticks out of the gripper (thesis Surface 2: 20); default: "
                  "the plan's, else 0");
  app->add_option("--seed", o->seed, "seed of every random generator")->capture_default_str();
  add_noise_options(*app, o->noise);
  app->add_option("--resolution", o->resolution, "with --surface: mesh resolution (mm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("-o,--output", o->output, "output folder")->required();
  app->add_flag(
      "--active", o->active,
      "active probing over the grid's footprint: a seed grid, then the next best "
      "touch from the GPIS posterior (--criterion; writes contacts.csv and active.json, no "
      "plan)");
  app->add_option("--budget", o->budget,
                  "with --active: approaches in all, seed included (default: the grid's count)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--order", o->probing.order, "with --active: active or random")
      ->check(CLI::IsMember({"active", "random"}))
      ->capture_default_str();
  app->add_option("--criterion", o->probing.criterion,
                  std::string("with --active: the active order's choice, ") + kCriterionHelp)
      ->capture_default_str();
  app->add_option("--seed-grid", o->probing.seed_grid, "with --active: seed N x N")
      ->check(CLI::Range(2, 10))
      ->capture_default_str();
  app->add_option("--candidate-step", o->probing.candidate_step_mm,
                  "with --active: lattice step of the candidate approach points (mm)")
      ->check(CLI::Range(1.0, 50.0))
      ->capture_default_str();
  app->add_flag("--strict-flags", o->probing.strict_flags,
                "with --active: the GP drops every flagged contact (default: arm-touched-first "
                "is ignored)");
  app->add_option("--max-tilt", o->probing.max_tilt_deg,
                  "with --active: reachable means the tool within this many degrees of "
                  "straight down")
      ->check(CLI::Range(0.0, 35.0))
      ->capture_default_str();
  return {app, [o] { return run_probe(*o); }};
}

}  // namespace tactile::cli
