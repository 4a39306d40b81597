#include "tactile/sense/probing_simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_query.hpp"

namespace tactile::sense {
namespace {

void require(bool ok, const std::string& reason) {
  if (!ok) throw InputError("probing motion", reason);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

std::string point_name(const GridPoint& p) {
  std::ostringstream s;
  s.precision(4);
  s << "point (" << p.row << ", " << p.col << ") at x " << p.xy.x() << ", y " << p.xy.y() << " mm";
  return s.str();
}

// The module's state at one pose of the arm.
struct ModuleState {
  ModulePose pose;
  DiskSettling settling;
  double case_clearance = std::numeric_limits<double>::infinity();
};

// Footprint profiles of the current approach, cast once and shifted while the module moves
// along its own axis (a vertical descent with a straight-down tool), recast otherwise.
class FootprintCache {
 public:
  FootprintCache(const geom::MeshQuery& query, const CompliantModuleOptions& module)
      : query_(query),
        module_(module),
        disk_(disk_footprint(module.radius_mm, module.rings)),
        annulus_(annulus_footprint(module.radius_mm, module.case_radius_mm, module.case_rings)) {}

  ModuleState evaluate(const ModulePose& pose) {
    if (!valid_ || !reusable(pose)) recast(pose);
    const double along = (pose.centre - reference_.centre).dot(reference_.axes.col(2));
    ModuleState state;
    state.pose = pose;
    state.settling = settle_disk(disk_profile_.advanced(-along), module_);
    state.case_clearance = case_clearance_mm(case_profile_.advanced(-along), module_);
    return state;
  }

  void invalidate() { valid_ = false; }

 private:
  bool reusable(const ModulePose& pose) const {
    if ((pose.axes - reference_.axes).cwiseAbs().maxCoeff() > 1e-9) return false;
    const Eigen::Vector3d delta = pose.centre - reference_.centre;
    const Eigen::Vector3d axis = reference_.axes.col(2);
    return (delta - delta.dot(axis) * axis).norm() < 1e-6;
  }

  void recast(const ModulePose& pose) {
    reference_ = pose;
    disk_profile_ = cast_footprint(query_, pose, disk_, module_.cast_height_mm);
    case_profile_ = cast_footprint(query_, pose, annulus_, module_.cast_height_mm);
    valid_ = true;
  }

  const geom::MeshQuery& query_;
  const CompliantModuleOptions& module_;
  std::vector<FootprintSample> disk_;
  std::vector<FootprintSample> annulus_;
  bool valid_ = false;
  ModulePose reference_;
  FootprintProfile disk_profile_;
  FootprintProfile case_profile_;
};

// Rotation vector of R_prev^T R (sensor frame of the previous sample).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& previous, const Eigen::Matrix3d& current) {
  const Eigen::AngleAxisd delta(previous.transpose() * current);
  return delta.angle() * delta.axis();
}

class Session {
 public:
  Session(const geom::Mesh& mesh, const GridPlan& plan, const ProbingSimulationOptions& options)
      : options_(options),
        motion_(options.motion),
        arm_(arm_geometry(options, plan)),
        query_(mesh),
        module_(module_options(options, plan)),
        cache_(query_, module_),
        marg_(probing_marg_options(options), options.seed),
        barometer_(options.barometer, options.seed ^ 0x9E3779B97F4A7C15ULL),
        dt_(1.0 / options.motion.rate_hz) {
    const geom::BoundingBox box = geom::bounding_box(mesh);
    hover_z_ = box.max.z() + motion_.hover_clearance_mm;
    lowest_z_ = box.min.z() - motion_.max_depth_below_mm;
    result_.plan = plan;
    result_.plan.module_offset = arm_.geometry().module_offset_mm;
    result_.marg_biases = marg_.biases();
    Recording& r = result_.recording;
    r.channels.mag = r.channels.baro = r.channels.joints = r.channels.efforts = true;
  }

  ProbingSimulation run() {
    const std::vector<GridPoint> order = serpentine(result_.plan);
    check_reach(order);
    check_under_plan(order);
    for (const GridPoint& point : order) visit(point);
    return std::move(result_);
  }

