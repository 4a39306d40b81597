#include "sliding_waypoints.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "report_util.hpp"
#include "simulation_options.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/rl/trajectory_planner.hpp"
#include "tactile/rl/waypoint_adjustment.hpp"
#include "texture_collect.hpp"

namespace tactile::cli {
namespace {

geom::Mesh placed_reference(const std::string& name, double resolution_mm) {
  geom::ReferenceSurfaceOptions o;
  o.resolution_mm = resolution_mm;
  return sense::place_on_table(geom::make_reference_surface(name, o));
}

// The planned waypoints of one trajectory that the arm can reach.
struct PlannedPath {
  std::string name;
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<Eigen::Vector4d> joints;
  nlohmann::json waypoints = nlohmann::json::array();
};

PlannedPath plan_path(const geom::PatchGrid& estimate, const sense::SlidingTrajectory& thesis,
                      const Eigen::Vector2d& field_to_base, const PlannedSlidingOptions& o) {
  rl::TrajectoryPlanOptions plan;
  plan.start_xy = thesis.waypoints_xy.front() + field_to_base;
  plan.direction_xy = {1.0, 0.0};
  plan.count = o.waypoints;
  plan.spacing_mm = o.spacing_mm;
  plan.validate();
  PlannedPath path;
  path.name = thesis.name;
  for (const rl::PlannedWaypoint& w : rl::plan_trajectory(estimate, plan)) {
    path.waypoints.push_back({{"point", vector_json(w.on_estimate.point)},
                              {"normal", vector_json(w.on_estimate.normal)},
                              {"reachable", w.reachable},
                              {"pose", vector_json(w.joints)}});
    if (!w.reachable) continue;
    path.points.push_back(w.on_estimate.point);
    path.normals.push_back(w.on_estimate.normal);
    path.joints.push_back(w.joints);
  }
  if (path.joints.size() < 2) {
    throw InputError("sliding plan", "trajectory " + thesis.name + " keeps " +
                                         std::to_string(path.joints.size()) +
                                         " reachable waypoints on the estimate, needs two");
  }
  return path;
}

// The path's waypoints adjusted on `truth` once per execution: execution e starts from the
// planned points moved along their normals by the arm's repeatability (its own draw) and
// keeps pose_i where the controller held each; a waypoint the adjustment could not start
// from keeps its planned pose. `log` gets execution 0's adjustment, `ends` every end.
std::vector<sense::SlidingTrajectory> adjust_path(const PlannedPath& path, const geom::Mesh& truth,
                                                  const PlannedSlidingOptions& o,
                                                  std::uint64_t seed, nlohmann::json& log,
                                                  std::map<std::string, int>& ends) {
  const std::size_t n = path.joints.size();
  const int executions = std::max(1, o.executions);
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 29);
  std::normal_distribution<double> normal01(0.0, 1.0);
  std::vector<Eigen::Vector3d> points, normals;
  for (int e = 0; e < executions; ++e) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d nrm = path.normals[i].normalized();
      points.push_back(path.points[i] + nrm * (o.repeatability_std_mm * normal01(rng)));
      normals.push_back(nrm);
    }
  }
  rl::PressureSurfaceOptions surface_options = rl::PressureSurfaceOptions::defaults();
  surface_options.require_whole_face = false;
  std::vector<int> kept;
  const auto surface =
      rl::PressureSurface::from_waypoints(truth, points, normals, surface_options, &kept);
  ControllerSettings chosen = o.controller;
  if (!chosen.policy.empty()) chosen.controller.clear();  // a policy replaces the baseline
  LoadedController controller = load_controller(chosen, surface);
  controller.adjustment.seed = seed;
  const std::vector<rl::AdjustedWaypoint> adjusted =
      rl::adjust_waypoints(surface, controller.act, controller.adjustment);
  std::vector<sense::SlidingTrajectory> out(static_cast<std::size_t>(executions),
                                            sense::SlidingTrajectory{path.name, {}, path.joints});
  log = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) log.push_back({{"end", "not adjusted"}});
  ends["not adjusted"] += static_cast<int>(points.size() - adjusted.size());
  for (std::size_t j = 0; j < adjusted.size(); ++j) {
    const rl::AdjustedWaypoint& a = adjusted[j];
    const std::size_t flat = static_cast<std::size_t>(kept[j]);
    const std::size_t e = flat / n, i = flat % n;
    if (a.joints.allFinite()) out[e].joint_waypoints[i] = a.joints;
    ends[rl::adjustment_end_name(a.end)] += 1;
    if (e == 0)
      log[i] = {{"end", rl::adjustment_end_name(a.end)},
                {"steps", a.steps},
                {"stance_offset_mm", a.stance_offset_mm},
                {"true_baro", a.true_baro_counts},
                {"pose", vector_json(a.joints)}};
  }
  return out;
}

}  // namespace

