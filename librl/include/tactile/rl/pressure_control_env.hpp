#pragma once
// The thesis' pressure-control task (Section 4.2.3, Algorithms 2-3, Eqs 4.24-4.26) in
// simulation: the OpenMANIPULATOR-X holds the compliant tactile module on a surface
// waypoint and must keep the barometer in the optimal band [150, 250] by moving along the
// estimated normal. Every modelling choice and its source: doc/rl.md, "Pressure control".
//
//   reset (Algorithm 2): the arm leaves "home", moves to a waypoint p_i drawn from a
//     surface *estimate* (the NURBS reconstruction of a simulated probing session, so p_i
//     and its normal carry the reconstruction's real error) and aligns the tool with the
//     estimated normal as far as its 4 DoF allow (libsense's IK: the residual tilt stays).
//   step (Algorithm 3, Eq 4.24): pos = p_i + N * step_mm * a, a in [-1, 1] (an offset
//     from p_i; PressureControlOptions::incremental adds it to the last command instead).
//   contact physics: libsense's compliant_module.hpp (settle_disk, contact_force_N,
//     barometer_response_counts) and barometer_model.hpp (noise, quantisation, drift).
//   observation (9): the 4 joint efforts (N m, as the recordings' efforts), the barometer
//     level (counts), the gravity direction in the tool frame (3, unit), and the last
//     command (the agent's own previous action; observe_command = false drops it, giving
//     the thesis' 8 values).
//   reward (Eq 4.26, Figure 4.18): pressure_reward(baro); terminated when
//     pressure_terminal(baro). The 50-step limit is TimeLimit's (make_pressure_env).
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tactile/geom/mesh.hpp"
#include "tactile/rl/env.hpp"
#include "tactile/sense/barometer_model.hpp"
#include "tactile/sense/compliant_module.hpp"
#include "tactile/sense/omx_kinematics.hpp"

namespace tactile::rl {

// Eq 4.26 / Figure 4.18: baro / 150 on [0, 150], 1 on [150, 250], 3.5 - baro / 100 on
// [250, 350], 0 outside [0, 350] (counts above the unloaded module).
double pressure_reward(double baro_counts);

// Algorithm 3's terminal test: lost contact (baro <= 0) or too much pressure (baro >= 350).
bool pressure_terminal(double baro_counts);

// The alignment of Algorithm 2 within the arm's vertical plane: the tool pitch (rad, as
// sense::ToolPose::pitch) whose axis is closest to -normal at `point` (mm, base frame);
// the normal's component across that plane is the residual tilt a 4-DoF arm cannot remove.
double aligning_pitch(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                      const sense::OmxGeometry& arm);

// One start of an episode: a point of the reconstruction and how the arm stands there.
struct PressureWaypoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();            // mm, base frame, on the estimate
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();          // estimated unit normal (outward)
  double pitch_rad = M_PI_2;                                  // tool pitch reached by the IK
  Eigen::Matrix3d module_axes = Eigen::Matrix3d::Identity();  // unloaded sensor axes, base
  double residual_tilt_rad = 0.0;   // angle between sensor z and the estimated normal
  double axis_along_normal = 1.0;   // sensor z . normal: an offset along the normal moves
                                    // the face this much along its own axis
  sense::FootprintProfile profile;  // true surface under the face at p_i (the ground truth)
  double true_gap_mm = 0.0;         // where the unloaded face first touches the truth,
                                    // along -sensor z from p_i (negative: p_i is inside)
};

struct PressureSurfaceOptions {
  double probing_spacing_mm = 20.0;  // the thesis' 2 cm probing grid (Section 4.2.2)
  double module_offset_mm = 0.0;
  std::string patch_method = "hermite";  // reconstruction (geom::PatchMethod)
  std::uint64_t probing_seed = 1;        // the simulated session's sensor noise
  int waypoints = 2000;                  // sampled uniformly over the patches' parameters
  double inset = 0.1;                    // of each cell's parameter range kept off the
                                         // reconstruction's outer border (the estimate
                                         // is worst where it extrapolates)
  std::uint64_t waypoint_seed = 7;
  // Keep only waypoints with the whole face over the truth (training: episodes about
  // pressure, not about the border). false: some support suffices (adjusting a given
  // trajectory or probing grid, whose border points the thesis probed too).
  bool require_whole_face = true;
  sense::CompliantModuleOptions module;  // footprint used for the precomputed profiles
  sense::OmxGeometry arm;

  // Options with the env's footprint (4 rings: 60 samples, 2.5 mm apart).
  static PressureSurfaceOptions defaults();
};

