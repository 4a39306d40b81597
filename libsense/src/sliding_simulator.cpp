#include "tactile/sense/sliding_simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::sense {
namespace {

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

// The surface in the base frame: height field plus the placement offset, and the base
// shape without its texture (the texture alone drives the stick-slip excitation).
class PlacedSurface {
 public:
  PlacedSurface(const std::string& name, const Eigen::Vector2d& centre)
      : field_(geom::reference_height_field(name)) {
    offset_ = centre - Eigen::Vector2d(field_->width() / 2.0, field_->depth() / 2.0);
    // Surfaces "3a".."3d" share the base shape "3"; a plain surface is its own base.
    const std::string base = name.size() == 2 && name[0] == '3' ? "3" : name;
    base_ = geom::reference_height_field(base);
  }
  bool inside(const Eigen::Vector2d& xy_base) const {
    const Eigen::Vector2d p = xy_base - offset_;
    return p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= field_->width() && p.y() <= field_->depth();
  }
  bool inside_field(const Eigen::Vector2d& p) const { return inside(p + offset_); }
  double height(const Eigen::Vector2d& xy) const { return field_->height(xy.x(), xy.y()); }
  // The smooth shape without its texture, as a plan or a reconstruction sees it.
  Eigen::Vector3d base_point(const Eigen::Vector2d& field_xy) const {
    return Eigen::Vector3d(field_xy.x() + offset_.x(), field_xy.y() + offset_.y(),
                           base_->height(field_xy.x(), field_xy.y()));
  }
  Eigen::Vector3d base_normal(const Eigen::Vector2d& field_xy) const {
    return base_->normal(field_xy.x(), field_xy.y());
  }
  // Texture only, at a base-frame point: f - f_base (0..amplitude).
  double texture(const Eigen::Vector2d& xy_base) const {
    const Eigen::Vector2d p = xy_base - offset_;
    return field_->height(p.x(), p.y()) - base_->height(p.x(), p.y());
  }
  Eigen::Vector2d texture_gradient(const Eigen::Vector2d& xy_base) const {
    const Eigen::Vector2d p = xy_base - offset_;
    return field_->gradient(p.x(), p.y()) - base_->gradient(p.x(), p.y());
  }
  // Where the ray p - s z (s >= 0 towards the surface) meets z = f: s by Newton from the
  // vertical estimate; +inf outside the footprint.
  double ray_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& z) const {
    double s = (p.z() - field_height_base(p.head<2>())) / std::max(z.z(), 1e-3);
    for (int it = 0; it < 4; ++it) {
      const Eigen::Vector3d q = p - s * z;
      const Eigen::Vector2d local = q.head<2>() - offset_;
      const double g = q.z() - field_->height(local.x(), local.y());
      const double dg = -z.z() + field_->gradient(local.x(), local.y()).dot(z.head<2>());
      if (std::abs(dg) < 1e-9) break;
      s -= g / dg;
    }
    const Eigen::Vector3d q = p - s * z;
    return inside(q.head<2>()) ? s : std::numeric_limits<double>::infinity();
  }

 private:
  double field_height_base(const Eigen::Vector2d& xy_base) const {
    const Eigen::Vector2d p = xy_base - offset_;
    return field_->height(p.x(), p.y());
  }
  std::unique_ptr<geom::HeightField> field_;
  std::unique_ptr<geom::HeightField> base_;
  Eigen::Vector2d offset_;
};

// The heights of the surface under the footprint (the analytic counterpart of
// cast_footprint: the ray meets the height field itself, not its mesh).
FootprintProfile field_footprint(const PlacedSurface& surface, const ModulePose& pose,
                                 const std::vector<FootprintSample>& samples) {
  FootprintProfile profile;
  profile.samples = samples;
  profile.height.resize(samples.size());
  const Eigen::Vector3d z = pose.axes.col(2);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d p =
        pose.centre + pose.axes.col(0) * samples[i].uv.x() + pose.axes.col(1) * samples[i].uv.y();
    const double s = surface.ray_distance(p, z);
    profile.height[i] = std::isfinite(s) ? -s : -std::numeric_limits<double>::infinity();
  }
  return profile;
}

