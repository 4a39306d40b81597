// Trajectory planning on an estimate and waypoint adjustment (trajectory_planner.hpp,
// waypoint_adjustment.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/geom/grid_solid.hpp"
#include "tactile/rl/pressure_baselines.hpp"
#include "tactile/rl/trajectory_planner.hpp"
#include "tactile/rl/waypoint_adjustment.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::rl {
namespace {

// z(x, y) = 40 + slope_x (x - 150) + slope_y y + 5 sin((x - 150) / 20): a wave along x
// in front of the arm, optionally inclined across its plane (slope_y).
struct Analytic {
  double slope_x = 0.0;
  double slope_y = 0.0;
  double z(double x, double y) const {
    return 40.0 + slope_x * (x - 150.0) + slope_y * y + 5.0 * std::sin((x - 150.0) / 20.0);
  }
  Eigen::Vector3d normal(double x, double /*y*/) const {
    const double dzdx = slope_x + 0.25 * std::cos((x - 150.0) / 20.0);
    return Eigen::Vector3d(-dzdx, -slope_y, 1.0).normalized();
  }
};

// Exact contacts on a 5 x 7 grid, 20 mm apart (rows along y, columns along x), patched.
geom::PatchGrid estimate_of(const Analytic& s) {
  std::vector<geom::Contact> contacts;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 7; ++c) {
      geom::Contact k;
      const double x = 90.0 + 20.0 * c, y = -40.0 + 20.0 * r;
      k.position = Eigen::Vector3d(x, y, s.z(x, y));
      k.normal = s.normal(x, y);
      k.row = r;
      k.col = c;
      contacts.push_back(k);
    }
  }
  return geom::PatchGrid(geom::ContactGrid(5, 7, contacts));
}

TEST(TrajectoryPlanner, WaypointsAreTenMillimetresApartOnTheSurfaceAlongTheDirection) {
  const Analytic surface;
  TrajectoryPlanOptions options;
  options.count = 6;
  options.start_xy = Eigen::Vector2d(110.0, 0.0);
  const std::vector<PlannedWaypoint> plan = plan_trajectory(estimate_of(surface), options);
  ASSERT_EQ(plan.size(), 6u);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const EstimatePoint& p = plan[k].on_estimate;
    EXPECT_NEAR(p.point.y(), 0.0, 1e-6) << k;  // along +x from the start
    // On the estimate, and the estimate near the analytic surface and its normal.
    EXPECT_NEAR(p.point.z(), surface.z(p.point.x(), p.point.y()), 0.3) << k;
    EXPECT_GT(p.normal.dot(surface.normal(p.point.x(), p.point.y())), std::cos(0.05)) << k;
    if (k > 0) {
      EXPECT_NEAR(plan[k].distance_from_previous_mm, 10.0, 0.01) << k;
      EXPECT_GT(p.point.x(), plan[k - 1].on_estimate.point.x());
    }
  }
  EXPECT_NEAR(plan[0].on_estimate.point.x(), 110.0, 1e-6);
}

TEST(TrajectoryPlanner, PosesPutTheContactPointOnTheWaypointWithTheToolAlongTheNormal) {
  TrajectoryPlanOptions options;
  options.count = 4;
  options.start_xy = Eigen::Vector2d(120.0, 0.0);
  const std::vector<PlannedWaypoint> plan = plan_trajectory(estimate_of(Analytic{}), options);
  const sense::OpenManipulatorX arm(options.arm);
  for (const PlannedWaypoint& w : plan) {
    ASSERT_TRUE(w.reachable);
    EXPECT_TRUE(w.exact_pitch);
    const sense::ToolPose tool = arm.forward(w.joints);
    EXPECT_LT((tool.position - w.on_estimate.point).norm(), 1e-6);
    // In the arm's plane (y = 0, no slope across it) the tool can follow the normal.
    EXPECT_LT(w.residual_tilt_rad, 1e-6);
    EXPECT_NEAR(tool.rotation.col(0).dot(-w.on_estimate.normal), 1.0, 1e-9);
  }
}