// The surface side of the task, computed once and shared by every copy of the env: the
// ground-truth mesh, its reconstruction from a simulated probing session and the
// waypoints on it with their true footprints, so that a step casts no ray.
class PressureSurface {
 public:
  // Probes `truth` (base frame, mm; sense::place_on_table's output) with
  // sense::simulate_probing on a centred grid, extracts contacts as real recordings are
  // (sense::extract_contacts), fits a geom::PatchGrid and samples the waypoints; drops
  // waypoints the arm cannot reach or where the true surface is not under the whole face.
  // Throws InputError from the probing/reconstruction chain, or InputError("pressure
  // surface", ...) when fewer than 10 waypoints remain.
  PressureSurface(const geom::Mesh& truth, const PressureSurfaceOptions& options);

  // A reference surface by name ("1".."5", ...) placed on the table.
  static std::shared_ptr<const PressureSurface> reference(const std::string& name,
                                                          PressureSurfaceOptions options);
  static std::shared_ptr<const PressureSurface> from_mesh_file(const std::string& path,
                                                               PressureSurfaceOptions options);

  // Given waypoints instead of sampled ones (a planned trajectory, the nodes of a probing
  // grid): points[k] with the estimate's unit normal normals[k] on `truth` (base frame,
  // mm). Each is aligned and kept under the constructor's rules (reachable within ±6 mm
  // along the normal, the face over the truth as require_whole_face says); kept[j] is the input
  // index of waypoints()[j]. The probing options of `options` are unused. Throws InputError(
  // "pressure surface", ...) for sizes that differ or when no waypoint is kept.
  static std::shared_ptr<const PressureSurface> from_waypoints(
      const geom::Mesh& truth, const std::vector<Eigen::Vector3d>& points,
      const std::vector<Eigen::Vector3d>& normals, const PressureSurfaceOptions& options,
      std::vector<int>* kept = nullptr);

  const std::vector<PressureWaypoint>& waypoints() const { return waypoints_; }
  const PressureSurfaceOptions& options() const { return options_; }
  // RMS of the true gaps: how far the estimate lies from the truth along the axis (mm).
  double rms_gap_mm() const;

 private:
  PressureSurface() = default;
  PressureSurfaceOptions options_;
  std::vector<PressureWaypoint> waypoints_;
};

// A closed interval a parameter is drawn from, uniformly, at every reset.
struct ParameterRange {
  double min = 0.0;
  double max = 0.0;
};

struct PressureControlOptions {
  double step_mm = 5.0;           // Eq 4.24's step (0.005 m)
  bool incremental = false;       // false: pos = p_i + N step a (Eq 4.24 as written);
                                  // true: pos = last command + N step a
  double control_period_s = 0.1;  // one step of the env (the arm's motion + settling)
  // Randomised per episode (domain randomisation; doc/rl.md gives the reasons):
  ParameterRange stiffness_scale{0.7, 1.3};    // × module stiffness k (and damping)
  ParameterRange baro_gain_scale{0.8, 1.2};    // × barometer coefficients a and b
  ParameterRange baro_noise_counts{0.5, 2.0};  // white noise std
  ParameterRange baro_drift_counts_per_s{0.0, 0.5};
  ParameterRange position_bias_mm{-0.5, 0.5};  // servo / calibration error along the normal
  int latency_min_steps = 1;      // the reading returned by step t shows the command of step
  int latency_max_steps = 2;      // t - latency + 1 (1 = executed within the step)
  double effort_bound_Nm = 4.1;   // XM430-W350 stall torque: the efforts' Box
  double baro_min_counts = -2.0;  // the thesis' observed barometer range (Section 4.2.3)
  double baro_max_counts = 500.0;
  // Append the last command (offset / step_mm: the previous action, in [-1, 1]; [-2, 2]
  // incremental) to the observation. Why: the waypoint's error along the normal (0.9 mm
  // RMS) is about the band's width (1 mm), so the offset that keeps the barometer in the
  // band differs per waypoint; a memoryless map from the reading to an *absolute* offset
  // cannot reach it everywhere (the tuned proportional controller stalls at 38 of 50),
  // while reading + own last command is what a controller with integral action needs.
  // The real robot knows its command (the joint goal it sent); doc/rl.md.
  bool observe_command = true;
  sense::CompliantModuleOptions module = PressureSurfaceOptions::defaults().module;

  // Throws InputError("pressure env", ...) for a non-positive step or period, an empty or
  // inverted range, negative noise or drift, latency outside 1..10 or min > max.
  void validate() const;
};

