#pragma once
// What the live nodes share (doc/ros.md): topic names, the conversions between our frames
// and the ROS messages (SI units at the boundary), the message log that becomes a bag, and
// the contact <-> JSON encoding of the contact events.
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_msgs/Header.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <deque>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/sense/bag_recording.hpp"
#include "tactile/sense/sensor_frame.hpp"

namespace tactile::ros_nodes {

// Topic names (remappable with the usual name:=other arguments of every node).
struct Topics {
  static constexpr const char* imu = "/imu/data_raw";             // sensor_msgs/Imu
  static constexpr const char* mag = "/imu/mag";                  // sensor_msgs/MagneticField
  static constexpr const char* joints = "/joint_states";          // sensor_msgs/JointState
  static constexpr const char* baro = "/barometer";               // sensor_msgs/FluidPressure
  static constexpr const char* goal = "/arm/joint_trajectory";    // trajectory_msgs/JointTrajectory
  static constexpr const char* motion_done = "/arm/motion_done";  // std_msgs/Header
  static constexpr const char* servo = "/arm/servo_trajectory";   // trajectory_msgs/JointTrajectory
  static constexpr const char* servo_done = "/arm/servo_done";    // std_msgs/Header
  static constexpr const char* slide = "/arm/slide_trajectory";   // trajectory_msgs/JointTrajectory
  static constexpr const char* slide_done = "/arm/slide_done";    // std_msgs/Header
  static constexpr const char* texture = "/tactile/texture";      // std_msgs/String (JSON)
  static constexpr const char* adjusted = "/tactile/adjusted_pose";  // geometry_msgs/PoseStamped
  static constexpr const char* adjustment = "/tactile/adjustment";   // std_msgs/String (JSON)
  static constexpr const char* contact = "/tactile/contact";         // geometry_msgs/PoseStamped
  static constexpr const char* events = "/tactile/contact_events";   // std_msgs/String (JSON)
  static constexpr const char* marker = "/tactile/surface";          // visualization_msgs/Marker
};

constexpr const char* kBaseFrame = "base_link";  // REP-103: x forward, z up
constexpr const char* kSensorFrame = "tactile_module";
// Simulated time t (s) is published as this epoch + t, so bags are reproducible.
constexpr double kSimulatedEpoch = 1700000000.0;

// The bag reader's topics for what these nodes publish.
sense::BagTopics bag_topics();

sensor_msgs::Imu to_imu(const sense::SensorFrame& f, const ros::Time& stamp);
sensor_msgs::MagneticField to_mag(const sense::SensorFrame& f, const ros::Time& stamp);
sensor_msgs::JointState to_joints(const sense::SensorFrame& f, const ros::Time& stamp,
                                  bool efforts);
sensor_msgs::FluidPressure to_baro(const sense::SensorFrame& f, const ros::Time& stamp);

// Every sensor message received, in arrival order per topic; written as a ROS 1 bag with
// each message's header stamp as its record time (what tactile_bag_recorder writes).
struct MessageLog {
  std::vector<sensor_msgs::Imu> imu;
  std::vector<sensor_msgs::MagneticField> mag;
  std::vector<sensor_msgs::JointState> joints;
  std::vector<sensor_msgs::FluidPressure> baro;
  void write_bag(const std::string& path) const;
};

// A contact as JSON: position and normal (mm, base frame), orientation (w, x, y, z) or null,
// grid index and flags; doubles round-trip exactly.
nlohmann::json contact_to_json(const geom::Contact& c);
geom::Contact contact_from_json(const nlohmann::json& j);
geometry_msgs::PoseStamped contact_to_pose(const geom::Contact& c, const ros::Time& stamp);

double wall_seconds();  // steady clock, s

// Runs `body` and turns its errors into one line on stderr (exit 2 for bad input, 1 else).
int run_node(const char* name, const std::function<int()>& body);

// A node's main: ros::init (which takes the ROS remapping arguments out), the command line
// "NAME: DESCRIPTION" with --master-timeout and the node's own options, which `options`
// adds to the app before returning the node's body, then the body through run_node.
int node_main(int argc, char** argv, const char* name, const char* description,
              const std::function<std::function<int()>(CLI::App&)>& options);

// Blocks until the ROS master at ROS_MASTER_URI answers (node_main's --master-timeout, 30 s
// by default); throws InputError("ROS master",
// "no master at URI within S s") after the timeout, so that a node started against a wrong
// or dead master ends with one line instead of waiting for ever (roscpp's NodeHandle does).
void wait_for_master();

// Waits (spinning) until `ready` holds; false after timeout_s wall seconds or shutdown.
bool wait_for(const std::function<bool()>& ready, double timeout_s);

// A goal for the arm: joints 1..4 of each point (rad) reached at times_s[k] from the start.
trajectory_msgs::JointTrajectory joint_trajectory(const std::vector<Eigen::Vector4d>& points,
                                                  const std::vector<double>& times_s);

// Waits for the robot's report of a motion's end (its stamp: the motion's last frame) on a
// queue its callback fills, and takes it. Throws InputError("ROS", "the robot did not
// finish WHAT within S s") on time-out, InputError("robot", ...) when it reports an error.
std_msgs::Header take_motion_end(std::deque<std_msgs::Header>& reports, double timeout_s,
                                 const std::string& what);

}  // namespace tactile::ros_nodes