  // One approach: the hover (calibration) before the first, then transit at hover height,
  // descent, hold and retreat. run() is visit() over the plan in serpentine order.
  const ApproachTruth& visit(const GridPoint& point) {
    if (!started_) {
      at_ = Eigen::Vector3d(point.xy.x(), point.xy.y(), hover_z_);
      const Eigen::Vector4d q0 = solve(at_, point);
      const int hover_frames = static_cast<int>(std::ceil(motion_.hover_duration_s / dt_));
      for (int i = 0; i < hover_frames; ++i) emit(q0, nullptr, false, Eigen::Vector3d::Zero());
      started_ = true;
    }
    const Eigen::Vector3d hover(point.xy.x(), point.xy.y(), hover_z_);
    transit(at_, hover, point);
    result_.approaches.push_back(approach(point));
    at_ = hover;
    return result_.approaches.back();
  }

  // ProbingSession::follow: segment by segment, joints linear in time; `blocked` once the
  // case has met the surface (the arm stalls there, pressing with the case's force).
  void follow(const std::vector<Eigen::Vector4d>& points, const std::vector<double>& times) {
    cache_.invalidate();
    if (!started_) last_q_ = points.front();  // a session that starts with a servo move
    started_ = true;
    Eigen::Vector4d from = last_q_;
    double t_from = 0.0;
    bool blocked = false;
    Eigen::Vector4d held = from;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const int frames = std::max(1, static_cast<int>(std::ceil((times[k] - t_from) / dt_ - 1e-9)));
      for (int i = 1; i <= frames; ++i) {
        const Eigen::Vector4d q =
            blocked ? held : Eigen::Vector4d(from + (points[k] - from) * (double(i) / frames));
        ModuleState state = module_state(q);
        if (!blocked && state.case_clearance < 0.0) {
          blocked = true;
          held = last_q_;
          state = module_state(held);
        }
        emit(blocked ? held : q, &state, i < frames || k + 1 < points.size(),
             blocked ? case_force(state) : Eigen::Vector3d::Zero());
      }
      from = points[k];
      t_from = times[k];
    }
    at_ = arm_.forward(last_q_).position;
  }

  // Throws InputError("grid plan", ...) when the point is out of reach at hover height or
  // at the deepest descent (as run() checks every planned point first).
  void check_point(const GridPoint& point) const { check_reach({point}); }

  ProbingSimulation& result() { return result_; }
  double hover_z() const { return hover_z_; }
  double lowest_z() const { return lowest_z_; }

 private:
  static OmxGeometry arm_geometry(const ProbingSimulationOptions& o, const GridPlan& plan) {
    OmxGeometry g = o.arm;
    g.module_offset_mm = plan.module_offset;
    return g;
  }

  // The case sits behind the module's offset too: moving the module out of the gripper
  // (Section 5.1.1, Surface 2) moves the case away from the surface.
  static CompliantModuleOptions module_options(const ProbingSimulationOptions& o,
                                               const GridPlan& plan) {
    CompliantModuleOptions m = o.module;
    m.case_setback_mm += std::max(0.0, plan.module_offset);
    return m;
  }

  static std::vector<GridPoint> serpentine(const GridPlan& plan) {
    std::vector<GridPoint> points = plan.points;
    std::sort(points.begin(), points.end(), [](const GridPoint& a, const GridPoint& b) {
      if (a.row != b.row) return a.row < b.row;
      return (a.row % 2 == 0) ? a.col < b.col : a.col > b.col;
    });
    return points;
  }

  Eigen::Vector4d solve(const Eigen::Vector3d& target, const GridPoint& point) const {
    try {
      return arm_.inverse(target, motion_.pitch_rad).joints;
    } catch (const InputError& e) {
      throw InputError("grid plan",
                       point_name(point) + " is outside the arm's reach (" + e.reason() + ")");
    }
  }

  void check_reach(const std::vector<GridPoint>& order) const {
    for (const GridPoint& p : order) {
      solve({p.xy.x(), p.xy.y(), hover_z_}, p);
      solve({p.xy.x(), p.xy.y(), lowest_z_}, p);
    }
  }

  void check_under_plan(const std::vector<GridPoint>& order) const {
    for (const GridPoint& p : order) {
      const Eigen::Vector3d origin(p.xy.x(), p.xy.y(), hover_z_ + 1.0);
      if (query_.cast_ray(origin, -Eigen::Vector3d::UnitZ()).hit) return;
    }
    throw InputError("probe", "the surface lies under none of the " + std::to_string(order.size()) +
                                  " planned points: it is outside the probed workspace");
  }