// Tool pitch that points the tool axis along -n within the arm's plane (the 4-DoF arm
// cannot roll): pitch = atan2(n_z, -n . heading).
double pitch_for_normal(const Eigen::Vector3d& target, const Eigen::Vector3d& n) {
  Eigen::Vector2d heading = target.head<2>();
  heading = heading.norm() > 1e-9 ? heading.normalized() : Eigen::Vector2d::UnitX();
  return std::atan2(n.z(), -n.head<2>().dot(heading));
}

// Path parameter s(t) in [0, 1] over a slide of `duration` with smooth ramps: constant
// speed in the middle, velocity ramping linearly-smoothly at both ends.
double path_parameter(double t, double duration, double ramp) {
  if (duration <= 0.0) return 1.0;
  ramp = std::min(ramp, duration / 2.0);
  // Integral of a trapezoid velocity profile with smoothstep ramps, normalised.
  const double v = 1.0 / (duration - ramp);  // plateau speed so that the area is 1
  if (t <= 0.0) return 0.0;
  if (t >= duration) return 1.0;
  auto ramp_area = [&](double x) {  // integral of smoothstep(u / ramp) du from 0 to x
    const double u = std::clamp(x / ramp, 0.0, 1.0);
    return ramp * (u * u * u - 0.5 * u * u * u * u);
  };
  if (t < ramp) return v * ramp_area(t);
  if (t > duration - ramp) return 1.0 - v * ramp_area(duration - t);
  return v * (ramp_area(ramp) + (t - ramp));
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

// The face on the body's shear spring: m y'' + c y' + k y = F with k = m w0^2 and
// c = 2 zeta m w0 (semi-implicit Euler, 8 substeps per frame, F held over the frame: a
// release between two frames is a step). Returns the face's acceleration (m/s^2) at the
// end of the frame; velocity() is its tangential speed (m/s).
class FaceResonator {
 public:
  FaceResonator(const StickSlipOptions& o, double dt)
      : w_(2.0 * M_PI * o.resonance_hz), zeta_(o.damping_ratio), m_(o.moving_mass_kg), dt_(dt) {}
  double step(double force_N) {
    const int sub = 8;
    const double h = dt_ / sub;
    double acc = 0.0;
    for (int k = 0; k < sub; ++k) {
      acc = force_N / m_ - w_ * w_ * y_ - 2.0 * zeta_ * w_ * v_;
      v_ += h * acc;
      y_ += h * v_;
    }
    return force_N / m_ - w_ * w_ * y_ - 2.0 * zeta_ * w_ * v_;
  }
  double velocity() const { return v_; }

 private:
  double w_, zeta_, m_, dt_;
  double y_ = 0.0, v_ = 0.0;
};

// The face dragged along the path by the arm's servos against Coulomb friction
// (ArmDragOptions): position y along the path (mm), speed u (mm/s). step(X0, X1, N)
// advances one frame while the commanded arc length moves from X0 to X1 (mm) under the
// normal force N; returns y.
class ArmDrag {
 public:
  ArmDrag(const ArmDragOptions& o, double dt) : o_(o), dt_(dt) {}
  double step(double x0, double x1, double normal_N) {
    const int sub = o_.substeps;
    const double h = dt_ / sub;
    const double stick_limit = o_.static_friction * normal_N;
    const double kinetic = o_.kinetic_friction * normal_N;
    for (int k = 1; k <= sub; ++k) {
      const double x = x0 + (x1 - x0) * k / sub;
      const double spring = o_.stiffness_N_per_mm * (x - y_);  // N
      if (stuck_) {
        if (std::abs(spring) <= stick_limit) continue;
        stuck_ = false;
      }
      const double direction = u_ != 0.0 ? (u_ > 0.0 ? 1.0 : -1.0) : (spring > 0.0 ? 1.0 : -1.0);
      const double net = spring - o_.damping_Ns_per_mm * u_ - kinetic * direction;  // N
      const double u_next = u_ + h * 1000.0 * net / o_.moving_mass_kg;              // N/kg = m/s^2
      if (u_next * direction <= 0.0 && std::abs(spring) <= stick_limit && normal_N > 0.0) {
        stuck_ = true;  // the speed passed zero where friction can hold the face
        u_ = 0.0;
        continue;
      }
      u_ = u_next;
      y_ += h * u_;
    }
    return y_;
  }
  bool stuck() const { return stuck_; }

 private:
  ArmDragOptions o_;
  double dt_;
  double y_ = 0.0, u_ = 0.0;
  bool stuck_ = true;
};

// The leading edge's grip on the texture (doc/simulators.md "Sliding"): while the interlock
// force rises the skin sticks and carries it (measured from the valley it started from);
// once it has fallen release_fraction of that rise below its peak the skin snaps free and
// carries nothing until the interlock rises again.
class StickSlipSkin {
 public:
  explicit StickSlipSkin(double release_fraction) : release_(release_fraction) {}
  // Force carried to the face (N, >= 0); released_N() is what this step let go (0: none).
  double step(double interlock_N) {
    released_ = 0.0;
    if (!initialised_) {
      initialised_ = true;
      base_ = peak_ = interlock_N;
    }
    if (stuck_ && interlock_N <= base_) {
      base_ = peak_ = interlock_N;  // still in the valley: nothing carried yet
    } else if (stuck_) {
      peak_ = std::max(peak_, interlock_N);
      if (peak_ > base_ && interlock_N < peak_ - release_ * (peak_ - base_)) {
        stuck_ = false;
        released_ = interlock_N - base_;
        base_ = interlock_N;
      }
    } else if (interlock_N > base_) {
      stuck_ = true;
      peak_ = interlock_N;
    } else {
      base_ = interlock_N;  // sliding down the far flank: the next rise starts here
    }
    return stuck_ ? interlock_N - base_ : 0.0;
  }
  double released_N() const { return released_; }

 private:
  double release_;
  bool initialised_ = false, stuck_ = true;
  double base_ = 0.0, peak_ = 0.0, released_ = 0.0;
};

// Points of the rim's leading arc in the plate's own frame for sliding along +u: angles
// within +-half_angle of the sliding direction (rotated per frame by the caller).
std::vector<Eigen::Vector2d> leading_arc(const StickSlipOptions& o) {
  std::vector<Eigen::Vector2d> out;
  const double half = o.leading_arc_half_angle_deg * M_PI / 180.0;
  for (int j = 0; j < o.leading_arc_samples; ++j) {
    const double a =
        o.leading_arc_samples == 1 ? 0.0 : -half + 2.0 * half * j / (o.leading_arc_samples - 1);
    out.emplace_back(std::cos(a), std::sin(a));
  }
  return out;
}

// Mean uphill texture slope along the sliding direction over the leading arc of the rim
// (radius R) of the unloaded face at `pose`; 0 when the direction has no component in the
// face's plane. A normal load on a facet of slope s pushes back along the slide s times as
// hard, so f_e N times this is the interlock force.
double leading_arc_slope(const PlacedSurface& surface, const ModulePose& pose,
                         const Eigen::Vector3d& dir, const std::vector<Eigen::Vector2d>& arc,
                         double radius_mm) {
  const Eigen::Vector2d e(dir.dot(pose.axes.col(0)), dir.dot(pose.axes.col(1)));
  if (e.norm() < 1e-6) return 0.0;
  const Eigen::Vector2d u = e.normalized();
  const Eigen::Vector2d w(-u.y(), u.x());
  double slope = 0.0;
  for (const Eigen::Vector2d& c : arc) {
    const Eigen::Vector2d uv = radius_mm * (c.x() * u + c.y() * w);
    const Eigen::Vector3d p = pose.centre + pose.axes.col(0) * uv.x() + pose.axes.col(1) * uv.y();
    slope += surface.texture_gradient(p.head<2>()).dot(dir.head<2>());
  }
  return slope / static_cast<double>(arc.size());
}

// A bias-free reading plus the device's biases, rounded to the LSBs when the options say so.
MargReading with_device_biases(MargReading r, const MargBiases& b, const MargOptions& o) {
  r.acc += b.acc_mps2;
  r.gyro += b.gyro_radps;
  r.mag = b.soft_iron * r.mag + b.hard_iron_uT;
  if (o.quantise) {
    auto round_to = [](const Eigen::Vector3d& v, double lsb) -> Eigen::Vector3d {
      return lsb > 0.0 ? Eigen::Vector3d((v / lsb).array().round() * lsb) : v;
    };
    r.acc = round_to(r.acc, o.acc.lsb_mps2);
    r.gyro = round_to(r.gyro, o.gyro.lsb_radps);
    r.mag = round_to(r.mag, o.mag.lsb_uT);
  }
  return r;
}

// Commanded waypoints from (x, y) on the surface: the unloaded face centre, below the true
// or reconstructed smooth shape by the indentation of the target level (the idealised
// adjustment and the modelled reconstruction of PressureAdjustmentOptions).
std::vector<Eigen::Vector4d> place_waypoints(const PlacedSurface& surface,
                                             const OpenManipulatorX& arm,
                                             const SlidingTrajectory& trajectory,
                                             const SlidingSimulationOptions& options,
                                             std::mt19937_64& rng,
                                             std::normal_distribution<double>& normal01) {
  const PressureAdjustmentOptions& adj = options.adjustment;
  std::mt19937_64 recon_rng(options.reconstruction_seed * 0xD1B54A32D192ED03ULL + 3);
  if (adj.on && !(std::isfinite(adj.target_min_counts) && std::isfinite(adj.target_max_counts) &&
                  adj.target_min_counts >= 0.0 && adj.target_max_counts >= adj.target_min_counts))
    throw InputError("sliding",
                     "an adjusted placement needs target levels 0 <= min <= max (counts)");
  std::uniform_real_distribution<double> level(adj.on ? adj.target_min_counts : 0.0,
                                               adj.on ? adj.target_max_counts : 1.0);
  const std::vector<FootprintSample> disk =
      disk_footprint(options.module.radius_mm, options.module.rings);
  std::vector<Eigen::Vector4d> q_way;
  for (const Eigen::Vector2d& w : trajectory.waypoints_xy) {
    if (!surface.inside_field(w))
      throw InputError("sliding", "a waypoint of '" + trajectory.name + "' is off the surface");
    const Eigen::Vector3d p = surface.base_point(w);
    const Eigen::Vector3d n = surface.base_normal(w);
    const double recon_error = adj.reconstruction_error_std_mm * normal01(recon_rng);
    double depth = 0.0;
    if (adj.on) {
      depth = indentation_for_counts(level(rng), options.module);
    } else {
      depth = indentation_for_counts(adj.nominal_counts, options.module) - recon_error;
    }
    depth += adj.repeatability_std_mm * normal01(rng);
    // The face first touches the texture's crests, `first` mm behind the smooth shape (the
    // highest surface sample under the footprint of the module placed on the smooth shape).
    const double pitch = pitch_for_normal(p, n);
    const ToolPose at_base = arm.forward(arm.inverse(p, pitch).joints);
    const ModulePose on_base{at_base.position, module_axes(at_base)};
    const double first = field_footprint(surface, on_base, disk).max_height();
    Eigen::Vector3d target = p - on_base.axes.col(2) * (depth - first);
    if (adj.on) {
      // The policy closes the loop on the barometer: two corrections of the advance by the
      // indentation error at the waypoint.
      for (int it = 0; it < 2; ++it) {
        const ToolPose tool = arm.forward(arm.inverse(target, pitch).joints);
        const ModulePose at{tool.position, module_axes(tool)};
        const DiskSettling st = settle_disk(field_footprint(surface, at, disk), options.module);
        target -= at.axes.col(2) * (depth - (st.touching ? st.indentation_mm : 0.0));
      }
    }
    q_way.push_back(arm.inverse(target, pitch).joints);
  }
  return q_way;
}

// Commanded waypoints from given joint poses: each moved along its tool axis by the arm's
// repeatability (one draw per waypoint and execution), at the pose's own pitch.
std::vector<Eigen::Vector4d> repeat_poses(const PlacedSurface& surface, const OpenManipulatorX& arm,
                                          const SlidingTrajectory& trajectory,
                                          const PressureAdjustmentOptions& adj,
                                          std::mt19937_64& rng,
                                          std::normal_distribution<double>& normal01) {
  std::vector<Eigen::Vector4d> q_way;
  for (const Eigen::Vector4d& pose : trajectory.joint_waypoints) {
    if (!pose.allFinite())
      throw InputError("sliding", "a joint pose of '" + trajectory.name + "' is not finite");
    const ToolPose tool = arm.forward(pose);
    if (!surface.inside(tool.position.head<2>()))
      throw InputError("sliding", "a waypoint of '" + trajectory.name + "' is off the surface");
    const Eigen::Vector3d target =
        tool.position + module_axes(tool).col(2) * (adj.repeatability_std_mm * normal01(rng));
    q_way.push_back(arm.inverse(target, tool.pitch).joints);
  }
  return q_way;
}

}  // namespace

