#pragma once
// The trajectory plan file of `tactile trajectory plan` (doc/formats.md, "Trajectory plan
// JSON"): what it names as the ground truth, the estimate it was planned on, and the
// waypoints. Read by `tactile trajectory adjust` and the live pressure node
// (tactile_pressure_node), written by `tactile trajectory plan` and that node when it plans
// on a live session's contacts.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/rl/trajectory_planner.hpp"

namespace tactile::rl {

constexpr const char* kTrajectoryPlanFormat = "tactile-trajectory-plan";
// The adjusted trajectory of `tactile trajectory adjust` and the live pressure node.
constexpr const char* kAdjustedTrajectoryFormat = "tactile-trajectory-adjusted";

struct TrajectoryPlanFile {
  // The ground truth the plan names (a reference surface or a mesh file); both empty when
  // there is none (a live session on the real arm).
  std::string truth_reference;
  std::string truth_mesh;
  double truth_resolution_mm = 1.0;
  double module_offset_mm = 0.0;
  std::vector<Eigen::Vector3d> points;   // mm, base frame, on the estimate
  std::vector<Eigen::Vector3d> normals;  // the estimate's unit normals there
};

// Throws InputError(path, ...) for a missing file, invalid JSON, another format, missing or
// malformed fields (a point or normal that is not three finite numbers) or no waypoints.
TrajectoryPlanFile read_trajectory_plan(const std::string& path);

// The poses (joint angles q1..q4, rad) of the settled waypoints of an adjusted trajectory
// (`"format": "tactile-trajectory-adjusted"`, doc/formats.md): the waypoints whose
// "success" is true, in file order; what the ROS sliding node slides through. Throws
// InputError(path, ...) for a missing file, invalid JSON, another format, a malformed
// waypoint (a pose_i that is not four finite numbers) or fewer than two settled waypoints.
std::vector<Eigen::Vector4d> read_settled_poses(const std::string& path);

// Writes `plan` (planned with `options`) atomically. truth_json and estimate_json are the
// JSON text of the file's "truth" and "estimate" objects (what the caller knows of them).
// Throws InputError(path, ...) when it cannot be written or a JSON text is not an object.
void write_trajectory_plan(const std::string& path, const std::vector<PlannedWaypoint>& plan,
                           const TrajectoryPlanOptions& options, const std::string& truth_json,
                           const std::string& estimate_json);

}  // namespace tactile::rl
