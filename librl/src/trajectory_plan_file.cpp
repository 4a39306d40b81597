#include "tactile/rl/trajectory_plan_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::rl {
namespace {

Eigen::Vector3d read_vector3(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw InputError(path, "a waypoint's point or normal is not three numbers");
  }
  const Eigen::Vector3d v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw InputError(path, "a waypoint's point or normal is not finite");
  return v;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    j.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nlohmann::json());
  }
  return j;
}

nlohmann::json parse_object(const std::string& text, const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) throw InputError(path, "the plan's truth or estimate is not a JSON object");
  return j;
}

}  // namespace

TrajectoryPlanFile read_trajectory_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the plan file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, "not valid JSON");
  }
  if (!j.is_object() || j.value("format", "") != kTrajectoryPlanFormat) {
    throw InputError(
        path, std::string("not a trajectory plan (format \"") + kTrajectoryPlanFormat + "\")");
  }
  TrajectoryPlanFile plan;
  try {
    const nlohmann::json& truth = j.at("truth");
    plan.truth_reference = truth.value("reference", "");
    plan.truth_mesh = truth.value("mesh", "");
    plan.truth_resolution_mm = truth.value("resolution_mm", 1.0);
    plan.module_offset_mm = truth.value("module_offset_mm", 0.0);
    for (const nlohmann::json& w : j.at("waypoints")) {
      plan.points.push_back(read_vector3(w.at("point"), path));
      plan.normals.push_back(read_vector3(w.at("normal"), path));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed plan: ") + e.what());
  }
  if (plan.points.empty()) throw InputError(path, "the plan has no waypoints");
  return plan;
}

void write_trajectory_plan(const std::string& path, const std::vector<PlannedWaypoint>& plan,
                           const TrajectoryPlanOptions& options, const std::string& truth_json,
                           const std::string& estimate_json) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const PlannedWaypoint& w = plan[k];
    waypoints.push_back(
        {{"index", k},
         {"point", vector_json(w.on_estimate.point)},
         {"normal", vector_json(w.on_estimate.normal)},
         {"grid", {w.on_estimate.grid_row, w.on_estimate.grid_col}},
         {"distance_from_previous_mm", w.distance_from_previous_mm},
         {"reachable", w.reachable},
         {"exact_pitch", w.exact_pitch},
         {"pitch_rad", w.reachable ? nlohmann::json(w.pitch_rad) : nlohmann::json()},
         {"joints", vector_json(w.joints)},
         {"residual_tilt_deg",
          w.reachable ? nlohmann::json(w.residual_tilt_rad * 180.0 / M_PI) : nlohmann::json()}});
  }
  const nlohmann::json j = {{"format", kTrajectoryPlanFormat},
                            {"version", 1},
                            {"truth", parse_object(truth_json, path)},
                            {"estimate", parse_object(estimate_json, path)},
                            {"direction", vector_json(options.direction_xy.normalized())},
                            {"spacing_mm", options.spacing_mm},
                            {"requested_count", options.count},
                            {"waypoints", waypoints}};
  geom::write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace tactile::rl
