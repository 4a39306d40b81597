#pragma once
// Contacts from a probing recording (thesis Sections 4.1.1 and 4.1.4): each approach /
// hold / retreat cycle gives one contact, its position from the arm's forward kinematics
// (+ module offset) and its normal from the module's orientation during the hold.
#include <functional>
#include <string>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/probe_cycles.hpp"
#include "tactile/sense/sensor_frame.hpp"

namespace tactile::sense {

// Position (mm, base frame) of the module's contact point for the given joint angles: the
// OpenManipulatorX's forward kinematics with the module offset, in the CLI.
using ContactPointKinematics = std::function<Eigen::Vector3d(const Eigen::Vector4d& joints)>;

// Where the surface normal of a contact comes from.
enum class NormalSource {
  Accelerometer,  // the hold's mean acceleration + base yaw (Eqs 4.2-4.6), the default
  Madgwick,       // the IMU Madgwick filter over the whole recording (Section 3.1.2),
                  // started from the first frame's accelerometer orientation + base yaw
};

struct ProbingOptions {
  ContactDetectionOptions detection;
  NormalSource normal_source = NormalSource::Accelerometer;
  double madgwick_beta = 0.1;            // rad/s, NormalSource::Madgwick
  double match_tolerance = 0.5;          // × plan spacing: farther from every planned point
                                         // is an off-plan touch, reported and not used
  double max_tilt_deg = 60.0;            // steeper normals are flagged kSteepTilt
  double neighbour_tilt_deg = 30.0;      // angle to the neighbours' mean normal that flags
  double hold_acc_std = 0.5;             // m/s²: the module shakes during the hold above it
  double effort_threshold = 0.3;         // N·m: efforts that far from the free descent's
                                         // mean before contact mean the arm touched first
  double descent_xy_tolerance_mm = 2.0;  // the descent: frames before contact whose contact
                                         // point lies this close (x, y) to where it touched
  Eigen::Vector3d sensor_face_normal = Eigen::Vector3d::UnitZ();  // sensor frame
};

// What happened in one cycle, for the report.
struct CycleReport {
  ProbeCycle cycle;
  double t_contact = 0.0;  // s, time of the first contact frame
  double peak_baro = 0.0;  // counts
  double tilt_deg = 0.0;   // normal's angle from the base z axis
  int row = -1;            // planned grid index, -1 when off plan
  int col = -1;
  double plan_distance = 0.0;  // mm, (x, y) distance to the matched planned point
  bool replaced = false;       // a later cycle at the same grid point replaced this one
  geom::Contact contact;       // row/col set when on plan
};

struct ProbingResult {
  std::vector<geom::Contact> contacts;  // one per probed grid point, sorted by (row, col)
  std::vector<CycleReport> cycles;      // every detected cycle, in time order
  std::vector<GridPoint> missing;       // planned points no cycle reached
};

// The normal of the module's face from the mean accelerometer reading during the hold and
// the base yaw (joint 1): the accelerometer quaternion of Eqs 4.2-4.4 maps the base
// frame's up direction to the measured one, so its conjugate composed with the yaw
// (Eq 4.5-4.6) takes the sensor frame to the base frame. Returns that sensor-to-base
// orientation; its image of `face_normal` is the surface normal.
Eigen::Quaterniond module_orientation(const Eigen::Vector3d& mean_acc, double yaw);

// The module's sensor-to-base orientation when it hangs rigidly from the arm (hover,
// approach): by the mounting convention (doc/probing.md) the sensor's z is the face normal,
// opposite to the tool axis, its y is the tool's y (joint 4's axis), and x = y × z, so that
// with the tool pointing straight down at joint 1 = 0 the sensor frame is the base frame.
// `tool_rotation`: columns = tool x, y, z in the base frame (sense::ToolPose::rotation).
Eigen::Quaterniond module_orientation_from_tool(const Eigen::Matrix3d& tool_rotation);

// Segments, locates and flags every contact, and matches them to the plan. A later cycle
// at an already probed grid point replaces the earlier one (re-collection within the same
// session). Throws InputError for a recording without barometer or joints, or when no
// contact at all is found.
ProbingResult extract_contacts(const Recording& recording, const GridPlan& plan,
                               const ContactPointKinematics& kinematics,
                               const ProbingOptions& options = {});

}  // namespace tactile::sense