void SlidingMotionOptions::validate() const {
  auto require = [](bool ok, const char* reason) {
    if (!ok) throw InputError("sliding motion", reason);
  };
  require(positive(rate_hz), "rate must be positive");
  require(positive(slide_speed_mm_per_s), "slide speed must be positive");
  require(std::isfinite(still_before_s) && still_before_s >= 0.0 && std::isfinite(still_after_s) &&
              still_after_s >= 0.0 && std::isfinite(ramp_s) && ramp_s >= 0.0,
          "durations must be finite and non-negative");
  require(std::isfinite(jitter_std_ticks) && jitter_std_ticks >= 0.0,
          "jitter must be finite and non-negative");
  require(positive(jitter_time_constant_s), "jitter time constant must be positive");
}

void StickSlipOptions::validate() const {
  auto require = [](bool ok, const char* reason) {
    if (!ok) throw InputError("stick-slip", reason);
  };
  require(positive(moving_mass_kg) && positive(resonance_hz) && positive(rocking_lever_mm),
          "mass, resonance and lever must be positive");
  require(positive(leading_arc_half_angle_deg) && leading_arc_half_angle_deg <= 90.0,
          "leading arc half angle must lie in (0, 90] degrees");
  require(leading_arc_samples >= 1, "leading arc needs at least one sample");
  require(std::isfinite(damping_ratio) && damping_ratio >= 0.0 && damping_ratio <= 2.0,
          "damping ratio must lie in [0, 2]");
  require(
      std::isfinite(edge_load_fraction) && edge_load_fraction >= 0.0 && edge_load_fraction <= 1.0,
      "edge load fraction must lie in [0, 1]");
  require(positive(release_fraction) && release_fraction < 1.0,
          "release fraction must lie in (0, 1)");
}