  // Straight line at hover height; the module is in the air.
  void transit(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const GridPoint& point) {
    const double length = (to - from).norm();
    const int steps = static_cast<int>(std::ceil(length / (motion_.transit_speed_mm_per_s * dt_)));
    for (int i = 1; i <= steps; ++i) {
      const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / steps);
      emit(solve(p, point), nullptr, true, Eigen::Vector3d::Zero());
    }
  }

  ApproachTruth approach(const GridPoint& point) {
    cache_.invalidate();
    ApproachTruth truth;
    truth.row = point.row;
    truth.col = point.col;
    double z = hover_z_;
    double stop_at = std::numeric_limits<double>::infinity();
    Eigen::Vector4d q;
    ModuleState state;
    // Descent: each frame the arm is one step lower, until the stop or the case blocks it.
    for (;;) {
      q = solve({point.xy.x(), point.xy.y(), z}, point);
      state = module_state(q);
      if (state.case_clearance < 0.0) {
        // The case is rigid: the arm stalls where it first met the surface.
        z -= state.case_clearance / std::max(1e-6, state.pose.axes(2, 2));
        q = solve({point.xy.x(), point.xy.y(), z}, point);
        state = module_state(q);
        truth.case_touched = true;
        emit(q, &state, true, case_force(state));
        break;
      }
      const double baro = emit(q, &state, true, Eigen::Vector3d::Zero());
      if (!truth.contact && baro >= motion_.contact_threshold_counts) {
        truth.contact = true;
        stop_at = t_ + motion_.stop_latency_s - 1e-9;
      }
      if (t_ >= stop_at || z <= lowest_z_) break;
      z = std::max(lowest_z_, z - motion_.descent_speed_mm_per_s * dt_);
    }
    // Hold.
    const Eigen::Vector3d force = truth.case_touched ? case_force(state) : Eigen::Vector3d::Zero();
    truth.t_hold_begin = t_;
    const int hold_frames = static_cast<int>(std::ceil(motion_.hold_s / dt_));
    for (int i = 0; i < hold_frames; ++i) emit(q, &state, false, force);
    truth.t_hold_end = t_;
    const ToolPose tool = arm_.forward(q);
    truth.exact_pitch = std::abs(tool.pitch - motion_.pitch_rad) < 1e-9;
    truth.pitch_rad = tool.pitch;
    truth.face_centre = tool.position;
    truth.axis = state.pose.axes.col(2);
    truth.normal = state.pose.axes * state.settling.normal;
    truth.indentation_mm = state.settling.indentation_mm;
    truth.force_N = contact_force_N(state.settling.indentation_mm, 0.0, module_);
    truth.baro_counts = barometer_response_counts(state.settling.indentation_mm, module_);
    truth.support_fraction = state.settling.support_fraction;
    truth.tilt_limited = state.settling.tilt_limited;
    // Retreat to hover height.
    while (z < hover_z_) {
      z = std::min(hover_z_, z + motion_.retreat_speed_mm_per_s * dt_);
      q = solve({point.xy.x(), point.xy.y(), z}, point);
      state = module_state(q);
      emit(q, &state, true, Eigen::Vector3d::Zero());
    }
    return truth;
  }

  Eigen::Vector3d case_force(const ModuleState& state) const {
    return motion_.case_stall_force_N * state.pose.axes.col(2);
  }

  ModuleState module_state(const Eigen::Vector4d& q) {
    const ToolPose tool = arm_.forward(q);
    ModulePose pose;
    pose.centre = tool.position;
    pose.axes = module_axes(tool);
    return cache_.evaluate(pose);
  }

  // Appends one frame at joints q; `state` null means in the air. Returns the barometer
  // reading (what the controller sees).
  double emit(const Eigen::Vector4d& q, const ModuleState* state, bool moving,
              const Eigen::Vector3d& extra_force) {
    ModuleState air;
    if (!state) {
      const ToolPose tool = arm_.forward(q);
      air.pose.centre = tool.position;
      air.pose.axes = module_axes(tool);
      state = &air;
    }
    const DiskSettling& s = state->settling;
    const double d = s.touching ? s.indentation_mm : 0.0;
    const double rate = first_frame_ ? 0.0 : (d - previous_indentation_) / dt_;
    const Eigen::Matrix3d orientation = state->pose.axes * s.tilt;

    SensorFrame f;
    f.t = t_ = frame_count_ * dt_;
    MargMotion motion;
    motion.sensor_to_base = orientation;
    motion.angular_velocity_sensor =
        first_frame_ ? Eigen::Vector3d::Zero()
                     : Eigen::Vector3d(rotation_vector(previous_orientation_, orientation) / dt_);
    motion.moving = moving;
    const MargReading m = marg_.read(motion);
    f.acc = m.acc;
    f.gyro = m.gyro;
    f.mag = m.mag;
    f.baro = barometer_.read(barometer_response_counts(d, module_), f.t);
    f.joints = options_.quantise_joints ? quantise_to_encoder(q) : q;
    last_q_ = q;
    const Eigen::Vector3d force =
        contact_force_N(d, rate, module_) * (state->pose.axes * s.normal) + extra_force;
    // The servos supply what holds the arm against gravity and the surface.
    f.efforts = -(arm_.joint_efforts(q, force) + arm_.gravity_efforts(q));
    result_.recording.frames.push_back(f);

    previous_indentation_ = d;
    previous_orientation_ = orientation;
    first_frame_ = false;
    ++frame_count_;
    return f.baro;
  }

