// tactile_bag_recorder: writes the sensor topics of a session to a ROS 1 bag, each message
// at its header stamp (so that a simulated session's bag is on the simulated clock), after
// the same gate as the sensing node's (stream_gate.hpp: non-finite values and
// out-of-order stamps dropped and counted), so the bag holds what the live path used.
// Stops and closes the bag on SIGINT. doc/ros.md.
#include <rosbag/bag.h>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "stream_gate.hpp"

using namespace tactile::ros_nodes;

namespace {

int record_bag(const std::string& out) {
  rosbag::Bag bag(out, rosbag::bagmode::Write);
  wait_for_master();
  ros::NodeHandle nh;
  const uint32_t queue = 1000000;
  SensorGates gates;
  auto record = [&bag](const char* topic, StreamGate& gate) {
    return [&bag, topic, &gate](const auto& m) {
      if (gate.accept(*m)) bag.write(topic, m->header.stamp, *m);
    };
  };
  auto imu = nh.subscribe<sensor_msgs::Imu>(Topics::imu, queue, record(Topics::imu, gates.imu));
  auto mag =
      nh.subscribe<sensor_msgs::MagneticField>(Topics::mag, queue, record(Topics::mag, gates.mag));
  auto joints = nh.subscribe<sensor_msgs::JointState>(Topics::joints, queue,
                                                      record(Topics::joints, gates.joints));
  auto baro = nh.subscribe<sensor_msgs::FluidPressure>(Topics::baro, queue,
                                                       record(Topics::baro, gates.baro));
  const MasterWatch watch(
      nh, {subscribing<sensor_msgs::Imu>(imu), subscribing<sensor_msgs::MagneticField>(mag),
           subscribing<sensor_msgs::JointState>(joints),
           subscribing<sensor_msgs::FluidPressure>(baro)});
  ros::spin();
  bag.close();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  return node_main(argc, argv, "tactile_bag_recorder", "the sensor topics into a bag",
                   [&](CLI::App& app) {
                     app.add_option("-o,--output", out, "bag to write")->required();
                     return [&] { return record_bag(out); };
                   });
}