void ArmDragOptions::validate() const {
  auto require = [](bool ok, const char* reason) {
    if (!ok) throw InputError("arm drag", reason);
  };
  require(std::isfinite(static_friction) && std::isfinite(kinetic_friction) &&
              kinetic_friction >= 0.0 && static_friction >= kinetic_friction,
          "friction coefficients must be finite with 0 <= mu_k <= mu_s");
  require(positive(stiffness_N_per_mm) && positive(moving_mass_kg),
          "stiffness and mass must be positive");
  require(std::isfinite(damping_Ns_per_mm) && damping_Ns_per_mm >= 0.0,
          "damping must be finite and non-negative");
  require(substeps >= 1, "needs at least one substep");
}

CompliantModuleOptions SlidingSimulationOptions::dense_footprint() {
  CompliantModuleOptions m;
  m.rings = 10;
  return m;
}

MargOptions SlidingSimulationOptions::marg_at_120_hz() {
  MargOptions m;
  m.rate_hz = 120.0;
  return m;
}

std::vector<SlidingTrajectory> thesis_trajectories(int count, int waypoints, double spacing_mm) {
  if (count < 1) throw InputError("trajectories", "need at least one trajectory");
  if (waypoints < 2) throw InputError("trajectories", "need at least two waypoints");
  if (!(spacing_mm > 0.0 && spacing_mm <= 30.0))
    throw InputError("trajectories", "waypoint spacing must lie in (0, 30] mm");
  const double length = spacing_mm * (waypoints - 1);
  const double usable = 160.0 - 30.0 - length - 10.0;  // x from 30 to 150 - length
  if (usable < 0.0) throw InputError("trajectories", "trajectory longer than the surface");
  std::vector<SlidingTrajectory> out;
  for (int k = 0; k < count; ++k) {
    SlidingTrajectory t;
    t.name = "t" + std::to_string(k + 1);
    const double x0 = 30.0 + std::fmod(35.0 * k, usable + 1e-9);
    const double y = 25.0 + (k % 3 - 1) * 10.0;
    for (int w = 0; w < waypoints; ++w) t.waypoints_xy.emplace_back(x0 + w * spacing_mm, y);
    out.push_back(t);
  }
  return out;
}

