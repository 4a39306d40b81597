#pragma once
// Simulated probing sessions (thesis Section 4.1.4, Figure 4.6): the OpenMANIPULATOR-X
// hovers still above the surface for the calibration (Section 4.1.2), then visits each
// planned grid point, descends vertically until the barometer sees contact, stops after
// the controller's latency, holds, and retreats. The module is the compliant disk of
// compliant_module.hpp, the sensors those of marg_model.hpp and barometer_model.hpp, the
// arm omx_kinematics.hpp. The output is a Recording in the real format, so that
// extract_contacts / `tactile reconstruct --recording` (the real-data path) turns it into
// contacts. Modelling choices and their sources: doc/simulators.md.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "tactile/geom/mesh.hpp"
#include "tactile/sense/barometer_model.hpp"
#include "tactile/sense/compliant_module.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/marg_model.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/sensor_frame.hpp"

namespace tactile::sense {

// Where a ground-truth solid stands in front of the arm: its bounding box's footprint
// centred on centre_xy (base frame) and its lowest point on the table plane z = table_z.
// The default, 150 mm in front of joint 1, keeps every thesis grid within the OMX's reach
// with a straight-down tool (surface 4's 190 mm run spans x = 55..245 mm).
struct SurfacePlacement {
  Eigen::Vector2d centre_xy_mm{150.0, 0.0};
  double table_z_mm = 0.0;
};

// The mesh translated as `placement` says. Throws InputError("mesh", ...) for an empty mesh
// or a non-finite placement.
geom::Mesh place_on_table(const geom::Mesh& mesh, const SurfacePlacement& placement = {});

// A regular grid over the mesh's bounding-box footprint, centred, rows along base y and
// columns along base x (the layout of geom::sample_contact_grid): rows = floor(D / s) + 1
// and cols = floor(W / s) + 1 unless given (> 0). At 20 mm this gives the thesis' 5 x 5,
// 3 x 9, 3 x 10 and 9 x 11 grids. Throws InputError("grid plan", ...) for a spacing that is
// not positive, or fewer than 2 points along a side.
GridPlan centred_grid_plan(const geom::Mesh& mesh, double spacing_mm, int rows = 0, int cols = 0);

struct ProbingMotionOptions {
  double rate_hz = 100.0;                // frames per second (MARG and barometer are read
                                         // together; the thesis' module streams ~100-120 Hz)
  double hover_duration_s = 10.0;        // still above the surface first (Section 4.1.2)
  double hover_clearance_mm = 15.0;      // face above the mesh's highest point when hovering
  double transit_speed_mm_per_s = 50.0;  // between grid points, at hover height
  double descent_speed_mm_per_s = 10.0;  // vertical approach
  double retreat_speed_mm_per_s = 20.0;
  double contact_threshold_counts = 30.0;  // the controller's barometer trigger (the same
                                           // level extract_contacts detects by default)
  double stop_latency_s = 0.05;            // trigger -> the arm stands (ROS loop + servo)
  double hold_s = 1.0;                     // still on the surface while the data are taken
  double max_depth_below_mm = 10.0;        // give up this far below the mesh's lowest point
  double pitch_rad = M_PI_2;               // requested tool pitch (straight down); IK takes the
                                           // closest reachable pitch where this one is not
  double case_stall_force_N = 5.0;         // force on the case when it blocks the descent

  // Throws InputError("probing motion", ...) for non-positive rates, speeds, durations or
  // thresholds, or a negative latency.
  void validate() const;
};

struct ProbingSimulationOptions {
  OmxGeometry arm;  // module_offset_mm is overridden by the plan's module_offset
  CompliantModuleOptions module;
  MargOptions marg;
  BarometerOptions barometer;
  ProbingMotionOptions motion;
  bool quantise_joints = true;  // record joints as the 4096-tick encoders report them
  std::uint64_t seed = 1;       // MARG and barometer generators derive from it

