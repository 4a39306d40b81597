#include "ros_common.hpp"

#include <ros/callback_queue.h>
#include <rosbag/bag.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <sstream>

#include "tactile/geom/error.hpp"
#include "tactile/geom/json_integer.hpp"

namespace tactile::ros_nodes {

sense::BagTopics bag_topics() {
  sense::BagTopics t;
  t.imu = Topics::imu;
  t.mag = Topics::mag;
  t.joints = Topics::joints;
  t.baro = Topics::baro;
  return t;
}

namespace {
geometry_msgs::Vector3 vector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 out;
  out.x = v.x();
  out.y = v.y();
  out.z = v.z();
  return out;
}
std_msgs::Header header(const ros::Time& stamp, const char* frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}
}  // namespace

sensor_msgs::Imu to_imu(const sense::SensorFrame& f, const ros::Time& stamp) {
  sensor_msgs::Imu m;
  m.header = header(stamp, kSensorFrame);
  m.orientation_covariance[0] = -1.0;  // no orientation estimate (REP-145)
  m.angular_velocity = vector3(f.gyro);
  m.linear_acceleration = vector3(f.acc);
  return m;
}

sensor_msgs::MagneticField to_mag(const sense::SensorFrame& f, const ros::Time& stamp) {
  sensor_msgs::MagneticField m;
  m.header = header(stamp, kSensorFrame);
  m.magnetic_field = vector3(f.mag * 1e-6);  // µT -> T
  return m;
}

sensor_msgs::JointState to_joints(const sense::SensorFrame& f, const ros::Time& stamp,
                                  bool efforts) {
  sensor_msgs::JointState m;
  m.header = header(stamp, "");
  m.name = {"joint1", "joint2", "joint3", "joint4"};
  for (int i = 0; i < 4; ++i) {
    m.position.push_back(f.joints[i]);
    if (efforts) m.effort.push_back(f.efforts[i]);
  }
  return m;
}

sensor_msgs::FluidPressure to_baro(const sense::SensorFrame& f, const ros::Time& stamp) {
  sensor_msgs::FluidPressure m;
  m.header = header(stamp, kSensorFrame);
  m.fluid_pressure = f.baro;  // counts above the unloaded level (doc/ros.md)
  return m;
}

void MessageLog::write_bag(const std::string& path) const {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (const auto& m : imu) bag.write(Topics::imu, m.header.stamp, m);
  for (const auto& m : mag) bag.write(Topics::mag, m.header.stamp, m);
  for (const auto& m : joints) bag.write(Topics::joints, m.header.stamp, m);
  for (const auto& m : baro) bag.write(Topics::baro, m.header.stamp, m);
  bag.close();
}

nlohmann::json contact_to_json(const geom::Contact& c) {
  nlohmann::json j = {{"row", c.row},
                      {"col", c.col},
                      {"position_mm", {c.position.x(), c.position.y(), c.position.z()}},
                      {"normal", {c.normal.x(), c.normal.y(), c.normal.z()}},
                      {"flags", c.flags},
                      {"orientation", nullptr}};
  if (c.orientation) {
    const auto& q = *c.orientation;
    j["orientation"] = {q.w(), q.x(), q.y(), q.z()};
  }
  return j;
}

geom::Contact contact_from_json(const nlohmann::json& j) {
  geom::Contact c;
  c.row = json_integer_at<int>(j, "row", "contact event");
  c.col = json_integer_at<int>(j, "col", "contact event");
  const auto& p = j.at("position_mm");
  const auto& n = j.at("normal");
  c.position = {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
  c.normal = {n[0].get<double>(), n[1].get<double>(), n[2].get<double>()};
  c.flags = json_integer_at<std::uint32_t>(j, "flags", "contact event");
  const auto& q = j.at("orientation");
  if (!q.is_null()) {
    c.orientation = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                       q[3].get<double>());
  }
  return c;
}

geometry_msgs::PoseStamped contact_to_pose(const geom::Contact& c, const ros::Time& stamp) {
  geometry_msgs::PoseStamped pose;
  pose.header = header(stamp, kBaseFrame);
  pose.pose.position.x = c.position.x() * 1e-3;  // mm -> m
  pose.pose.position.y = c.position.y() * 1e-3;
  pose.pose.position.z = c.position.z() * 1e-3;
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c.normal.normalized());
  pose.pose.orientation.w = q.w();
  pose.pose.orientation.x = q.x();
  pose.pose.orientation.y = q.y();
  pose.pose.orientation.z = q.z();
  return pose;
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int run_node(const char* name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

namespace {
double g_master_timeout_s = 30.0;
}  // namespace

int node_main(int argc, char** argv, const char* name, const char* description,
              const std::function<std::function<int()>(CLI::App&)>& options) {
  ros::init(argc, argv, name);
  return run_node(name, [&] {
    CLI::App app(std::string(name) + ": " + description);
    app.add_option("--master-timeout", g_master_timeout_s,
                   "s to wait for the ROS master before giving up")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    const std::function<int()> body = options(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    return body();
  });
}

void wait_for_master() {
  const double end = wall_seconds() + g_master_timeout_s;
  while (!ros::master::check()) {
    if (wall_seconds() > end) {
      std::ostringstream s;
      s << "no master at " << ros::master::getURI() << " within " << g_master_timeout_s << " s";
      throw InputError("ROS master", s.str());
    }
    ros::WallDuration(0.1).sleep();
  }
}

bool wait_for(const std::function<bool()>& ready, double timeout_s) {
  const double end = wall_seconds() + timeout_s;
  while (ros::ok() && wall_seconds() < end) {
    if (ready()) return true;
    // Runs the callbacks that are queued, or waits up to 10 ms for one: the loop wakes
    // when a message comes rather than on a 10 ms tick (which capped a control loop that
    // waits for each reading at 100 Hz).
    ros::getGlobalCallbackQueue()->callAvailable(
        ros::WallDuration(std::min(0.01, std::max(0.0, end - wall_seconds()))));
  }
  return ready();
}

trajectory_msgs::JointTrajectory joint_trajectory(const std::vector<Eigen::Vector4d>& points,
                                                  const std::vector<double>& times_s) {
  trajectory_msgs::JointTrajectory goal;
  goal.header.stamp = ros::Time::now();
  goal.joint_names = {"joint1", "joint2", "joint3", "joint4"};
  for (std::size_t k = 0; k < points.size(); ++k) {
    trajectory_msgs::JointTrajectoryPoint p;
    for (int i = 0; i < 4; ++i) p.positions.push_back(points[k][i]);
    p.time_from_start = ros::Duration(times_s[k]);
    goal.points.push_back(p);
  }
  return goal;
}

std_msgs::Header take_motion_end(std::deque<std_msgs::Header>& reports, double timeout_s,
                                 const std::string& what) {
  if (!wait_for([&] { return !reports.empty(); }, timeout_s)) {
    std::ostringstream s;
    s << "the robot did not finish " << what << " within " << timeout_s << " s";
    throw InputError("ROS", s.str());
  }
  const std_msgs::Header h = reports.front();
  reports.pop_front();
  if (h.frame_id != "ok") throw InputError("robot", h.frame_id);
  return h;
}

}  // namespace tactile::ros_nodes
