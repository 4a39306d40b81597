#pragma once
// Simulated sliding over the textured surfaces 3a-3d (thesis Sections 4.3.1-4.3.2, 5.4,
// Figure 4.22): the OpenMANIPULATOR-X moves the 20 mm compliant module along a joint-space
// trajectory through waypoints about 1 cm apart on the surface, and the 9-DoF MARG and the
// barometer record at 120 Hz. The contact is the shared model of compliant_module.hpp
// (settle_disk on the texture under the footprint), the sensors those of marg_model.hpp and
// barometer_model.hpp, the arm omx_kinematics.hpp. Modelling choices and their sources:
// doc/simulators.md, "Sliding".
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tactile/sense/barometer_model.hpp"
#include "tactile/sense/compliant_module.hpp"
#include "tactile/sense/marg_model.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/sensor_frame.hpp"

namespace tactile::sense {

// A trajectory, visited in order, given one of two ways:
// * waypoints (x, y) in the surface's own height-field coordinates (mm, the footprint
//   [0, 160] x [0, 50] of surface 3): the simulator places each along the normal as
//   PressureAdjustmentOptions says (an idealised adjustment, or a modelled reconstruction
//   error);
// * joint poses pose_i = [j1, j2, j3, j4] (rad; thesis Eqs 4.23-4.24), e.g. librl's planned
//   waypoints on a reconstruction (unadjusted) or its adjusted ones: commanded as they are,
//   with the arm's repeatability along the tool axis added per execution. When
//   `joint_waypoints` is not empty it is used and `waypoints_xy` is ignored.
struct SlidingTrajectory {
  std::string name;  // e.g. "t1"
  std::vector<Eigen::Vector2d> waypoints_xy;
  std::vector<Eigen::Vector4d> joint_waypoints;
};

// The thesis protocol's trajectories (Section 5.4): `count` trajectories of `waypoints`
// waypoints `spacing_mm` apart along +x (across the ridges), spread over surface 3's
// footprint: trajectory k starts at x = 30 + 35 k mm (k = 0, 1, 2, ... wrapped into the
// footprint) and runs at y = 25 + (k mod 3 - 1) 10 mm. Throws InputError("trajectories",
// ...) for count < 1, waypoints < 2 or a spacing outside (0, 30] mm.
std::vector<SlidingTrajectory> thesis_trajectories(int count, int waypoints = 3,
                                                   double spacing_mm = 10.0);

// How the waypoints are placed along the surface normal.
struct PressureAdjustmentOptions {
  // On: the waypoints are offset along the true normal so that the barometer reaches a
  // target level (an idealised adjustment): each waypoint's target is drawn uniformly in
  // [target_min, target_max] per execution. The simulator knows no band of its own: the
  // caller passes its controller's (texture_collect.cpp passes librl's). NaN = not set,
  // which an adjusted (x, y) placement rejects.
  bool on = true;
  double target_min_counts = std::numeric_limits<double>::quiet_NaN();
  double target_max_counts = std::numeric_limits<double>::quiet_NaN();
  // Off: the waypoints come from a reconstruction whose error along the normal is drawn per
  // waypoint with this standard deviation (fixed per trajectory: one reconstruction), and
  // the module is pressed by the indentation of `nominal_counts` below that surface.
  double reconstruction_error_std_mm = 1.5;
  double nominal_counts = 200.0;
  // Both: the arm's repeatability along the normal per waypoint and execution.
  double repeatability_std_mm = 0.2;
};

// Stick-slip and texture vibration (doc/simulators.md "Sliding"). The skin meets the texture
// along the leading arc of the disk's rim; there the texture's facets resist the slide with
// the interlock force F = f_e N s(t) (N = k d + c d' the compliant layer's normal force,
// f_e the share of it on the leading edge, s the mean uphill texture slope along the
// sliding direction over the arc, read where the face is, i.e. behind the commanded path by
// the arm's lag). While F rises the skin sticks and the body's shear carries F to the face;
// once F has fallen `release_fraction` of its rise below its peak the skin snaps free and
// the carried force drops to zero at once. Each drop rings the face (mass m on the body's
// shear spring, resonance f0, damping zeta): the accelerometer sees the face's tangential
// acceleration, the gyroscope its rocking about normal x sliding. No level-dependent gain:
// the signal follows N, so it vanishes without contact; excessive pressure acts through the
// arm's friction drag (ArmDragOptions).
struct StickSlipOptions {
  double leading_arc_half_angle_deg = 30.0;  // the arc of the rim, around the sliding direction
  int leading_arc_samples = 31;              // points along that arc
  double edge_load_fraction = 0.25;          // f_e
  double release_fraction = 0.1;             // of the interlock's rise, before the skin slips
  double moving_mass_kg = 0.15;              // m: face, MARG board and the body moving with it
  double resonance_hz = 25.0;                // f0, the face on the body's shear (and the mount)
  double damping_ratio = 0.2;                // zeta
  double rocking_lever_mm = 20.0;            // face centre to the mount's pivot
  // Throws InputError("stick-slip", ...) for a non-positive or non-finite mass, resonance
  // or lever, an arc outside (0, 90] degrees or with < 1 sample, or a damping ratio, load
  // or release fraction outside their ranges ([0, 2], [0, 1], (0, 1)).
  void validate() const;
};

// The arm dragging the pressed module (doc/simulators.md "Sliding", "Arm drag"): along the
// sliding direction the face is a mass M on the arm's position servos (a spring k_a to the
// commanded path and the motors' back-EMF damping c_a on its own speed), held by Coulomb
// friction of the skin on the surface: it sticks while the spring force stays within
// mu_s N and slides against mu_k N. So it lags the path by (mu_k N + c_a v) / k_a, stands
// still after the start until k_a x reaches mu_s N, then jerks forward; the lag and the jerk
// grow with N. Defaults: doc/simulators.md lists their sources.
struct ArmDragOptions {
  bool on = true;
  double static_friction = 0.9;      // mu_s, polyurethane skin on printed PLA
  double kinetic_friction = 0.75;    // mu_k
  double stiffness_N_per_mm = 0.47;  // k_a: XM430 position P gain at a 0.2 m lever
  double damping_Ns_per_mm = 0.021;  // c_a: XM430 stall torque / no-load speed, 0.2 m
  double moving_mass_kg = 0.25;      // M: module, gripper and the wrist moving with it
  int substeps = 16;                 // per frame (semi-implicit Euler)
  // Throws InputError("arm drag", ...) for a non-finite or negative friction, mu_k > mu_s,
  // a non-positive stiffness or mass, negative damping or substeps < 1.
  void validate() const;
};

struct SlidingMotionOptions {
  double rate_hz = 120.0;               // frames per second (Section 4.3.2)
  double slide_speed_mm_per_s = 6.0;    // along the trajectory
  double still_before_s = 0.25;         // standing on the first waypoint, recorded
  double still_after_s = 0.25;          // standing on the last waypoint, recorded
  double ramp_s = 0.3;                  // smooth start and stop of the path parameter
  double jitter_std_ticks = 0.3;        // servo position jitter (encoder ticks, per joint)
  double jitter_time_constant_s = 0.1;  // its correlation time (first-order Gauss-Markov)
  // Throws InputError("sliding motion", ...) for non-positive rates, speeds or time
  // constants, or negative durations or jitter.
  void validate() const;
};

struct SlidingSimulationOptions {
  OmxGeometry arm;
  CompliantModuleOptions module = dense_footprint();
  MargOptions marg = marg_at_120_hz();
  BarometerOptions barometer;
  SlidingMotionOptions motion;
  PressureAdjustmentOptions adjustment;
  StickSlipOptions stick_slip;
  ArmDragOptions arm_drag;
  bool quantise_joints = true;
  // Where the surface stands: its footprint centred on this point of the base frame.
  Eigen::Vector2d centre_xy_mm{150.0, 0.0};
  std::uint64_t seed = 1;  // this execution: sensor noise, jitter, target levels
  // The module's constants: MARG turn-on biases, hard and soft iron. They belong to the
  // device and the session, not to one execution: a data set recorded in one session shares
  // them (with a bias drawn per execution a classifier can learn the executions' offsets).
  std::uint64_t device_seed = 1;
  std::uint64_t reconstruction_seed = 1;  // the reconstruction error (one per trajectory)