SlidingSimulation simulate_sliding(const std::string& surface_name,
                                   const SlidingTrajectory& trajectory,
                                   const SlidingSimulationOptions& options) {
  if (!geom::is_height_field_surface(surface_name))
    throw InputError("sliding", "surface '" + surface_name + "' is not a height field");
  options.module.validate();
  options.marg.validate();
  options.barometer.validate();
  options.motion.validate();
  const PlacedSurface surface(surface_name, options.centre_xy_mm);
  const OpenManipulatorX arm(options.arm);
  const SlidingMotionOptions& m = options.motion;
  const PressureAdjustmentOptions& adj = options.adjustment;

  std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ULL + 17);
  std::normal_distribution<double> normal01(0.0, 1.0);
  const std::vector<FootprintSample> disk =
      disk_footprint(options.module.radius_mm, options.module.rings);
  const bool given_poses = !trajectory.joint_waypoints.empty();
  if (given_poses ? trajectory.joint_waypoints.size() < 2 : trajectory.waypoints_xy.size() < 2)
    throw InputError("sliding", "trajectory '" + trajectory.name + "' needs two waypoints");
  const std::vector<Eigen::Vector4d> q_way =
      given_poses ? repeat_poses(surface, arm, trajectory, adj, rng, normal01)
                  : place_waypoints(surface, arm, trajectory, options, rng, normal01);
  // Joint-space path length measured by the Cartesian chords between the waypoints: on the
  // smooth shape for (x, y) waypoints, between the commanded face centres for poses.
  double length = 0.0;
  for (std::size_t k = 1; k < q_way.size(); ++k) {
    length += given_poses
                  ? (arm.forward(q_way[k]).position - arm.forward(q_way[k - 1]).position).norm()
                  : (surface.base_point(trajectory.waypoints_xy[k]) -
                     surface.base_point(trajectory.waypoints_xy[k - 1]))
                        .norm();
  }
  const double slide_s = length / m.slide_speed_mm_per_s + m.ramp_s;
  const double total_s = m.still_before_s + slide_s + m.still_after_s;
  const double dt = 1.0 / m.rate_hz;
  const int frames = static_cast<int>(std::floor(total_s / dt)) + 1;
  const int segments = static_cast<int>(q_way.size()) - 1;

  auto commanded = [&](double t) -> Eigen::Vector4d {
    const double s = path_parameter(t - m.still_before_s, slide_s, m.ramp_s) * segments;
    const int k = std::min(static_cast<int>(std::floor(s)), segments - 1);
    const double a = s - k;
    return (1.0 - a) * q_way[static_cast<std::size_t>(k)] +
           a * q_way[static_cast<std::size_t>(k) + 1];
  };

  // Servo jitter: a first-order Gauss-Markov offset per joint, in radians, low-passed once
  // more with the same time constant (the arm's inertia: the joint cannot follow a
  // white-noise velocity, and the second difference of an unfiltered Gauss-Markov offset
  // would put about 0.5 m/s^2 of spurious acceleration on the accelerometer).
  const double tick = 2.0 * M_PI / kOmxEncoderTicksPerRevolution;
  const double phi = std::exp(-dt / m.jitter_time_constant_s);
  const double jitter_innovation = m.jitter_std_ticks * tick * std::sqrt(1.0 - phi * phi);
  Eigen::Vector4d jitter = Eigen::Vector4d::Zero();
  for (int j = 0; j < 4; ++j) jitter[j] = m.jitter_std_ticks * tick * normal01(rng);
  Eigen::Vector4d smooth_jitter = jitter;

  // Noise per execution, biases per device: the execution's sensor reads without biases and
  // rounding, the device's biases are added and the sum rounded (marg_model.cpp's order).
  MargOptions noise_only = options.marg;
  noise_only.bias = false;
  noise_only.quantise = false;
  MargSimulator marg(noise_only, options.seed * 2 + 1);
  const MargBiases device = options.marg.bias
                                ? MargSimulator(options.marg, options.device_seed * 2 + 7).biases()
                                : MargBiases{};
  BarometerSimulator baro(options.barometer, options.seed * 2 + 2);
  const StickSlipOptions& ss = options.stick_slip;
  ss.validate();
  FaceResonator face_mode(ss, dt);
  StickSlipSkin skin(ss.release_fraction);
  const std::vector<Eigen::Vector2d> arc = leading_arc(ss);

  // Pass 1: poses and settling of every frame (the MARG needs neighbours for derivatives).
  std::vector<Eigen::Vector4d> q(static_cast<std::size_t>(frames));
  std::vector<Eigen::Matrix3d> orientation(q.size());
  std::vector<Eigen::Vector3d> face(q.size());  // the settled plate centre, base frame
  std::vector<DiskSettling> settle(q.size());
  std::vector<Eigen::Vector3d> slide_dir(q.size(), Eigen::Vector3d::UnitX());
  std::vector<ModulePose> poses(q.size());
  for (int i = 0; i < frames; ++i) {
    const double t = i * dt;
    for (int j = 0; j < 4; ++j) jitter[j] = phi * jitter[j] + jitter_innovation * normal01(rng);
    smooth_jitter = phi * smooth_jitter + (1.0 - phi) * jitter;
    q[static_cast<std::size_t>(i)] = commanded(t) + smooth_jitter;
    const ToolPose tool = arm.forward(q[static_cast<std::size_t>(i)]);
    ModulePose pose;
    pose.centre = tool.position;
    pose.axes = module_axes(tool);
    poses[static_cast<std::size_t>(i)] = pose;
    const DiskSettling s = settle_disk(field_footprint(surface, pose, disk), options.module);
    settle[static_cast<std::size_t>(i)] = s;
    orientation[static_cast<std::size_t>(i)] = pose.axes * s.tilt;
    face[static_cast<std::size_t>(i)] =
        pose.centre - pose.axes.col(2) * (s.touching ? s.indentation_mm : 0.0);
  }
  // Sliding direction from the commanded path (noise-free), in the base frame.
  for (int i = 0; i < frames; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d a = arm.forward(commanded(t)).position;
    const Eigen::Vector3d b = arm.forward(commanded(t + dt)).position;
    if ((b - a).norm() > 1e-9)
      slide_dir[static_cast<std::size_t>(i)] = (b - a).normalized();
    else if (i > 0)
      slide_dir[static_cast<std::size_t>(i)] = slide_dir[static_cast<std::size_t>(i) - 1];
  }

  // Arm drag (ArmDragOptions): the face's lag behind the commanded path under the normal
  // force of its settling; the lag moves the face (its acceleration reaches the MARG) and
  // where the leading arc reads the texture. The settling stays that of the commanded pose
  // (the lag is along the smooth base shape, a few mm).
  std::vector<double> lag(q.size(), 0.0);
  std::vector<bool> stuck(q.size(), false);
  if (options.arm_drag.on) {
    options.arm_drag.validate();
    ArmDrag drag(options.arm_drag, dt);
    double arc_length = 0.0, last_d = 0.0;
    Eigen::Vector3d last = arm.forward(commanded(0.0)).position;
    for (int i = 0; i < frames; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const Eigen::Vector3d now = arm.forward(commanded(i * dt)).position;
      const double x0 = arc_length;
      arc_length += (now - last).norm();
      last = now;
      const double d = settle[k].touching ? settle[k].indentation_mm : 0.0;
      const double normal = contact_force_N(d, i == 0 ? 0.0 : (d - last_d) / dt, options.module);
      last_d = d;
      lag[k] = arc_length - drag.step(x0, arc_length, normal);
      stuck[k] = drag.stuck() && arc_length > x0;  // held while the path moves
      face[k] -= slide_dir[k] * lag[k];
      poses[k].centre -= slide_dir[k] * lag[k];
    }
  }

  SlidingSimulation out;
  out.recording.channels.mag = true;
  out.recording.channels.baro = true;
  out.recording.channels.joints = true;
  double previous_d = 0.0;
  for (int i = 0; i < frames; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double t = i * dt;
    const DiskSettling& s = settle[k];
    const double d = s.touching ? s.indentation_mm : 0.0;
    const double rate = i == 0 ? 0.0 : (d - previous_d) / dt;
    previous_d = d;
    const double counts = barometer_response_counts(d, options.module);
    const double force = contact_force_N(d, rate, options.module);

    const bool moving_now = i > 0 && (q[k] - q[k - 1]).norm() > 0.0 && t > m.still_before_s &&
                            t < m.still_before_s + slide_s;
    // Stick-slip: the interlock on the leading arc, carried by the skin until it slips.
    const double interlock = s.touching ? ss.edge_load_fraction * force *
                                              leading_arc_slope(surface, poses[k], slide_dir[k],
                                                                arc, options.module.radius_mm)
                                        : 0.0;
    const double carried = skin.step(interlock);
    const double tangential = face_mode.step(carried);
    out.vibration_mps2.push_back(tangential);
    out.interlock_N.push_back(interlock);
    out.slip_N.push_back(skin.released_N());

    // Rigid-body motion of the settled face: second differences of its centre (mm -> m),
    // rotation between neighbouring orientations.
    const std::size_t lo = k == 0 ? 0 : k - 1;
    const std::size_t hi = std::min<std::size_t>(k + 1, q.size() - 1);
    Eigen::Vector3d lin = Eigen::Vector3d::Zero();
    if (hi > lo && hi - lo == 2) lin = (face[hi] - 2.0 * face[k] + face[lo]) * 1e-3 / (dt * dt);
    Eigen::Vector3d omega_base = Eigen::Vector3d::Zero();
    if (hi > lo)
      omega_base = rotation_vector(orientation[hi] * orientation[lo].transpose()) /
                   (dt * static_cast<double>(hi - lo));
    // Stick-slip: the face's tangential acceleration along the sliding direction, and its
    // rocking about normal x sliding with the rate (tangential speed) / lever.
    const Eigen::Vector3d& dir = slide_dir[k];
    const Eigen::Vector3d nrm = orientation[k].col(2);
    const Eigen::Vector3d rock_axis = nrm.cross(dir);
    lin += dir * tangential;
    omega_base += rock_axis * (face_mode.velocity() / (ss.rocking_lever_mm * 1e-3));

    MargMotion motion;
    motion.sensor_to_base = orientation[k];
    motion.angular_velocity_sensor = orientation[k].transpose() * omega_base;
    motion.linear_acceleration_base = lin;
    motion.moving = moving_now;
    const MargReading r = with_device_biases(marg.read(motion), device, options.marg);

    SensorFrame f;
    f.t = t;
    f.acc = r.acc;
    f.gyro = r.gyro;
    f.mag = r.mag;
    f.baro = baro.read(counts, t);
    f.joints = options.quantise_joints ? quantise_to_encoder(q[k]) : q[k];
    out.recording.frames.push_back(f);
    out.true_counts.push_back(counts);
    out.touching.push_back(s.touching);
    out.lag_mm.push_back(lag[k]);
    out.stuck.push_back(stuck[k]);
  }
  return out;
}

}  // namespace tactile::sense
