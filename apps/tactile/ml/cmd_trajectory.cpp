// `tactile trajectory plan|adjust` (doc/trajectories.md): plan an exploratory trajectory
// on a reconstruction made by simulated probing (thesis Sections 4.2.2, 4.3.2), then
// adjust each waypoint's pressure with a trained policy or the tuned proportional
// controller and store the joint poses pose_i (Eqs 4.23-4.24). Formats: doc/formats.md,
// "Trajectory plan JSON" and "Adjusted trajectory JSON".
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "experiments.hpp"
#include "pressure_controller_cli.hpp"
#include "report_util.hpp"
#include "simulation_options.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/rl/trajectory_plan_file.hpp"
#include "tactile/rl/trajectory_planner.hpp"

namespace tactile::cli {
namespace {

// The ground truth: a reference surface or a mesh file, placed in front of the arm.
struct TruthChoice {
  std::string surface;
  std::string mesh;
  double resolution_mm = 1.0;
  double module_offset_mm = 0.0;

  geom::Mesh load() const {
    if (!mesh.empty()) return sense::place_on_table(geom::read_mesh(mesh));
    geom::ReferenceSurfaceOptions options;
    options.resolution_mm = resolution_mm;
    return sense::place_on_table(geom::make_reference_surface(surface, options));
  }
  nlohmann::json to_json() const {
    nlohmann::json j = {{"resolution_mm", resolution_mm}, {"module_offset_mm", module_offset_mm}};
    if (mesh.empty()) {
      j["reference"] = surface;
    } else {
      j["mesh"] = mesh;
    }
    return j;
  }
};

struct PlanOptions {
  TruthChoice truth;
  ExperimentSettings settings;  // probing: --seed, --spacing, noise, --resolution
  std::string method = "hermite";
  std::string start;
  std::string direction = "1,0";
  int count = 5;
  double waypoint_spacing_mm = 10.0;
  std::string output;
};

int run_plan(PlanOptions o) {
  if (o.truth.surface.empty() == o.truth.mesh.empty()) {
    throw InputError("trajectory plan", "give exactly one of --surface NAME and --mesh FILE");
  }
  o.truth.resolution_mm = o.settings.resolution;
  rl::TrajectoryPlanOptions plan_options;
  if (!o.start.empty()) plan_options.start_xy = parse_xy(o.start, "--start");
  plan_options.direction_xy = parse_xy(o.direction, "--direction");
  plan_options.count = o.count;
  plan_options.spacing_mm = o.waypoint_spacing_mm;
  plan_options.arm.module_offset_mm = o.truth.module_offset_mm;
  plan_options.validate();

  const geom::Mesh truth = o.truth.load();
  log_stage("probing the surface (simulated) for the estimate");
  const ProbedSurface probed =
      probe_mesh(truth, sense::centred_grid_plan(truth, o.settings.spacing),
                 o.truth.module_offset_mm, o.settings, o.settings.seed);
  geom::PatchGridOptions grid_options;
  grid_options.method = geom::parse_patch_method(o.method);
  const geom::PatchGrid estimate(
      geom::assemble_contact_grid(probed.contacts.contacts, "probed contacts"), grid_options);
  log_stage("planning on the " + std::to_string(estimate.rows()) + " x " +
            std::to_string(estimate.cols()) + " patch estimate");
  const std::vector<rl::PlannedWaypoint> plan = rl::plan_trajectory(estimate, plan_options);
  int reachable = 0;
  for (const rl::PlannedWaypoint& w : plan) reachable += w.reachable;
  const nlohmann::json estimate_json = {{"probing_spacing_mm", o.settings.spacing},
                                        {"seed", o.settings.seed},
                                        {"noise", o.settings.noise.profile},
                                        {"method", o.method},
                                        {"contacts", probed.contacts.contacts.size()}};
  rl::write_trajectory_plan(o.output, plan, plan_options, o.truth.to_json().dump(),
                            estimate_json.dump());
  std::printf("%zu waypoints (%d reachable) of %d requested -> %s\n", plan.size(), reachable,
              o.count, o.output.c_str());
  return 0;
}

// A plan file (rl::read_trajectory_plan) with the ground truth it names.
struct ReadPlan {
  TruthChoice truth;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
};

ReadPlan read_plan(const std::string& path) {
  const rl::TrajectoryPlanFile file = rl::read_trajectory_plan(path);
  if (file.truth_reference.empty() == file.truth_mesh.empty()) {
    throw InputError(path, "the plan names no ground truth (truth.reference or truth.mesh)");
  }
  ReadPlan plan;
  plan.truth.surface = file.truth_reference;
  plan.truth.mesh = file.truth_mesh;
  plan.truth.resolution_mm = file.truth_resolution_mm;
  plan.truth.module_offset_mm = file.module_offset_mm;
  plan.points = file.points;
  plan.normals = file.normals;
  return plan;
}

struct AdjustOptions {
  std::string plan;
  ControllerSettings controller;
  std::string output;
};

nlohmann::json adjusted_json(const rl::AdjustedWaypoint& a) {
  return {{"adjusted", true},
          {"end", rl::adjustment_end_name(a.end)},
          {"success", a.success()},
          {"steps", a.steps},
          {"offset_mm", a.offset_mm},
          {"stance_offset_mm", a.stance_offset_mm},
          {"baro", a.baro_counts},
          {"true_baro", a.true_baro_counts},
          {"position", vector_json(a.position)},
          {"contact_normal", vector_json(a.contact_normal)},
          {"pose_i", vector_json(a.joints)},
          {"pitch_rad", a.pitch_rad},
          {"residual_tilt_deg", a.residual_tilt_rad * 180.0 / M_PI}};
}

int run_adjust(const AdjustOptions& o) {
  const ReadPlan plan = read_plan(o.plan);
  const geom::Mesh truth = plan.truth.load();
  rl::PressureSurfaceOptions surface_options = rl::PressureSurfaceOptions::defaults();
  surface_options.module_offset_mm = plan.truth.module_offset_mm;
  surface_options.require_whole_face = false;
  std::vector<int> kept;
  const std::shared_ptr<const rl::PressureSurface> surface =
      rl::PressureSurface::from_waypoints(truth, plan.points, plan.normals, surface_options, &kept);
  const LoadedController controller = load_controller(o.controller, surface);
  log_stage("adjusting " + std::to_string(kept.size()) + " of " +
            std::to_string(plan.points.size()) + " waypoints");
  const std::vector<rl::AdjustedWaypoint> adjusted =
      rl::adjust_waypoints(surface, controller.act, controller.adjustment);

  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    waypoints.push_back({{"index", k},
                         {"adjusted", false},
                         {"reason",
                          "not reachable within +-6 mm along the normal with one "
                          "pitch, or no surface under the face"}});
  }
  int settled = 0;
  double steps = 0.0;
  for (std::size_t j = 0; j < adjusted.size(); ++j) {
    nlohmann::json w = adjusted_json(adjusted[j]);
    w["index"] = kept[j];
    waypoints[kept[j]] = w;
    settled += adjusted[j].success();
    steps += adjusted[j].steps;
  }
  const rl::AdjustmentOptions& a = controller.adjustment;
  const nlohmann::json j = {{"format", rl::kAdjustedTrajectoryFormat},
                            {"version", 1},
                            {"plan", o.plan},
                            {"controller", controller.description},
                            {"band", {a.band_min_counts, a.band_max_counts}},
                            {"settle_readings", a.settle_readings},
                            {"max_steps", a.max_steps},
                            {"seed", a.seed},
                            {"summary",
                             {{"waypoints", plan.points.size()},
                              {"adjusted", adjusted.size()},
                              {"settled", settled},
                              {"mean_steps", adjusted.empty() ? 0.0 : steps / adjusted.size()}}},
                            {"waypoints", waypoints}};
  write_json(o.output, j);
  std::printf("%d of %zu waypoints settled in the band (%zu adjusted), mean %.1f steps -> %s\n",
              settled, plan.points.size(), adjusted.size(),
              adjusted.empty() ? 0.0 : steps / adjusted.size(), o.output.c_str());
  return 0;
}

}  // namespace

