// tactile_sim_robot: the probing simulator (sense::ProbingSession: the OMX arm, the
// compliant module, the MARG and barometer models) behind the robot's topics. Each
// JointTrajectory goal names a grid point (its last point's forward kinematics, x and y);
// the simulated arm then moves there at hover height, descends, stops on the barometer
// trigger after the controller's latency, holds and retreats, publishing every frame at the
// simulator's rate (scaled by --speed), and finally a std_msgs/Header on motion_done whose
// stamp is the motion's last frame and whose frame_id is "ok" or "error: ...". A goal on
// the servo topic (the pressure node's) is followed as it is, point by point at its
// time_from_start, pressing wherever it goes (ProbingSession::follow), and answered on
// servo_done the same way; one on the slide topic (the sliding node's) runs the sliding
// simulator through its poses (sense::simulate_sliding) and is answered on slide_done. For
// the robustness tests it can send bad messages (--inject-faults) or leave a topic silent
// (--drop-topic). doc/ros.md.
#include <std_msgs/Float32.h>
#include <std_msgs/Header.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <condition_variable>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/probing_simulator.hpp"
#include "tactile/sense/sliding_simulator.hpp"

using namespace tactile;
using namespace tactile::ros_nodes;

namespace {

struct Options {
  std::string surface;
  std::string mesh;
  double at_x = 150.0, at_y = 0.0;
  double module_offset = 0.0;
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> device_seed;  // the sliding module's constants (default: seed)
  double speed = 1.0;                        // simulated s per wall s; 0 = as fast as possible
  int subscribers = 1;
  double wait_s = 120.0;
  int inject_faults = 0;      // every N-th frame also sends a NaN IMU and a stale barometer message
  bool baro_float32 = false;  // --baro-float32: unstamped std_msgs/Float32 counts
  std::string drop_topic;     // a sensor topic left silent (a driver hanging, a cable) ...
  double drop_at = 0.0;       // ... from this simulated time (s since the first frame)
  double drop_for = 1.0;      // ... for this long
};

// Whether --drop-topic silences `topic` at simulated time t.
bool silenced(const Options& o, const char* topic, double t) {
  return o.drop_topic == topic && t >= o.drop_at && t < o.drop_at + o.drop_for;
}

// The faults of --inject-faults: an IMU message with a NaN acceleration at the frame's
// stamp and a barometer message stamped one frame late (a flaky driver, a reordering
// transport). The nodes' gates must drop both and count them.
void publish_faults(const sense::SensorFrame& f, const ros::Time& stamp, const ros::Time& previous,
                    ros::Publisher& imu, ros::Publisher& baro, bool stamped_baro) {
  sensor_msgs::Imu bad = to_imu(f, stamp);
  bad.linear_acceleration.x = std::numeric_limits<double>::quiet_NaN();
  imu.publish(bad);
  if (stamped_baro) baro.publish(to_baro(f, previous));  // a Float32 has no stamp to spoil
}

// Point k of a trajectory as joints 1..4, by the message's joint names.
Eigen::Vector4d point_joints(const trajectory_msgs::JointTrajectory& goal, std::size_t k) {
  const auto& point = goal.points.at(k);
  if (point.positions.size() != goal.joint_names.size()) {
    throw InputError("joint goal", "positions and joint_names differ in size");
  }
  Eigen::Vector4d q;
  for (int i = 0; i < 4; ++i) {
    const std::string name = "joint" + std::to_string(i + 1);
    bool found = false;
    for (std::size_t j = 0; j < goal.joint_names.size(); ++j) {
      if (goal.joint_names[j] == name) {
        q[i] = point.positions[j];
        found = true;
      }
    }
    if (!found) throw InputError("joint goal", "no " + name);
    if (!std::isfinite(q[i])) throw InputError("joint goal", name + " is not finite");
  }
  return q;
}

Eigen::Vector4d goal_joints(const trajectory_msgs::JointTrajectory& goal) {
  if (goal.points.empty()) throw InputError("joint goal", "a trajectory without points");
  return point_joints(goal, goal.points.size() - 1);
}

// A servo trajectory: every point's joints and time_from_start, followed as they are.
void follow_servo(const trajectory_msgs::JointTrajectory& goal, sense::ProbingSession& session) {
  std::vector<Eigen::Vector4d> points;
  std::vector<double> times;
  for (std::size_t k = 0; k < goal.points.size(); ++k) {
    points.push_back(point_joints(goal, k));
    times.push_back(goal.points[k].time_from_start.toSec());
  }
  session.follow(points, times);
}

// What a goal asks for, by the topic it came on: a probing motion (stop on contact), a
// servo path, or a slide.
enum class GoalKind { probe, servo, slide };

struct Goal {
  trajectory_msgs::JointTrajectory trajectory;
  GoalKind kind = GoalKind::probe;
};

// A slide through the trajectory's poses: the sliding simulator on the named surface (its
// texture's stick-slip, the arm's drag, the MARG at 120 Hz), its frames placed after the
// session's last one (t_after, s). The noise comes from --seed, the module's constants from
// --device-seed (a texture model transfers only to the module it was trained on).
std::vector<sense::SensorFrame> slide_frames(const trajectory_msgs::JointTrajectory& goal,
                                             const Options& o, double t_after) {
  if (o.surface.empty()) throw InputError("slide", "the sliding simulator needs --surface");
  sense::SlidingTrajectory path;
  path.name = "live";
  for (std::size_t k = 0; k < goal.points.size(); ++k) {
    path.joint_waypoints.push_back(point_joints(goal, k));
  }
  sense::SlidingSimulationOptions sim;
  sim.centre_xy_mm = {o.at_x, o.at_y};
  sim.arm.module_offset_mm = o.module_offset;
  sim.seed = sim.reconstruction_seed = o.seed;
  sim.device_seed = o.device_seed.value_or(o.seed);
  std::vector<sense::SensorFrame> frames =
      sense::simulate_sliding(o.surface, path, sim).recording.frames;
  const double dt = 1.0 / sim.motion.rate_hz;
  for (sense::SensorFrame& f : frames) f.t += t_after + dt;
  return frames;
}

int run(const Options& o) {
  if (!o.drop_topic.empty() && o.drop_topic != Topics::imu && o.drop_topic != Topics::mag &&
      o.drop_topic != Topics::joints && o.drop_topic != Topics::baro) {
    throw InputError("--drop-topic", "'" + o.drop_topic + "' is not one of " + Topics::imu + ", " +
                                         Topics::mag + ", " + Topics::joints + ", " + Topics::baro);
  }
  geom::Mesh mesh;
  if (o.mesh.empty() == o.surface.empty()) {
    throw InputError("tactile_sim_robot", "give either --surface NAME or --mesh FILE");
  }
  mesh = o.mesh.empty() ? geom::make_reference_surface(o.surface) : geom::read_mesh(o.mesh);
  sense::SurfacePlacement placement;
  placement.centre_xy_mm = {o.at_x, o.at_y};
  mesh = sense::place_on_table(mesh, placement);
  sense::ProbingSimulationOptions sim;
  sim.seed = o.seed;
  sense::ProbingSession session(mesh, o.module_offset, sim);
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = o.module_offset;
  const sense::OpenManipulatorX arm(geometry);
  const bool efforts = true;

  wait_for_master();
  ros::NodeHandle nh;
  const uint32_t queue = 1000000;
  ros::Publisher imu = nh.advertise<sensor_msgs::Imu>(Topics::imu, queue);
  ros::Publisher mag = nh.advertise<sensor_msgs::MagneticField>(Topics::mag, queue);
  ros::Publisher joints = nh.advertise<sensor_msgs::JointState>(Topics::joints, queue);
  ros::Publisher baro = o.baro_float32
                            ? nh.advertise<std_msgs::Float32>(Topics::baro, queue)
                            : nh.advertise<sensor_msgs::FluidPressure>(Topics::baro, queue);
  ros::Publisher done = nh.advertise<std_msgs::Header>(Topics::motion_done, 100);
  ros::Publisher servo_done = nh.advertise<std_msgs::Header>(Topics::servo_done, 100);
  ros::Publisher slide_done = nh.advertise<std_msgs::Header>(Topics::slide_done, 100);
  auto done_of = [&](GoalKind kind) -> ros::Publisher& {
    return kind == GoalKind::probe ? done : kind == GoalKind::servo ? servo_done : slide_done;
  };

  std::mutex mutex;
  std::condition_variable cv;
  std::deque<Goal> goals;
  auto queue_goal = [&](const trajectory_msgs::JointTrajectory& g, GoalKind kind) {
    std::lock_guard<std::mutex> lock(mutex);
    goals.push_back({g, kind});
    cv.notify_one();
  };
  auto subscribe = [&](const char* topic, GoalKind kind) {
    return nh.subscribe<trajectory_msgs::JointTrajectory>(
        topic, 100,
        [&, kind](const trajectory_msgs::JointTrajectory::ConstPtr& g) { queue_goal(*g, kind); });
  };
  auto sub = subscribe(Topics::goal, GoalKind::probe);
  auto servo_sub = subscribe(Topics::servo, GoalKind::servo);
  auto slide_sub = subscribe(Topics::slide, GoalKind::slide);
  const MasterWatch watch(
      nh,
      {publishing<sensor_msgs::Imu>(imu), publishing<sensor_msgs::MagneticField>(mag),
       publishing<sensor_msgs::JointState>(joints),
       o.baro_float32 ? publishing<std_msgs::Float32>(baro)
                      : publishing<sensor_msgs::FluidPressure>(baro),
       publishing<std_msgs::Header>(done), publishing<std_msgs::Header>(servo_done),
       publishing<std_msgs::Header>(slide_done), subscribing<trajectory_msgs::JointTrajectory>(sub),
       subscribing<trajectory_msgs::JointTrajectory>(servo_sub),
       subscribing<trajectory_msgs::JointTrajectory>(slide_sub)});
  ros::AsyncSpinner spinner(1);
  spinner.start();

  std::size_t published = 0;  // frames of the probing session sent so far
  std::size_t sent = 0;       // frames sent in all
  // Simulated s added to the probing session's clock: the slides in between (they come
  // from another simulator whose frames start at 0).
  double shift = 0.0;
  ros::Time last_stamp(kSimulatedEpoch);
  std::uint32_t seq = 0;
  // Publishes frames in real time x --speed, each at its stamp (t + shift).
  auto publish = [&](const std::vector<sense::SensorFrame>& frames, std::size_t from,
                     double shift_s, bool with_efforts) {
    // Paced from the last frame sent: a motion's first frame comes one frame period after
    // the goal, as from a servo that starts moving on the next cycle (the very first frame
    // at once).
    const double wall0 = wall_seconds();
    const double t0 = sent > 0 ? last_stamp.toSec() - kSimulatedEpoch
                               : (from < frames.size() ? frames[from].t + shift_s : 0.0);
    for (std::size_t i = from; i < frames.size() && ros::ok(); ++i, ++sent) {
      const sense::SensorFrame& f = frames[i];
      const double t = f.t + shift_s;
      if (o.speed > 0.0) {
        const double wait = wall0 + (t - t0) / o.speed - wall_seconds();
        if (wait > 0.0) ros::WallDuration(wait).sleep();
      }
      const ros::Time stamp(kSimulatedEpoch + t);
      if (!silenced(o, Topics::imu, t)) imu.publish(to_imu(f, stamp));
      if (!silenced(o, Topics::mag, t)) mag.publish(to_mag(f, stamp));
      if (!silenced(o, Topics::joints, t)) joints.publish(to_joints(f, stamp, with_efforts));
      if (!silenced(o, Topics::baro, t)) {
        if (o.baro_float32) {
          std_msgs::Float32 counts;
          counts.data = static_cast<float>(f.baro);
          baro.publish(counts);
        } else {
          baro.publish(to_baro(f, stamp));
        }
      }
      if (o.inject_faults > 0 && sent > 0 && sent % o.inject_faults == 0) {
        publish_faults(f, stamp, last_stamp, imu, baro, !o.baro_float32);
      }
      last_stamp = stamp;
    }
  };
  while (ros::ok()) {
    Goal goal;
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return !goals.empty(); });
      if (goals.empty()) continue;
      goal = goals.front();
      goals.pop_front();
    }
    // A probing motion's frames reach every sensing subscriber (the sensing node, the
    // recorder) before anything is published; every goal's end reaches its node.
    const auto subscribers =
        static_cast<uint32_t>(goal.kind == GoalKind::probe ? o.subscribers : 0);
    const double end = wall_seconds() + o.wait_s;
    while (ros::ok() && wall_seconds() < end &&
           (imu.getNumSubscribers() < subscribers || mag.getNumSubscribers() < subscribers ||
            joints.getNumSubscribers() < subscribers || baro.getNumSubscribers() < subscribers ||
            done_of(goal.kind).getNumSubscribers() < 1)) {
      ros::WallDuration(0.01).sleep();
    }
    std::string status = "ok";
    std::vector<sense::SensorFrame> slide;
    try {
      if (goal.kind == GoalKind::slide) {
        slide = slide_frames(goal.trajectory, o, last_stamp.toSec() - kSimulatedEpoch);
      } else if (goal.kind == GoalKind::servo) {
        follow_servo(goal.trajectory, session);
      } else {
        const Eigen::Vector3d target = arm.forward(goal_joints(goal.trajectory)).position;
        session.probe(target.head<2>());
      }
    } catch (const InputError& e) {
      status = std::string("error: ") + e.what();
      ROS_WARN("tactile_sim_robot: %s", status.c_str());
    }
    if (goal.kind == GoalKind::slide) {
      // The sliding simulator models no efforts: its joint states carry none.
      publish(slide, 0, 0.0, false);
      if (!slide.empty()) {
        const double dt = slide.size() > 1 ? slide[1].t - slide[0].t : 0.01;
        const auto& frames = session.simulation().recording.frames;
        const double session_t = frames.empty() ? 0.0 : frames.back().t;
        shift = slide.back().t + dt - session_t;  // the session goes on after the slide
      }
    } else {
      const auto& frames = session.simulation().recording.frames;
      publish(frames, published, shift, efforts);
      published = frames.size();
    }
    std_msgs::Header h;
    h.seq = seq++;
    h.stamp = last_stamp;
    h.frame_id = status;
    done_of(goal.kind).publish(h);
  }
  spinner.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return node_main(
      argc, argv, "tactile_sim_robot", "the simulated OMX arm and tactile module over ROS",
      [&](CLI::App& app) {
        app.add_option("--surface", o.surface, "reference surface (tactile make-surface --list)");
        app.add_option("--mesh", o.mesh, "or a ground-truth mesh (mm)");
        app.add_option("--at-x", o.at_x, "mm: the footprint's centre, base x")
            ->capture_default_str();
        app.add_option("--at-y", o.at_y, "mm: base y")->capture_default_str();
        app.add_option("--module-offset", o.module_offset, "mm")->capture_default_str();
        app.add_option("--seed", o.seed, "seed of the sensor models")->capture_default_str();
        app.add_option(
            "--device-seed", o.device_seed,
            "seed of the sliding module's constants (MARG biases, iron; default --seed): "
            "texture collect's --device-seed");
        app.add_option("--speed", o.speed, "simulated s per wall s (0: as fast as possible)")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
        app.add_option("--subscribers", o.subscribers,
                       "wait for this many subscribers on every sensor topic first")
            ->capture_default_str();
        app.add_option("--wait", o.wait_s, "s to wait for them")->capture_default_str();
        app.add_flag("--baro-float32", o.baro_float32,
                     "publish the barometer as unstamped std_msgs/Float32 counts");
        app.add_option("--inject-faults", o.inject_faults,
                       "every N-th frame also publish a NaN IMU and an out-of-order barometer "
                       "message (robustness tests; 0: none)")
            ->check(CLI::Range(0, 1000000))
            ->capture_default_str();
        app.add_option("--drop-topic", o.drop_topic,
                       "leave this sensor topic silent for a while (robustness tests)");
        app.add_option("--drop-at", o.drop_at, "simulated s since the first frame")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
        app.add_option("--drop-for", o.drop_for, "simulated s")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
        return [&] { return run(o); };
      });
}
