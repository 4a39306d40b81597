#pragma once
// Exploratory trajectories planned on a surface reconstruction (thesis Sections 4.2.2 and
// 4.3.2): waypoints p_1, p_2, ... about 1 cm apart along a chosen direction, each on the
// estimate (a geom::PatchGrid, the thesis' NURBS patches) with the estimate's normal, and
// the arm's pose there with the tool aligned with the normal as far as the 4-DoF
// OpenMANIPULATOR-X allows. The thesis picked its waypoints by hand; this plans them
// automatically. doc/trajectories.md describes the method and its choices.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "tactile/geom/patch_grid.hpp"
#include "tactile/sense/omx_kinematics.hpp"

namespace tactile::rl {

struct TrajectoryPlanOptions {
  // (x, y) of the first waypoint (mm, base frame). NaN: the trajectory is centred on the
  // estimate's middle (grid parameter (rows/2, cols/2)).
  Eigen::Vector2d start_xy{NAN, NAN};
  Eigen::Vector2d direction_xy{1.0, 0.0};  // heading in the base's xy plane (any length)
  int count = 5;                           // waypoints
  double spacing_mm = 10.0;  // straight-line distance between neighbours on the surface
                             // (Section 4.2.2: "an average distance of 1cm")
  sense::OmxGeometry arm;    // module_offset_mm included

  // Throws InputError("trajectory plan", ...) for count < 1, a non-positive spacing, a
  // zero or non-finite direction, or a start with one NaN coordinate.
  void validate() const;
};

// A point on the estimate: vertically under (x, y).
struct EstimatePoint {
  double grid_row = 0.0;  // global grid coordinates: cell index + local parameter,
  double grid_col = 0.0;  // in [0, rows] x [0, cols] of the PatchGrid
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // mm, base frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, oriented like the contacts
};

// The estimate's point whose (x, y) is `xy` (mm): Newton on the grid coordinates from the
// nearest of a coarse sampling. nullopt when (x, y) lies outside the estimate's footprint
// (no grid point within 0.05 mm in x, y).
std::optional<EstimatePoint> project_on_estimate(const geom::PatchGrid& estimate,
                                                 const Eigen::Vector2d& xy);

struct PlannedWaypoint {
  EstimatePoint on_estimate;
  double distance_from_previous_mm = 0.0;  // straight line, 0 for the first
  // The pose that aligns the tool with -normal in the arm's vertical plane (the pitch of
  // rl::aligning_pitch, or the closest reachable one).
  bool reachable = false;    // IK found joints within the limits
  bool exact_pitch = false;  // the aligning pitch itself was reachable
  double pitch_rad = 0.0;
  Eigen::Vector4d joints = Eigen::Vector4d::Constant(NAN);  // rad, NaN when unreachable
  double residual_tilt_rad = NAN;  // angle between the module's axis and the normal: the
                                   // part a 4-DoF arm cannot follow (across its plane)
};

// Plans `options.count` waypoints from the start along the direction, each the
// projection of (x, y) on the estimate, the next (x, y) chosen so that the straight-line
// distance on the surface is spacing_mm (secant iteration). Stops early (fewer
// waypoints) when the next one would leave the estimate. Throws like validate(), and
// InputError("trajectory plan", ...) when the start is not over the estimate.
std::vector<PlannedWaypoint> plan_trajectory(const geom::PatchGrid& estimate,
                                             const TrajectoryPlanOptions& options);

}  // namespace tactile::rl
