#pragma once
// Sensor recordings from ROS 1 bags (sensor_msgs/Imu, sensor_msgs/MagneticField,
// sensor_msgs/JointState, and a barometer as std_msgs/Float32 or sensor_msgs/FluidPressure),
// read with Debian's rosbag storage libraries: no ROS master, no roscore. doc/rosbag.md.
#include <array>
#include <string>

#include "tactile/sense/sensor_frame.hpp"

namespace tactile::sense {

// Which time places a message on the recording's clock.
enum class BagTime {
  header,  // header.stamp: when the driver sampled (std_msgs/Float32 has no header and
           // always uses its record time)
  record,  // when rosbag received the message: for publishers that leave stamps at zero
};

// Which topics carry which stream, and how to read them. An empty topic name means "not
// recorded". The IMU topic is required; the others are optional groups of the recording.
struct BagTopics {
  std::string imu = "/imu/data_raw";
  std::string mag = "/imu/mag";
  std::string joints;  // e.g. "/joint_states"
  std::string baro;    // e.g. "/barometer"
  // With joints or baro empty: take the bag's topic of that type when it has exactly one
  // (sensor_msgs/JointState; sensor_msgs/FluidPressure, else a std_msgs/Float32 topic whose
  // name contains "baro"), so that a bag of `tactile ros session` or of the thesis' nodes
  // reads without naming them. false: empty means not recorded.
  bool detect_topics = true;

  // sensor_msgs/JointState names of the OpenMANIPULATOR-X joints 1..4, the frames' j1..j4
  // and e1..e4. Other joints in the message (the gripper) are ignored.
  std::array<std::string, 4> joint_names = {"joint1", "joint2", "joint3", "joint4"};

  BagTime time = BagTime::header;
  // false: t in s since the first IMU message of the bag (exact to the nanosecond);
  // true: t in s since the Unix epoch (a double then resolves only about 0.2 µs).
  bool absolute_time = false;

  // Barometer level = (raw - baro_reference) * baro_scale, where raw is the Float32 value
  // or FluidPressure.fluid_pressure (Pa). The default passes a Float32 level through.
  double baro_reference = 0.0;
  double baro_scale = 1.0;
  // Use the first barometer message as baro_reference (a recording that starts unloaded).
  bool baro_reference_from_first = false;
};

// Reads the streams and aligns them in time on the IMU's clock: every frame is one IMU
// message; magnetometer, joint and barometer values are linearly interpolated onto its
// stamps; IMU messages outside the interval that every stream covers are dropped.
// Units: gyro rad/s and acc m/s² as in sensor_msgs/Imu, mag tesla -> µT, joints rad,
// efforts N·m (efforts only when every JointState message carries them).
// Throws InputError(path, reason) for a missing file, a file that is not a ROS 1 bag, a
// truncated or corrupt bag, an empty bag, a missing topic (the message lists the bag's
// topics), a topic of an unexpected message type, a JointState without one of the
// joint_names, non-finite values, time stamps that do not strictly increase on a topic,
// and streams that do not overlap in time.
Recording read_bag_recording(const std::string& path, const BagTopics& topics);

}  // namespace tactile::sense
