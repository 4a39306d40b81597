// tactile_sensing_node: the real-data contact detection, live. It keeps every IMU,
// magnetometer, joint and barometer message; when the arm reports a motion done and every
// stream has reached that motion's last stamp, it reads them exactly as `tactile
// reconstruct --recording` reads a bag (sense::read_bag_recording, then
// sense::extract_contacts with the OMX kinematics) and publishes each new or changed
// contact as geometry_msgs/PoseStamped (metres, normal = z axis) and one JSON event with
// all contacts on /tactile/contact_events; the contacts CSV is rewritten each time. A
// message with a non-finite value or an out-of-order stamp is dropped and counted
// (stream_gate.hpp), so one bad message cannot spoil the rest of the session. A stream
// that falls silent (stream_gaps.hpp) is warned about, and the motions it overlaps are
// flagged in their events for the probing node to repeat; a stream that has not reached a
// motion's end after --stall seconds no longer holds that motion's event back.
#include <std_msgs/Float32.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "stream_gaps.hpp"
#include "stream_gate.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/probing_contacts.hpp"

using namespace tactile;
using namespace tactile::ros_nodes;

namespace {

struct Options {
  std::string grid;
  std::string contacts_out;
  std::string work_dir = std::filesystem::temp_directory_path().string();
  double max_gap_s = 0.1;  // stamps further apart than this (10 periods at 100 Hz): a gap
  double stall_s = 2.0;    // wall s to wait for a stream to reach a motion's end
  // The barometer's message type: FluidPressure (stamped) or Float32 (unstamped counts,
  // each given the stamp of its IMU message: the module streams both from one loop), and
  // counts per unit of its value.
  std::string baro_type = "fluid-pressure";
  double baro_scale = 1.0;
};

template <class M>
bool reached(const std::vector<M>& v, const ros::Time& t) {
  return !v.empty() && v.back().header.stamp >= t;
}

int run(const Options& o) {
  const sense::GridPlan plan = sense::read_grid_plan(o.grid);
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = plan.module_offset;
  const sense::OpenManipulatorX arm(geometry);
  const std::string bag = (std::filesystem::path(o.work_dir) /
                           ("tactile-sensing-" + std::to_string(::getpid()) + ".bag"))
                              .string();

  MessageLog log;
  SensorGates gates;
  GapTracker gaps(o.max_gap_s);
  double previous_done = 0.0;           // stamp of the last motion processed
  std::optional<double> waiting_since;  // wall time the oldest pending motion began to wait
  std::vector<double> imu_wall;         // arrival of each IMU message
  std::deque<std_msgs::Header> pending;
  std::map<std::pair<int, int>, nlohmann::json> published;
  std::uint64_t event_seq = 0;

  wait_for_master();
  ros::NodeHandle nh;
  ros::Publisher contact_pub = nh.advertise<geometry_msgs::PoseStamped>(Topics::contact, 1000);
  ros::Publisher events_pub = nh.advertise<std_msgs::String>(Topics::events, 1000, true);

  auto process = [&](const std_msgs::Header& done) {
    const double trigger_wall = wall_seconds();
    sense::ProbingResult result;
    bool any = false;
    if (!log.imu.empty()) try {
        log.write_bag(bag);
        const sense::Recording rec = sense::read_bag_recording(bag, bag_topics());
        result = sense::extract_contacts(
            rec, plan, [&arm](const Eigen::Vector4d& q) { return arm.forward(q).position; });
        any = true;
      } catch (const InputError& e) {
        ROS_INFO("tactile_sensing_node: no contacts yet (%s)", e.what());
      }
    std::filesystem::remove(bag);
    const double t_first = log.imu.empty() ? 0.0 : log.imu.front().header.stamp.toSec();
    nlohmann::json contacts = nlohmann::json::array();
    nlohmann::json changed = nlohmann::json::array();
    nlohmann::json latencies = nlohmann::json::array();
    const ros::Time now(done.stamp);
    for (const geom::Contact& c : result.contacts) {
      nlohmann::json j = contact_to_json(c);
      contacts.push_back(j);
      auto& old = published[{c.row, c.col}];
      if (old == j) continue;
      old = j;
      changed.push_back({c.row, c.col});
      contact_pub.publish(contact_to_pose(c, now));
      // Contact-to-published: from the arrival of the contact's first frame.
      for (const sense::CycleReport& cy : result.cycles) {
        if (cy.row != c.row || cy.col != c.col || cy.replaced) continue;
        const double t_abs = t_first + cy.t_contact;
        auto it = std::lower_bound(
            log.imu.begin(), log.imu.end(), t_abs,
            [](const sensor_msgs::Imu& m, double t) { return m.header.stamp.toSec() < t - 1e-9; });
        if (it != log.imu.end())
          latencies.push_back(wall_seconds() - imu_wall[it - log.imu.begin()]);
      }
    }
    if (any && !o.contacts_out.empty())
      geom::write_contact_list_csv(o.contacts_out, result.contacts);
    nlohmann::json event = {
        {"seq", event_seq++},
        {"motion_seq", done.seq},
        {"motion_status", done.frame_id},
        {"stamp", done.stamp.toSec()},
        {"contacts", contacts},
        {"changed", changed},
        {"cycles", result.cycles.size()},
        {"processing_s", wall_seconds() - trigger_wall},
        {"contact_to_published_s", latencies},
        {"rejected", gates.counts()},
        {"sensor_gaps", gaps_to_json(gaps.overlapping(previous_done, done.stamp.toSec()))}};
    previous_done = done.stamp.toSec();
    std_msgs::String msg;
    msg.data = event.dump();
    events_pub.publish(msg);
  };
  // The topics that have not reached stamp t yet.
  auto behind = [&](const ros::Time& t) {
    std::vector<std::string> topics;
    if (!reached(log.imu, t)) topics.push_back(Topics::imu);
    if (!reached(log.mag, t)) topics.push_back(Topics::mag);
    if (!reached(log.joints, t)) topics.push_back(Topics::joints);
    if (!reached(log.baro, t)) topics.push_back(Topics::baro);
    return topics;
  };
  auto try_process = [&] {
    while (!pending.empty()) {
      const ros::Time t = pending.front().stamp;
      const std::vector<std::string> missing = behind(t);
      if (!missing.empty() && !(log.imu.empty() && t.toSec() <= kSimulatedEpoch)) {
        if (!waiting_since) waiting_since = wall_seconds();
        const double waited = wall_seconds() - *waiting_since;
        if (waited < o.stall_s) return;
        // The plan has been paused long enough: go on without them, the motion flagged.
        // A topic never heard from is silent since the session began (its first IMU frame).
        const double session_start =
            log.imu.empty() ? t.toSec() : log.imu.front().header.stamp.toSec();
        for (const std::string& topic : missing) {
          gaps.mark_open(topic, std::max(previous_done, session_start), t.toSec());
          ROS_WARN(
              "tactile_sensing_node: %s has not reached the end of motion %u after %.1f s; "
              "processing without it (the motion is flagged for a retry)",
              topic.c_str(), pending.front().seq, waited);
        }
      }
      waiting_since.reset();
      const std_msgs::Header h = pending.front();
      pending.pop_front();
      process(h);
    }
  };
  // Every accepted message: a silence of its topic ends here?
  auto note = [&](const char* topic, const ros::Time& stamp) {
    if (const auto gap = gaps.on_message(topic, stamp.toSec())) {
      ROS_WARN(
          "tactile_sensing_node: %s was silent for %.2f s (stamps %.3f .. %.3f); the "
          "motions it overlaps are flagged for a retry",
          topic, gap->to - gap->from, gap->from - kSimulatedEpoch, gap->to - kSimulatedEpoch);
    }
  };

  auto on_baro = [&](sensor_msgs::FluidPressure m) {
    m.fluid_pressure *= o.baro_scale;
    if (!gates.baro.accept(m)) return;
    note(Topics::baro, m.header.stamp);
    log.baro.push_back(m);
    try_process();
  };
  // Unstamped Float32 counts: the k-th gets the k-th accepted IMU message's stamp (the
  // module sends one barometer reading per MARG sample from one loop), whichever of the
  // two streams arrives first; so the pairing does not depend on the arrival order.
  const bool float32 = o.baro_type == "float32";
  std::deque<float> unstamped;
  std::size_t stamped = 0;
  auto pair_baro = [&] {
    while (!unstamped.empty() && stamped < log.imu.size()) {
      sensor_msgs::FluidPressure p;
      p.header.stamp = log.imu[stamped++].header.stamp;
      p.header.frame_id = kSensorFrame;
      p.fluid_pressure = unstamped.front();
      unstamped.pop_front();
      on_baro(p);
    }
  };

  const uint32_t queue = 1000000;
  auto imu = nh.subscribe<sensor_msgs::Imu>(Topics::imu, queue, [&](const auto& m) {
    if (!gates.imu.accept(*m)) return;
    note(Topics::imu, m->header.stamp);
    log.imu.push_back(*m);
    imu_wall.push_back(wall_seconds());
    if (float32) pair_baro();
    try_process();
  });
  auto mag = nh.subscribe<sensor_msgs::MagneticField>(Topics::mag, queue, [&](const auto& m) {
    if (!gates.mag.accept(*m)) return;
    note(Topics::mag, m->header.stamp);
    log.mag.push_back(*m);
    try_process();
  });
  auto joints = nh.subscribe<sensor_msgs::JointState>(Topics::joints, queue, [&](const auto& m) {
    if (!gates.joints.accept(*m)) return;
    note(Topics::joints, m->header.stamp);
    log.joints.push_back(*m);
    try_process();
  });
  ros::Subscriber baro =
      float32 ? nh.subscribe<std_msgs::Float32>(Topics::baro, queue,
                                                [&](const std_msgs::Float32::ConstPtr& m) {
                                                  unstamped.push_back(m->data);
                                                  pair_baro();
                                                })
              : nh.subscribe<sensor_msgs::FluidPressure>(
                    Topics::baro, queue,
                    [&](const sensor_msgs::FluidPressure::ConstPtr& m) { on_baro(*m); });
  auto done = nh.subscribe<std_msgs::Header>(Topics::motion_done, 1000, [&](const auto& m) {
    pending.push_back(*m);
    try_process();
  });
  const MasterWatch watch(
      nh, {subscribing<sensor_msgs::Imu>(imu), subscribing<sensor_msgs::MagneticField>(mag),
           subscribing<sensor_msgs::JointState>(joints),
           float32 ? subscribing<std_msgs::Float32>(baro)
                   : subscribing<sensor_msgs::FluidPressure>(baro),
           subscribing<std_msgs::Header>(done), publishing<geometry_msgs::PoseStamped>(contact_pub),
           publishing<std_msgs::String>(events_pub)});
  // Checks the stalls when nothing arrives at all (a dead topic at the end of a motion).
  const ros::WallTimer stall_timer = nh.createWallTimer(
      ros::WallDuration(0.25), [&](const ros::WallTimerEvent&) { try_process(); });
  ros::spin();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return node_main(
      argc, argv, "tactile_sensing_node", "live contact detection", [&](CLI::App& app) {
        app.add_option("--grid", o.grid, "grid plan JSON")->required();
        app.add_option("--contacts-out", o.contacts_out, "contacts CSV, rewritten on each change");
        app.add_option("--work-dir", o.work_dir, "folder for the working bag")
            ->capture_default_str();
        app.add_option("--max-gap", o.max_gap_s,
                       "s between two stamps of a topic beyond which it counts as silent")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_option("--baro-type", o.baro_type,
                       "the barometer's messages: fluid-pressure (stamped) or float32 (counts; "
                       "the k-th gets the k-th IMU message's stamp)")
            ->check(CLI::IsMember({"fluid-pressure", "float32"}))
            ->capture_default_str();
        app.add_option("--baro-scale", o.baro_scale, "counts per unit of the barometer's value")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        app.add_option("--stall", o.stall_s,
                       "wall s to wait for a silent topic before a motion is processed without it")
            ->check(CLI::PositiveNumber)
            ->capture_default_str();
        return [&] { return run(o); };
      });
}