TEST(TrajectoryPlanner, InclinationAcrossTheArmsPlaneLeavesAResidualTilt) {
  Analytic surface;
  surface.slope_y = std::tan(10.0 * M_PI / 180.0);
  TrajectoryPlanOptions options;
  options.count = 3;
  options.start_xy = Eigen::Vector2d(130.0, 0.0);
  for (const PlannedWaypoint& w : plan_trajectory(estimate_of(surface), options)) {
    ASSERT_TRUE(w.reachable);
    // At y = 0 the arm's plane is x-z: the normal's y component is what it cannot follow.
    const double across = std::asin(std::abs(w.on_estimate.normal.y()));
    EXPECT_NEAR(w.residual_tilt_rad, across, 1e-6);
    EXPECT_GT(w.residual_tilt_rad, 8.0 * M_PI / 180.0);
  }
}

TEST(TrajectoryPlanner, StopsAtTheEstimatesBorderAndRejectsBadInput) {
  const geom::PatchGrid estimate = estimate_of(Analytic{});
  TrajectoryPlanOptions options;
  options.count = 50;  // 500 mm: far beyond the 120 mm estimate
  options.start_xy = Eigen::Vector2d(100.0, 0.0);
  const std::vector<PlannedWaypoint> plan = plan_trajectory(estimate, options);
  EXPECT_GE(plan.size(), 10u);
  EXPECT_LE(plan.size(), 12u);
  EXPECT_LE(plan.back().on_estimate.point.x(), 210.0 + 1e-6);

  options.start_xy = Eigen::Vector2d(400.0, 0.0);
  EXPECT_THROW(plan_trajectory(estimate, options), InputError);
  options.start_xy = Eigen::Vector2d(150.0, 0.0);
  options.count = 0;
  EXPECT_THROW(plan_trajectory(estimate, options), InputError);
  options.count = 3;
  options.direction_xy = Eigen::Vector2d::Zero();
  EXPECT_THROW(plan_trajectory(estimate, options), InputError);
  options.direction_xy = Eigen::Vector2d(1.0, 0.0);
  options.spacing_mm = -1.0;
  EXPECT_THROW(plan_trajectory(estimate, options), InputError);
  options.spacing_mm = 10.0;
  options.start_xy = Eigen::Vector2d(150.0, NAN);
  EXPECT_THROW(plan_trajectory(estimate, options), InputError);
}

// A flat slab 10 mm high, placed in front of the arm, and waypoints given on its top.
geom::Mesh flat_slab() {
  geom::GridSurface top;
  top.rows = top.cols = 11;
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 11; ++c) top.vertices.emplace_back(10.0 * c, 10.0 * r, 10.0);
  return sense::place_on_table(geom::close_grid_to_solid(top, Eigen::Vector3d::UnitZ(), 0.0));
}

// Checks every adjusted waypoint of `adjusted` settled with a consistent hold.
void expect_settled(const std::vector<AdjustedWaypoint>& adjusted, double estimate_z,
                    const AdjustmentOptions& options) {
  const sense::OpenManipulatorX arm;
  for (const AdjustedWaypoint& a : adjusted) {
    EXPECT_TRUE(a.success()) << a.waypoint << " " << adjustment_end_name(a.end);
    EXPECT_GE(a.baro_counts, 150.0);
    EXPECT_LE(a.baro_counts, 250.0);
    EXPECT_GE(a.steps, options.settle_readings);
    EXPECT_LE(a.steps, options.max_steps);
    EXPECT_LT(a.offset_mm, -1.0);  // pressed into the estimate (a > 0 retreats)
    // pose_i puts the contact point where the arm stood: p_i + N * stance offset.
    EXPECT_LT((arm.forward(a.joints).position - a.position).norm(), 1e-6);
    EXPECT_NEAR(a.position.z(), estimate_z + a.stance_offset_mm, 1e-9);
    EXPECT_GT(a.contact_normal.z(), std::cos(0.02));
  }
}

TEST(WaypointAdjustment, ProportionalControllerSettlesInTheBandOnAFlatSurface) {
  const geom::Mesh slab = flat_slab();
  // The estimate on the truth (z = 10) at four waypoints, the last one off the slab.
  std::vector<Eigen::Vector3d> points = {
      {130, -10, 10}, {140, 0, 10}, {150, 10, 10}, {160, 20, 10}, {400, 0, 10}};
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::UnitZ());
  std::vector<int> kept;
  const auto surface = PressureSurface::from_waypoints(slab, points, normals,
                                                       PressureSurfaceOptions::defaults(), &kept);
  EXPECT_EQ(kept, (std::vector<int>{0, 1, 2, 3}));
  AdjustmentOptions options;
  options.seed = 11;
  ProportionalPressureController controller;  // doc/results.md's tuned a0 -0.5, gain 0.05
  controller.gain = 0.05;
  const std::vector<AdjustedWaypoint> adjusted = adjust_waypoints(surface, controller, options);
  ASSERT_EQ(adjusted.size(), 4u);
  expect_settled(adjusted, 10.0, options);
}