// Observation indices.
enum PressureObservation : int {
  kEffort1 = 0,  // .. kEffort1 + 3: joints 1..4 (N m)
  kBaro = 4,
  kGravityX = 5,  // gravity direction in the tool frame (x: tool axis), unit
  kGravityY = 6,
  kGravityZ = 7,
  kCommand = 8,  // the last command / step_mm (PressureControlOptions::observe_command)
  kPressureObservationSize = 9,
};

// The observation's size for these options: kPressureObservationSize, or 8 without the
// last command.
int pressure_observation_size(const PressureControlOptions& options);

// The observation as the env gives it, for a live controller to build the same way (the
// ROS pressure node): the 4 joint efforts (N m), the barometer reading (counts), gravity in
// the tool frame of the arm's pose (`tool_rotation`: ToolPose::rotation) and, when
// options.observe_command, the last command / step_mm.
Obs pressure_observation(const Eigen::Vector4d& efforts, double baro_counts,
                         const Eigen::Matrix3d& tool_rotation, double last_command_mm,
                         const PressureControlOptions& options);

// The env variant a saved policy was trained on: DIR/env.json's "incremental" and
// "thesis_observation" (written by `tactile rl train`) set options.incremental and
// options.observe_command; left as they are when DIR has no env.json. Throws
// InputError(DIR/env.json, "not valid JSON").
void read_trained_env_variant(const std::string& policy_directory, PressureControlOptions& options);

class PressureControlEnv : public Env {
 public:
  // Throws like PressureControlOptions::validate(), InputError for a null surface.
  PressureControlEnv(std::shared_ptr<const PressureSurface> surface,
                     const PressureControlOptions& options = {});

  const Box& observation_space() const override { return observation_space_; }
  const Box& action_space() const override { return action_space_; }
  // Draws the waypoint and the episode's parameters from `seed`. Info: "waypoint",
  // "latency", "true_baro", "indentation_mm", "offset_mm".
  std::pair<Obs, Info> reset(std::uint64_t seed) override;
  // reset(seed) with the waypoint given (index into the surface's waypoints) instead of
  // drawn: waypoint adjustment. Throws InputError for an index out of range.
  std::pair<Obs, Info> reset_at(int waypoint, std::uint64_t seed);
  // Throws InputError for an action of the wrong size or NaN, Error before reset().
  // Info: "true_baro", "indentation_mm", "offset_mm" (executed command), "stance_offset_mm"
  // (where the arm stands along N from p_i: command + the episode's bias) and
  // "contact_nx", "contact_ny", "contact_nz" (the settled face's normal, base frame).
  StepResult step(const Action& action) override;

  // The noise-free barometer level of the current episode's module at an offset (mm)
  // along the waypoint's normal (settled statically): the env's "documented curve".
  double static_baro_counts(double offset_mm) const;
  const PressureWaypoint& waypoint() const;
  const PressureSurface& surface() const { return *surface_; }

 private:
  struct Contact {
    double indentation_mm = 0.0;
    Eigen::Vector3d force_direction = Eigen::Vector3d::UnitZ();  // base frame
    double baro_counts = 0.0;
    double support_fraction = 0.0;   // of the face in contact (partial contact under tilt)
    double contact_offset_mm = 0.0;  // centre of pressure from the face centre
    double normal_lag_rad = NAN;     // face normal vs the truth's under the contact
  };
  Contact settle(double offset_mm) const;
  std::pair<Obs, Info> begin_episode();  // after rng_ is seeded and waypoint_ drawn
  Obs observe(double offset_mm, const Contact& contact, double indentation_rate);

  std::shared_ptr<const PressureSurface> surface_;
  PressureControlOptions options_;
  Box observation_space_;
  Box action_space_;
  sense::OpenManipulatorX arm_;
  std::mt19937_64 rng_;
  // The episode.
  int waypoint_ = -1;
  int latency_ = 1;
  double bias_mm_ = 0.0;
  sense::CompliantModuleOptions module_;
  std::unique_ptr<sense::BarometerSimulator> barometer_;
  std::deque<double> commands_;  // commanded offsets (mm), newest last
  double last_command_ = 0.0;    // mm, the incremental variant's reference
  double previous_indentation_ = 0.0;
  int steps_ = 0;
};

// PressureControlEnv wrapped in TimeLimit(…, 50): the thesis' episodes.
std::unique_ptr<Env> make_pressure_env(std::shared_ptr<const PressureSurface> surface,
                                       const PressureControlOptions& options = {});

}  // namespace tactile::rl