ControllerSettings PlannedSlidingOptions::default_controller() {
  ControllerSettings s;
  s.controller = "integral";
  return s;
}

PlannedSliding plan_sliding_trajectories(const std::vector<std::string>& textures, int trajectories,
                                         bool adjust, const PlannedSlidingOptions& o) {
  const geom::Mesh shape = placed_reference("3", o.probing.resolution);
  const ProbedSurface probed = probe_mesh(shape, sense::centred_grid_plan(shape, o.probing.spacing),
                                          0.0, o.probing, o.probing.seed);
  geom::PatchGridOptions grid_options;
  grid_options.method = geom::parse_patch_method(o.method);
  const geom::PatchGrid estimate(
      geom::assemble_contact_grid(probed.contacts.contacts, "probed contacts"), grid_options);
  // thesis_trajectories speak the height field's coordinates; the mesh stands centred on
  // sense::SurfacePlacement's default, as the sliding simulator's surface does.
  const auto field = geom::reference_height_field("3");
  const Eigen::Vector2d field_to_base = sense::SurfacePlacement{}.centre_xy_mm -
                                        Eigen::Vector2d(field->width(), field->depth()) / 2.0;

  PlannedSliding out;
  out.summary = {{"estimate",
                  {{"surface", "3"},
                   {"probing_spacing_mm", o.probing.spacing},
                   {"seed", o.probing.seed},
                   {"noise", o.probing.noise.profile},
                   {"method", o.method},
                   {"contacts", probed.contacts.contacts.size()}}},
                 {"trajectories", nlohmann::json::array()}};
  std::vector<PlannedPath> paths;
  for (const sense::SlidingTrajectory& t : sense::thesis_trajectories(trajectories)) {
    paths.push_back(plan_path(estimate, t, field_to_base, o));
    out.unadjusted.push_back({paths.back().name, {}, paths.back().joints});
    out.summary["trajectories"].push_back(
        {{"name", paths.back().name}, {"planned", paths.back().waypoints}});
  }
  if (!adjust) return out;
  std::map<std::string, int> ends;
  for (const std::string& texture : textures) {
    const geom::Mesh truth = placed_reference(texture, o.probing.resolution);
    for (std::size_t k = 0; k < paths.size(); ++k) {
      nlohmann::json log;
      out.adjusted[texture].push_back(adjust_path(
          paths[k], truth, o, execution_seed(o.probing.seed, texture, static_cast<int>(k), 5, 0),
          log, ends));
      out.summary["trajectories"][k]["adjusted"][texture] = log;
    }
  }
  out.summary["adjustment_ends"] = ends;
  out.summary["executions_adjusted"] = std::max(1, o.executions);
  out.summary["controller"] = o.controller.policy.empty()
                                  ? nlohmann::json(o.controller.controller)
                                  : nlohmann::json({{"policy", o.controller.policy}});
  return out;
}

}  // namespace tactile::cli