TEST(WaypointAdjustment, TunedOffsetFailsWhereTheEstimateLiesWellAboveTheTruth) {
  const geom::Mesh slab = flat_slab();
  // 1.5 mm above the truth: a0 = -0.5 presses 2.5 mm, 1 mm into the slab, ~65 counts.
  const auto surface =
      PressureSurface::from_waypoints(slab, {{130, -10, 11.5}, {140, 0, 11.5}},
                                      std::vector<Eigen::Vector3d>(2, Eigen::Vector3d::UnitZ()),
                                      PressureSurfaceOptions::defaults());
  AdjustmentOptions options;
  ProportionalPressureController tuned;
  tuned.gain = 0.05;
  for (const AdjustedWaypoint& a : adjust_waypoints(surface, tuned, options)) {
    EXPECT_FALSE(a.success());
    EXPECT_EQ(a.end, AdjustmentEnd::step_cap);
    EXPECT_EQ(a.steps, options.max_steps);
    EXPECT_LT(a.baro_counts, 150.0);
  }
}

TEST(WaypointAdjustment, ReportsContactLossAndRejectsBadInput) {
  const geom::Mesh slab = flat_slab();
  const auto surface = PressureSurface::from_waypoints(
      slab, {{140, 0, 11}}, {Eigen::Vector3d::UnitZ()}, PressureSurfaceOptions::defaults());
  AdjustmentOptions options;
  PressureControlEnv env(surface, options.env);
  // Retreating fully: the module leaves the surface, the episode terminates.
  const auto retreat = [](const Obs&) { return Action::Constant(1, 1.0); };
  const AdjustedWaypoint lost = adjust_waypoint(env, 0, retreat, options);
  EXPECT_EQ(lost.end, AdjustmentEnd::terminated);
  EXPECT_FALSE(lost.success());
  EXPECT_THROW(adjust_waypoint(env, 1, retreat, options), InputError);
  options.settle_readings = 0;
  EXPECT_THROW(adjust_waypoint(env, 0, retreat, options), InputError);
  options.settle_readings = 3;
  options.band_min_counts = 300.0;
  EXPECT_THROW(adjust_waypoint(env, 0, retreat, options), InputError);
  EXPECT_THROW(PressureSurface::from_waypoints(slab, {{400, 0, 11}}, {Eigen::Vector3d::UnitZ()},
                                               PressureSurfaceOptions::defaults()),
               InputError);
  EXPECT_THROW(
      PressureSurface::from_waypoints(slab, {{140, 0, 11}}, {}, PressureSurfaceOptions::defaults()),
      InputError);
}

TEST(PressureControlEnv, ResetAtGivesTheChosenWaypointWithResetsParameters) {
  const geom::Mesh slab = flat_slab();
  const auto surface = PressureSurface::from_waypoints(
      slab, {{130, 0, 11}, {150, 0, 11}}, std::vector<Eigen::Vector3d>(2, Eigen::Vector3d::UnitZ()),
      PressureSurfaceOptions::defaults());
  PressureControlEnv a(surface), b(surface);
  const auto [obs_a, info_a] = a.reset(5);
  const int drawn = static_cast<int>(info_a.values.at("waypoint"));
  const auto [obs_b, info_b] = b.reset_at(drawn, 5);
  EXPECT_EQ(obs_a, obs_b);
  EXPECT_EQ(info_a.values.at("latency"), info_b.values.at("latency"));
  b.reset_at(1 - drawn, 5);
  EXPECT_EQ(&b.waypoint(), &surface->waypoints()[1 - drawn]);
  EXPECT_THROW(b.reset_at(2, 5), InputError);
  EXPECT_THROW(b.reset_at(-1, 5), InputError);
}

}  // namespace
}  // namespace tactile::rl