  const ProbingSimulationOptions& options_;
  const ProbingMotionOptions& motion_;
  OpenManipulatorX arm_;
  geom::MeshQuery query_;
  CompliantModuleOptions module_;
  FootprintCache cache_;
  MargSimulator marg_;
  BarometerSimulator barometer_;
  double dt_;
  double hover_z_ = 0.0;
  double lowest_z_ = 0.0;
  double t_ = 0.0;
  long frame_count_ = 0;
  bool first_frame_ = true;
  double previous_indentation_ = 0.0;
  Eigen::Matrix3d previous_orientation_ = Eigen::Matrix3d::Identity();
  bool started_ = false;
  Eigen::Vector3d at_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d last_q_ = Eigen::Vector4d::Zero();  // the joints of the last frame
  ProbingSimulation result_;
};

}  // namespace

struct ProbingSession::Impl {
  Impl(const geom::Mesh& mesh, const GridPlan& plan, const ProbingSimulationOptions& o)
      : options(o), session(mesh, plan, options) {}
  ProbingSimulationOptions options;  // before session: it keeps a reference
  Session session;
};

namespace {

GridPlan session_plan(double module_offset_mm, double spacing_mm) {
  if (!std::isfinite(module_offset_mm)) {
    throw InputError("probe", "the module offset must be finite");
  }
  if (!positive(spacing_mm)) {
    throw InputError("grid plan", "spacing must be a positive number of mm");
  }
  GridPlan plan;
  plan.rows = 1;
  plan.cols = 0;
  plan.spacing = spacing_mm;
  plan.module_offset = module_offset_mm;
  return plan;
}

}  // namespace

ProbingSession::ProbingSession(const geom::Mesh& mesh, double module_offset_mm,
                               const ProbingSimulationOptions& options, double spacing_mm) {
  options.module.validate();
  options.motion.validate();
  options.barometer.validate();
  if (mesh.empty()) throw InputError("mesh", "the mesh has no triangles");
  impl_ = std::make_unique<Impl>(mesh, session_plan(module_offset_mm, spacing_mm), options);
}

ProbingSession::~ProbingSession() = default;
ProbingSession::ProbingSession(ProbingSession&&) noexcept = default;
ProbingSession& ProbingSession::operator=(ProbingSession&&) noexcept = default;

const ApproachTruth& ProbingSession::probe(const Eigen::Vector2d& xy) {
  if (!xy.allFinite()) throw InputError("probe", "the approach point must be finite");
  GridPlan& plan = impl_->session.result().plan;
  GridPoint point;
  point.row = 0;
  point.col = plan.cols;
  point.xy = xy;
  impl_->session.check_point(point);
  plan.points.push_back(point);
  plan.cols += 1;
  return impl_->session.visit(point);
}

void ProbingSession::follow(const std::vector<Eigen::Vector4d>& points,
                            const std::vector<double>& times_s) {
  if (points.empty()) throw InputError("servo move", "no points");
  if (points.size() != times_s.size()) {
    throw InputError("servo move", "points and times differ in number");
  }
  double previous = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].allFinite()) throw InputError("servo move", "a joint position is not finite");
    if (!(std::isfinite(times_s[k]) && times_s[k] > previous)) {
      throw InputError("servo move", "times must be positive and increasing");
    }
    previous = times_s[k];
  }
  impl_->session.follow(points, times_s);
}

const ProbingSimulation& ProbingSession::simulation() const { return impl_->session.result(); }

double ProbingSession::hover_z() const { return impl_->session.hover_z(); }
double ProbingSession::lowest_z() const { return impl_->session.lowest_z(); }

