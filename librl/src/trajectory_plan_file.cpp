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

// The file at `path` as a JSON object whose "format" is `format`; `what` names the file in
// the errors ("the plan file", "an adjusted trajectory").
nlohmann::json read_format(const std::string& path, const char* format, const char* file,
                           const char* what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, std::string("cannot open ") + file);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path, "not valid JSON");
  const auto f = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || f == j.end() || !f->is_string() || f->get<std::string>() != format) {
    throw InputError(path, std::string("not ") + what + " (format \"" + format + "\")");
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
  const nlohmann::json j =
      read_format(path, kTrajectoryPlanFormat, "the plan file", "a trajectory plan");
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

std::vector<Eigen::Vector4d> read_settled_poses(const std::string& path) {
  const nlohmann::json j = read_format(path, kAdjustedTrajectoryFormat, "the adjusted trajectory",
                                       "an adjusted trajectory");
  std::vector<Eigen::Vector4d> poses;
  try {
    for (const nlohmann::json& w : j.at("waypoints")) {
      if (!w.value("success", false)) continue;
      const nlohmann::json& q = w.at("pose_i");
      Eigen::Vector4d pose;
      for (int k = 0; k < 4; ++k) {
        if (!q.is_array() || q.size() != 4 || !q[k].is_number()) {
          throw InputError(path, "a pose_i is not four joint angles");
        }
        pose[k] = q[k].get<double>();
      }
      if (!pose.allFinite()) throw InputError(path, "a pose_i is not finite");
      poses.push_back(pose);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed adjusted trajectory: ") + e.what());
  }
  if (poses.size() < 2) {
    throw InputError(
        path, std::to_string(poses.size()) + " settled waypoint(s): a slide needs at least two");
  }
  return poses;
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