Command add_trajectory_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "trajectory", "Exploratory trajectories: plan on a reconstruction, adjust the pressure");
  app->require_subcommand(1);

  auto plan = std::make_shared<PlanOptions>();
  CLI::App* p = app->add_subcommand(
      "plan", "Plan waypoints ~10 mm apart on a simulated probing session's reconstruction");
  p->add_option("--surface", plan->truth.surface, "reference surface name (1..5, ...)");
  p->add_option("--mesh", plan->truth.mesh, "ground-truth mesh file instead (STL/OBJ/PLY)");
  p->add_option("--module-offset", plan->truth.module_offset_mm,
                "module offset beyond the tool point (mm; the thesis' surface 2: 20)")
      ->capture_default_str();
  p->add_option("--start", plan->start, "X,Y (mm) of the first waypoint (default: centred)");
  p->add_option("--direction", plan->direction, "X,Y heading in the base frame")
      ->capture_default_str();
  p->add_option("--count", plan->count, "waypoints")->capture_default_str();
  p->add_option("--waypoint-spacing", plan->waypoint_spacing_mm,
                "distance between waypoints on the surface (mm)")
      ->capture_default_str();
  add_patch_method_option(*p, plan->method);
  p->add_option("--seed", plan->settings.seed, "probing session's seed")->capture_default_str();
  p->add_option("--spacing", plan->settings.spacing, "probing grid spacing (mm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  p->add_option("--resolution", plan->settings.resolution, "reference mesh resolution (mm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_noise_options(*p, plan->settings.noise);
  p->add_option("-o,--output", plan->output, "plan.json")->required();

  auto adjust = std::make_shared<AdjustOptions>();
  CLI::App* a = app->add_subcommand(
      "adjust", "Adjust each waypoint's pressure in the simulated contact; store pose_i");
  a->add_option("--plan", adjust->plan, "plan.json of `tactile trajectory plan`")->required();
  add_controller_options(*a, adjust->controller);
  a->add_option("--seed", adjust->controller.adjustment.seed,
                "seed of the simulated modules (waypoint k: seed + k)")
      ->capture_default_str();
  a->add_option("-o,--output", adjust->output, "adjusted.json")->required();

  return {app, [p, plan, adjust] { return p->parsed() ? run_plan(*plan) : run_adjust(*adjust); }};
}

}  // namespace tactile::cli