  // The contact model with 10 footprint rings (330 samples, 1 mm apart), so that the
  // 2 mm ridges are not aliased by the footprint sampling.
  static CompliantModuleOptions dense_footprint();
  static MargOptions marg_at_120_hz();
};

struct SlidingSimulation {
  Recording recording;                 // channels: acc, gyro, mag, baro, joints
  std::vector<double> true_counts;     // noise-free barometer level per frame
  std::vector<double> vibration_mps2;  // tangential stick-slip acceleration per frame
  std::vector<double> interlock_N;     // the texture's interlock force F per frame
  std::vector<double> slip_N;          // force released when the skin snapped free (else 0)
  std::vector<bool> touching;          // the face touches per frame
  std::vector<double> lag_mm;          // the face behind the commanded path (arm drag)
  std::vector<bool> stuck;             // the face stands while the path moves (arm drag)
};

// Slides over reference surface `surface` ("3a".."3d", or any height-field surface of
// libgeom) along `trajectory`. Deterministic for given options. Throws InputError
// ("sliding", ...) for an unknown surface, fewer than two waypoints, a waypoint off its
// footprint or a non-finite joint pose, InputError("ik",
// ...) for a waypoint out of the arm's reach, and InputError from the option validators.
SlidingSimulation simulate_sliding(const std::string& surface, const SlidingTrajectory& trajectory,
                                   const SlidingSimulationOptions& options = {});

}  // namespace tactile::sense
