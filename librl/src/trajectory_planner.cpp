#include "tactile/rl/trajectory_planner.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tactile/geom/error.hpp"
#include "tactile/rl/pressure_control_env.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::rl {
namespace {

constexpr double kOnEstimateTolerance_mm = 0.05;

void require(bool ok, const char* reason) {
  if (!ok) throw InputError("trajectory plan", reason);
}

// The estimate at global grid coordinates (s, t), clamped to the grid.
EstimatePoint evaluate(const geom::PatchGrid& g, double s, double t) {
  s = std::clamp(s, 0.0, static_cast<double>(g.rows()));
  t = std::clamp(t, 0.0, static_cast<double>(g.cols()));
  const int r = std::min(static_cast<int>(std::floor(s)), g.rows() - 1);
  const int c = std::min(static_cast<int>(std::floor(t)), g.cols() - 1);
  const geom::PatchGrid::Sample sample = g.sample(r, c, s - r, t - c);
  EstimatePoint p;
  p.grid_row = s;
  p.grid_col = t;
  p.point = sample.point;
  p.normal = sample.normal.normalized();
  return p;
}

// Nearest in (x, y) of a 4 x 4 sampling of every cell: Newton's start.
EstimatePoint coarse_nearest(const geom::PatchGrid& g, const Eigen::Vector2d& xy) {
  EstimatePoint best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          const EstimatePoint p = evaluate(g, r + (i + 0.5) / 4.0, c + (j + 0.5) / 4.0);
          const double d = (p.point.head<2>() - xy).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best = p;
          }
        }
      }
    }
  }
  return best;
}

}  // namespace

void TrajectoryPlanOptions::validate() const {
  require(count >= 1, "count must be at least 1");
  require(std::isfinite(spacing_mm) && spacing_mm > 0.0, "spacing must be a positive number");
  require(direction_xy.allFinite() && direction_xy.norm() > 1e-9,
          "direction must be a finite, non-zero (x, y) vector");
  require(start_xy.allFinite() || (std::isnan(start_xy.x()) && std::isnan(start_xy.y())),
          "start must give both x and y (or neither)");
}

std::optional<EstimatePoint> project_on_estimate(const geom::PatchGrid& estimate,
                                                 const Eigen::Vector2d& xy) {
  EstimatePoint p = coarse_nearest(estimate, xy);
  // Newton on (s, t) -> (x, y) with a central-difference Jacobian; the clamp to the grid
  // keeps a target outside the footprint from wandering off.
  constexpr double h = 1e-5;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Vector2d error = p.point.head<2>() - xy;
    if (error.norm() < 1e-6) break;
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = (evaluate(estimate, p.grid_row + h, p.grid_col).point.head<2>() -
                       evaluate(estimate, p.grid_row - h, p.grid_col).point.head<2>()) /
                      (2 * h);
    jacobian.col(1) = (evaluate(estimate, p.grid_row, p.grid_col + h).point.head<2>() -
                       evaluate(estimate, p.grid_row, p.grid_col - h).point.head<2>()) /
                      (2 * h);
    if (std::abs(jacobian.determinant()) < 1e-12) break;
    const Eigen::Vector2d delta = jacobian.partialPivLu().solve(error);
    p = evaluate(estimate, p.grid_row - delta.x(), p.grid_col - delta.y());
  }
  if ((p.point.head<2>() - xy).norm() > kOnEstimateTolerance_mm) return std::nullopt;
  return p;
}

namespace {

// The pose at one waypoint: the aligning pitch, else the closest reachable one.
void solve_pose(PlannedWaypoint& w, const sense::OpenManipulatorX& arm) {
  const Eigen::Vector3d& point = w.on_estimate.point;
  const Eigen::Vector3d& normal = w.on_estimate.normal;
  try {
    const sense::IkResult ik = arm.inverse(point, aligning_pitch(point, normal, arm.geometry()));
    w.reachable = true;
    w.exact_pitch = ik.exact;
    w.pitch_rad = ik.pitch;
    w.joints = ik.joints;
    const Eigen::Vector3d axis = sense::module_axes(arm.forward(ik.joints)).col(2);
    w.residual_tilt_rad = std::acos(std::clamp(axis.dot(normal), -1.0, 1.0));
  } catch (const InputError&) {
    w.reachable = false;
  }
}

// (x, y) of the next waypoint: a step along the direction whose chord on the surface from
// `from` is `spacing` (secant iteration on the step length).
std::optional<EstimatePoint> next_on_surface(const geom::PatchGrid& estimate,
                                             const EstimatePoint& from,
                                             const Eigen::Vector2d& direction, double spacing) {
  double step = spacing;
  std::optional<EstimatePoint> p;
  for (int iteration = 0; iteration < 8; ++iteration) {
    p = project_on_estimate(estimate, from.point.head<2>() + step * direction);
    if (!p) return std::nullopt;
    const double chord = (p->point - from.point).norm();
    if (std::abs(chord - spacing) < 1e-3 || chord < 1e-9) break;
    step *= spacing / chord;
  }
  return p;
}

}  // namespace

std::vector<PlannedWaypoint> plan_trajectory(const geom::PatchGrid& estimate,
                                             const TrajectoryPlanOptions& options) {
  options.validate();
  const Eigen::Vector2d direction = options.direction_xy.normalized();
  Eigen::Vector2d start = options.start_xy;
  if (!start.allFinite()) {
    const EstimatePoint middle = evaluate(estimate, estimate.rows() / 2.0, estimate.cols() / 2.0);
    start = middle.point.head<2>() - direction * options.spacing_mm * (options.count - 1) / 2.0;
  }
  std::optional<EstimatePoint> p = project_on_estimate(estimate, start);
  if (!p) {
    throw InputError("trajectory plan", "the start (" + std::to_string(start.x()) + ", " +
                                            std::to_string(start.y()) +
                                            ") mm is not over the estimate");
  }
  const sense::OpenManipulatorX arm(options.arm);
  std::vector<PlannedWaypoint> plan;
  while (p) {
    PlannedWaypoint w;
    w.on_estimate = *p;
    if (!plan.empty()) {
      w.distance_from_previous_mm = (p->point - plan.back().on_estimate.point).norm();
    }
    solve_pose(w, arm);
    plan.push_back(w);
    if (static_cast<int>(plan.size()) == options.count) break;
    p = next_on_surface(estimate, *p, direction, options.spacing_mm);
  }
  return plan;
}

}  // namespace tactile::rl