  // Every sensor imperfection off: ideal MARG and barometer, unquantised joints.
  static ProbingSimulationOptions noiseless();
};

// What really happened at one grid point, for tests and reports.
struct ApproachTruth {
  int row = -1;
  int col = -1;
  bool contact = false;       // the barometer triggered the stop
  bool case_touched = false;  // the case met the surface (the face may not have)
  bool exact_pitch = true;    // IK reached the requested pitch at the hold
  double pitch_rad = 0.0;     // tool pitch at the hold
  Eigen::Vector3d face_centre = Eigen::Vector3d::Zero();  // mm, unloaded face at the hold
                                                          // (the forward kinematics point)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      // settled plate normal, base frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();        // unloaded sensor z, base frame
  double indentation_mm = 0.0;                            // at the hold
  double force_N = 0.0;                                   // at the hold
  double baro_counts = 0.0;                               // noise-free level at the hold
  double support_fraction = 0.0;
  bool tilt_limited = false;
  double t_hold_begin = 0.0;  // s
  double t_hold_end = 0.0;    // s
};

struct ProbingSimulation {
  Recording recording;                    // channels: acc, gyro, mag, baro, joints, efforts
  GridPlan plan;                          // the plan probed (module offset as used)
  std::vector<ApproachTruth> approaches;  // in visiting order
  MargBiases marg_biases;                 // the sensor's drawn constants
};

// Probes `mesh` (base frame, mm; e.g. place_on_table's output) at every point of `plan`
// in serpentine order. The plan's module_offset sets the arm's module offset.
// Throws InputError("grid plan", reason) when a point, at hover height or at the deepest
// descent, is outside the arm's reach (the message names the point), InputError("probe",
// ...) when the mesh lies under none of the planned points (a surface outside the
// workspace), and InputError from the option validators.
ProbingSimulation simulate_probing(const geom::Mesh& mesh, const GridPlan& plan,
                                   const ProbingSimulationOptions& options = {});

// A probing session whose approach points come one at a time, e.g. each chosen from the
// contacts so far (active probing, active_probing.hpp). The same session as
// simulate_probing (arm, module, sensors, motion, noise): the first probe() hovers for the
// calibration first, each probe() then transits at hover height to the point and
// approaches it vertically. simulate_probing(mesh, plan) on a 1 x n plan whose column
// order is the visiting order gives the same recording as these n probe() calls. The
// simulation's plan is that 1 x n list (row 0, column = visiting index, spacing as given:
// extract_contacts matches contacts within 0.5 x spacing of their point).
class ProbingSession {
 public:
  // Throws InputError from the option validators, for an empty mesh or a non-finite
  // module offset, or a spacing that is not positive.
  ProbingSession(const geom::Mesh& mesh, double module_offset_mm,
                 const ProbingSimulationOptions& options = {}, double spacing_mm = 20.0);
  ~ProbingSession();
  ProbingSession(ProbingSession&&) noexcept;
  ProbingSession& operator=(ProbingSession&&) noexcept;

  // Probes one more point (mm, base frame). Throws InputError("grid plan", ...) when the
  // point is outside the arm's reach at hover height or at the deepest descent (nothing is
  // recorded then), InputError("probe", ...) for a non-finite point.
  const ApproachTruth& probe(const Eigen::Vector2d& xy);
  // A servo move (pressure adjustment, doc/ros.md): the arm follows the joint path through
  // `points` (rad), reaching points[k] at times_s[k] after the last frame, linearly in joint
  // space between them, without the probing controller's stop on contact; the module
  // touches wherever the path takes it and the case stalls the arm where it first meets the
  // surface. Frames at the session's rate, at least one per segment. Throws
  // InputError("servo move", ...) for no points, sizes that differ, non-finite joints, or
  // times that are not positive and increasing; nothing is recorded then.
  void follow(const std::vector<Eigen::Vector4d>& points, const std::vector<double>& times_s);
  // Everything so far: the recording, the 1 x n plan, the approaches.
  const ProbingSimulation& simulation() const;
  double hover_z() const;   // mm: the mesh's top + hover clearance
  double lowest_z() const;  // mm: the deepest descent

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The MARG options a probing session runs its sensor with: `options.marg` read at the
// session's frame rate. With options.seed, a MargSimulator built from them is the
// session's device (the same drawn biases), e.g. for a later pass over the same surface.
MargOptions probing_marg_options(const ProbingSimulationOptions& options);

// Sensor axes (columns sensor x, y, z in base) of the unloaded module for a tool pose:
// sensor x = tool z, y = tool y, z = -tool x (the mounting convention of doc/probing.md:
// straight down at joint 1 = 0, the sensor frame is the base frame).
Eigen::Matrix3d module_axes(const ToolPose& tool);

}  // namespace tactile::sense