void ProbingMotionOptions::validate() const {
  require(positive(rate_hz), "rate_hz must be a positive number");
  require(std::isfinite(hover_duration_s) && hover_duration_s >= 0.0,
          "hover_duration_s must be >= 0");
  require(positive(hover_clearance_mm), "hover_clearance_mm must be a positive number");
  require(positive(transit_speed_mm_per_s) && positive(descent_speed_mm_per_s) &&
              positive(retreat_speed_mm_per_s),
          "speeds must be positive numbers");
  require(positive(contact_threshold_counts), "contact_threshold_counts must be positive");
  require(std::isfinite(stop_latency_s) && stop_latency_s >= 0.0, "stop_latency_s must be >= 0");
  require(positive(hold_s), "hold_s must be a positive number");
  require(positive(max_depth_below_mm), "max_depth_below_mm must be a positive number");
  require(std::isfinite(pitch_rad), "pitch_rad must be finite");
  require(std::isfinite(case_stall_force_N) && case_stall_force_N >= 0.0,
          "case_stall_force_N must be >= 0");
}

ProbingSimulationOptions ProbingSimulationOptions::noiseless() {
  ProbingSimulationOptions o;
  o.marg = MargOptions::ideal();
  o.barometer.enabled = false;
  o.quantise_joints = false;
  return o;
}

Eigen::Matrix3d module_axes(const ToolPose& tool) {
  Eigen::Matrix3d axes;
  axes.col(0) = tool.rotation.col(2);
  axes.col(1) = tool.rotation.col(1);
  axes.col(2) = -tool.rotation.col(0);
  return axes;
}

geom::Mesh place_on_table(const geom::Mesh& mesh, const SurfacePlacement& placement) {
  if (mesh.empty()) throw InputError("mesh", "the mesh has no triangles");
  if (!placement.centre_xy_mm.allFinite() || !std::isfinite(placement.table_z_mm)) {
    throw InputError("mesh", "the placement must be finite");
  }
  const geom::BoundingBox box = geom::bounding_box(mesh);
  const Eigen::Vector3d shift(placement.centre_xy_mm.x() - 0.5 * (box.min.x() + box.max.x()),
                              placement.centre_xy_mm.y() - 0.5 * (box.min.y() + box.max.y()),
                              placement.table_z_mm - box.min.z());
  geom::Mesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v += shift;
  return out;
}

GridPlan centred_grid_plan(const geom::Mesh& mesh, double spacing_mm, int rows, int cols) {
  if (!(std::isfinite(spacing_mm) && spacing_mm > 0.0)) {
    throw InputError("grid plan", "spacing must be a positive number of mm");
  }
  if (mesh.empty()) throw InputError("grid plan", "the mesh has no triangles");
  const geom::BoundingBox box = geom::bounding_box(mesh);
  const Eigen::Vector3d size = box.max - box.min;
  // A hair of slack so that 80 / 20 gives 5 points despite rounding in the mesh.
  if (cols <= 0) cols = static_cast<int>(std::floor(size.x() / spacing_mm + 1e-9)) + 1;
  if (rows <= 0) rows = static_cast<int>(std::floor(size.y() / spacing_mm + 1e-9)) + 1;
  if (rows < 2 || cols < 2) {
    throw InputError("grid plan", "fewer than 2 points fit along a side at " +
                                      std::to_string(spacing_mm) + " mm spacing");
  }
  const Eigen::Vector2d origin(box.min.x() + 0.5 * (size.x() - (cols - 1) * spacing_mm),
                               box.min.y() + 0.5 * (size.y() - (rows - 1) * spacing_mm));
  GridPlan plan = GridPlan::regular(rows, cols, origin, Eigen::Vector2d(0.0, spacing_mm),
                                    Eigen::Vector2d(spacing_mm, 0.0));
  plan.spacing = spacing_mm;
  return plan;
}

MargOptions probing_marg_options(const ProbingSimulationOptions& options) {
  MargOptions m = options.marg;
  m.rate_hz = options.motion.rate_hz;
  return m;
}

ProbingSimulation simulate_probing(const geom::Mesh& mesh, const GridPlan& plan,
                                   const ProbingSimulationOptions& options) {
  options.module.validate();
  options.motion.validate();
  options.barometer.validate();
  if (plan.points.empty()) throw InputError("grid plan", "the plan has no points");
  Session session(mesh, plan, options);
  return session.run();
}

}  // namespace tactile::sense
