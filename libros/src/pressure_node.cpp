// tactile_pressure_node: adjusts the waypoints of an exploratory trajectory live (thesis
// Sections 4.2.1-4.2.2, Eqs 4.23-4.24, Algorithms 2-3). For each waypoint p_i with its
// estimated normal N it aligns the tool with N as far as the 4-DoF arm allows, approaches
// along N, and then runs the controller (a saved policy on its Eigen path, or the tuned
// integral or proportional baseline) one control step per servo goal: it reads the
// observation the pressure env is trained on from the topics (joint efforts, the barometer,
// gravity in the tool frame from the measured joints, its own last command), commands
// pos = p_i + N * step * a, and stops when the barometer has been in the band for
// --settle readings in a row, left (0, 350) or after --max-steps. It logs every step, writes
// the adjusted poses pose_i (the `tactile trajectory adjust` format, "live": true) and
// publishes each as a PoseStamped. The waypoints come from a plan file or are planned on a
// live session's contacts. doc/ros.md, "Pressure node".
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "stream_gate.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/number_list.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/rl/policy.hpp"
#include "tactile/rl/pressure_baselines.hpp"
#include "tactile/rl/pressure_control_env.hpp"
#include "tactile/rl/trajectory_plan_file.hpp"
#include "tactile/rl/trajectory_planner.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/probing_simulator.hpp"

using namespace tactile;
using namespace tactile::ros_nodes;

namespace {

struct Options {
  std::string plan;      // a trajectory plan file, or ...
  std::string contacts;  // ... a session's contacts to plan on
  int count = 5;         // planned waypoints
  double spacing_mm = 10.0;
  std::string direction = "1,0";
  std::string start;   // X,Y (mm, base frame) of the first planned waypoint; empty: centred
  std::string policy;  // a `tactile rl train` directory, or ...
  std::string controller = "integral";  // ... a baseline (used when no --policy)
  double gain = 0.15;                   // integral: per 100 counts and step
  double bias = -0.5;                   // proportional
  double band_min = 150.0, band_max = 250.0;
  int settle = 3;
  int max_steps = 50;
  double step_mm = 5.0;       // Eq 4.24
  double period_s = 0.1;      // one control step: the servo goal's duration
  double approach_mm = 15.0;  // the approach starts this far out along N
  double module_offset = 0.0;
  std::string truth_surface;  // recorded in the plan file it writes, never used for control
  double timeout_s = 60.0;    // per servo goal, wall
  double grace_s = 0.5;       // wall s a sensor topic may lag a goal's end before it is silent
  double max_pause_s = 5.0;   // simulated s of holding for a silent topic before giving up
  std::string output;
};

// The controller and the env variant it was trained on (the observation, the command).
struct Controller {
  std::function<rl::Action(const rl::Obs&)> act;
  rl::PressureControlOptions env;
  nlohmann::json description;
};

Controller load_controller(const Options& o) {
  Controller c;
  c.env.step_mm = o.step_mm;
  if (o.policy.empty()) {
    if (o.controller == "integral") {
      rl::IntegralPressureController i;
      i.gain = o.gain;
      c.act = i;
      c.description = {{"kind", "integral"}, {"gain", i.gain}, {"target", i.target}};
    } else if (o.controller == "proportional") {
      rl::ProportionalPressureController p;
      p.bias = o.bias;
      p.gain = o.gain;
      c.act = p;
      c.description = {{"kind", "proportional"}, {"bias", p.bias}, {"gain", p.gain}};
    } else {
      throw InputError("--controller", "'" + o.controller + "' is not integral or proportional");
    }
    return c;
  }
  auto policy = std::make_shared<const rl::SavedPolicy>(rl::SavedPolicy::load(o.policy));
  rl::read_trained_env_variant(o.policy, c.env);
  const int expected = rl::pressure_observation_size(c.env);
  if (policy->observation_size() != expected || policy->action_size() != 1) {
    throw InputError(o.policy, "a policy for observations of size " +
                                   std::to_string(policy->observation_size()) + " and " +
                                   std::to_string(policy->action_size()) +
                                   " actions; the pressure node gives " + std::to_string(expected) +
                                   " and takes 1");
  }
  c.act = [policy](const rl::Obs& obs) { return policy->act(obs); };
  c.description = {{"kind", "policy"}, {"policy", o.policy}, {"incremental", c.env.incremental}};
  return c;
}

// "X,Y" as two finite numbers; throws InputError(option, ...) otherwise.
Eigen::Vector2d parse_xy(const std::string& text, const char* option) {
  const std::vector<double> v = geom::parse_number_list(text, option);
  if (v.size() != 2) throw InputError(option, "'" + text + "' is not X,Y");
  return {v[0], v[1]};
}

// The waypoints: the plan file's, or planned on the contacts' Hermite reconstruction.
rl::TrajectoryPlanFile waypoints(const Options& o, const std::string& plan_out) {
  if (o.plan.empty() == o.contacts.empty()) {
    throw InputError("tactile_pressure_node", "give either --plan FILE or --contacts CSV");
  }
  if (!o.plan.empty()) return rl::read_trajectory_plan(o.plan);
  const std::vector<geom::Contact> contacts = geom::read_contact_list_csv(o.contacts);
  geom::PatchGridOptions grid;
  grid.method = geom::PatchMethod::Hermite;
  const geom::PatchGrid estimate(geom::assemble_contact_grid(contacts, o.contacts), grid);
  rl::TrajectoryPlanOptions plan;
  plan.count = o.count;
  plan.spacing_mm = o.spacing_mm;
  plan.direction_xy = parse_xy(o.direction, "--direction");
  if (!o.start.empty()) plan.start_xy = parse_xy(o.start, "--start");
  plan.arm.module_offset_mm = o.module_offset;
  plan.validate();
  const std::vector<rl::PlannedWaypoint> planned = rl::plan_trajectory(estimate, plan);
  nlohmann::json truth = {{"module_offset_mm", o.module_offset}};
  if (!o.truth_surface.empty()) truth["reference"] = o.truth_surface;
  const nlohmann::json source = {{"contacts", o.contacts}, {"method", "hermite"}};
  std::filesystem::create_directories(std::filesystem::path(plan_out).parent_path());
  rl::write_trajectory_plan(plan_out, planned, plan, truth.dump(), source.dump());
  rl::TrajectoryPlanFile file;
  file.module_offset_mm = o.module_offset;
  file.truth_reference = o.truth_surface;
  for (const rl::PlannedWaypoint& w : planned) {
    file.points.push_back(w.on_estimate.point);
    file.normals.push_back(w.on_estimate.normal);
  }
  return file;
}

// The state of the arm when a servo goal has ended: the sensor messages of its last frame.
struct Reading {
  Eigen::Vector4d joints = Eigen::Vector4d::Zero();
  Eigen::Vector4d efforts = Eigen::Vector4d::Zero();
  double baro = 0.0;
  ros::Time stamp;
  // Both topics reached the goal's end; else the topic that did not (a silent stream).
  bool complete = true;
  std::string missing;
};

class Arm {
 public:
  Arm(ros::NodeHandle& nh, double timeout_s, double grace_s)
      : timeout_s_(timeout_s),
        grace_s_(grace_s),
        goal_(nh.advertise<trajectory_msgs::JointTrajectory>(Topics::servo, 10)),
        joints_sub_(nh.subscribe<sensor_msgs::JointState>(
            Topics::joints, 1000,
            [this](const sensor_msgs::JointState::ConstPtr& m) {
              if (gates_.joints.accept(*m) && m->position.size() >= 4 && m->effort.size() >= 4)
                joints_ = *m;
            })),
        baro_sub_(nh.subscribe<sensor_msgs::FluidPressure>(
            Topics::baro, 1000,
            [this](const sensor_msgs::FluidPressure::ConstPtr& m) {
              if (gates_.baro.accept(*m)) baro_ = *m;
            })),
        done_sub_(nh.subscribe<std_msgs::Header>(
            Topics::servo_done, 100,
            [this](const std_msgs::Header::ConstPtr& h) { done_.push_back(*h); })) {}

  std::vector<Registration> registrations() {
    return {publishing<trajectory_msgs::JointTrajectory>(goal_),
            subscribing<sensor_msgs::JointState>(joints_sub_),
            subscribing<sensor_msgs::FluidPressure>(baro_sub_),
            subscribing<std_msgs::Header>(done_sub_)};
  }

  void wait_for_robot() {
    if (!wait_for(
            [&] {
              return goal_.getNumSubscribers() > 0 && done_sub_.getNumPublishers() > 0 &&
                     joints_sub_.getNumPublishers() > 0 && baro_sub_.getNumPublishers() > 0;
            },
            timeout_s_)) {
      throw InputError("ROS", std::string("no robot on ") + Topics::servo + " within " +
                                  std::to_string(timeout_s_) + " s");
    }
  }

  // Sends the servo path and waits for its end and for both sensor topics to reach it.
  Reading move(const std::vector<Eigen::Vector4d>& points, const std::vector<double>& times) {
    goal_.publish(joint_trajectory(points, times));
    const std_msgs::Header done = take_motion_end(done_, timeout_s_, "a servo goal");
    // A topic that has not reached the goal's end within the grace is silent: the reading
    // is incomplete (the caller holds the pose until it is back).
    Reading r;
    wait_for([&] { return joints_.header.stamp >= done.stamp && baro_.header.stamp >= done.stamp; },
             grace_s_);
    if (joints_.header.stamp < done.stamp || baro_.header.stamp < done.stamp) {
      r.complete = false;
      r.missing = joints_.header.stamp < done.stamp ? Topics::joints : Topics::baro;
    }
    for (int i = 0; i < 4; ++i) {
      r.joints[i] = joints_.position[static_cast<std::size_t>(i)];
      r.efforts[i] = joints_.effort[static_cast<std::size_t>(i)];
    }
    r.baro = baro_.fluid_pressure;
    r.stamp = done.stamp;
    return r;
  }

  nlohmann::json rejected() const { return gates_.counts(); }

 private:
  double timeout_s_;
  double grace_s_;
  SensorGates gates_;
  sensor_msgs::JointState joints_;
  sensor_msgs::FluidPressure baro_;
  std::deque<std_msgs::Header> done_;
  ros::Publisher goal_;
  ros::Subscriber joints_sub_, baro_sub_, done_sub_;
};

// Median and p99 of a latency series (0 when empty).
nlohmann::json median_p99(const std::vector<double>& v, const std::string& name) {
  const eval::DistanceStats s = eval::compute_stats(v);
  return {{name + "_median", v.empty() ? 0.0 : s.p50}, {name + "_p99", v.empty() ? 0.0 : s.p99}};
}

// Seconds for a joint-space move at a gentle 0.5 rad/s on the joint that moves most.
double move_time(const Eigen::Vector4d& from, const Eigen::Vector4d& to) {
  return std::max(0.3, (to - from).cwiseAbs().maxCoeff() / 0.5);
}

// One waypoint after another (Algorithms 2-3): approach, control steps until the band
// holds, retreat. Keeps the latencies of every step.
class WaypointAdjuster {
 public:
  WaypointAdjuster(const Options& o, const Controller& controller,
                   const sense::OmxGeometry& geometry, Arm& robot)
      : o_(o), controller_(controller), geometry_(geometry), arm_(geometry), robot_(robot) {}

  // The waypoint's record in adjusted.json.
  nlohmann::json adjust(std::size_t k, const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
    const Eigen::Vector3d n = normal.normalized();
    const double pitch = rl::aligning_pitch(p, n, geometry_);
    auto pose_at = [&](double offset_mm) { return arm_.inverse(p + n * offset_mm, pitch).joints; };
    Eigen::Vector4d above, on;
    try {
      above = pose_at(o_.approach_mm);
      on = pose_at(0.0);
    } catch (const InputError& e) {
      return {{"index", k}, {"adjusted", false}, {"reason", e.what()}};
    }
    // Algorithm 2: to the waypoint along its normal, the arm standing at p_i.
    const double t_above = at_ ? move_time(*at_, above) : 0.5;
    paused_ = 0;
    Reading r = read_at(k, on, robot_.move({above, on}, {t_above, t_above + move_time(above, on)}));
    double command = 0.0;
    int steps = 0, in_band = 0;
    std::string end = "step cap";
    nlohmann::json log = nlohmann::json::array();
    while (steps < o_.max_steps && r.complete && ros::ok()) {
      // The env's observation; gravity in the tool frame of the measured joints' pose.
      const double a = act(rl::pressure_observation(
          r.efforts, r.baro, arm_.forward(r.joints).rotation, command, controller_.env));
      // Eq 4.24 (the incremental variant moves from the last command, within two steps).
      command = controller_.env.incremental
                    ? std::clamp(command + o_.step_mm * a, -2.0 * o_.step_mm, 2.0 * o_.step_mm)
                    : o_.step_mm * a;
      const double sent = wall_seconds();
      r = robot_.move({pose_at(command)}, {o_.period_s});
      step_wall_s_.push_back(wall_seconds() - sent);
      r = read_at(k, pose_at(command), r);
      if (!r.complete) break;
      ++steps;
      log.push_back({{"t", r.stamp.toSec() - kSimulatedEpoch},
                     {"action", a},
                     {"offset_mm", command},
                     {"baro", r.baro}});
      if (rl::pressure_terminal(r.baro)) {
        end = "terminated";
        break;
      }
      in_band = r.baro >= o_.band_min && r.baro <= o_.band_max ? in_band + 1 : 0;
      if (in_band >= o_.settle) {
        end = "settled";
        break;
      }
    }
    if (!r.complete) {
      end = "sensor lost";
      ROS_WARN("tactile_pressure_node: %s stayed silent for %.1f s; waypoint %zu given up",
               r.missing.c_str(), o_.max_pause_s, k);
    }
    ROS_INFO("tactile_pressure_node: waypoint %zu %s after %d steps at %.1f counts", k, end.c_str(),
             steps, r.baro);
    last_ = r;
    // Back out along the normal before the next waypoint.
    robot_.move({above}, {move_time(r.joints, above)});
    at_ = above;
    const sense::ToolPose tool = arm_.forward(r.joints);
    const Eigen::Vector3d axis = sense::module_axes(tool).col(2);
    return {{"index", k},
            {"adjusted", true},
            {"end", end},
            {"success", end == "settled"},
            {"steps", steps},
            {"paused_steps", paused_},
            {"offset_mm", command},
            {"baro", r.baro},
            {"position", {tool.position.x(), tool.position.y(), tool.position.z()}},
            {"pose_i", {r.joints[0], r.joints[1], r.joints[2], r.joints[3]}},
            {"pitch_rad", pitch},
            {"residual_tilt_deg", std::acos(std::clamp(axis.dot(n), -1.0, 1.0)) * 180.0 / M_PI},
            {"log", log}};
  }

  const Reading& last_reading() const { return last_; }
  nlohmann::json latency() const {
    nlohmann::json j = median_p99(act_us_, "act_us");
    j.update(median_p99(step_wall_s_, "step_wall_s"));
    j["what"] =
        "act: the controller's evaluation per step; step_wall: goal sent to its last frame's "
        "sensor messages received (the robot's motion at --speed included)";
    return j;
  }

 private:
  // The controller's action in [-1, 1], timed.
  double act(const rl::Obs& obs) {
    const auto t0 = std::chrono::steady_clock::now();
    const double a = std::clamp(controller_.act(obs)(0), -1.0, 1.0);
    act_us_.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    return a;
  }

  // A silent sensor topic pauses the plan: the arm holds the pose (the same goal again)
  // until both topics are back, for at most --max-pause.
  Reading read_at(std::size_t k, const Eigen::Vector4d& q, Reading r) {
    while (!r.complete && paused_ * o_.period_s < o_.max_pause_s && ros::ok()) {
      ROS_WARN_THROTTLE(1.0, "tactile_pressure_node: %s is silent; holding waypoint %zu",
                        r.missing.c_str(), k);
      ++paused_;
      r = robot_.move({q}, {o_.period_s});
    }
    return r;
  }

  const Options& o_;
  const Controller& controller_;
  sense::OmxGeometry geometry_;
  sense::OpenManipulatorX arm_;
  Arm& robot_;
  std::optional<Eigen::Vector4d> at_;  // the arm's joints after the last waypoint
  int paused_ = 0;                     // holds of the current waypoint
  Reading last_;
  std::vector<double> act_us_, step_wall_s_;
};

int run(const Options& o) {
  if (!(o.band_min < o.band_max) || o.settle < 1 || o.max_steps < o.settle || !(o.step_mm > 0.0) ||
      !(o.period_s > 0.0)) {
    throw InputError("tactile_pressure_node",
                     "needs band min < max, 1 <= --settle <= --max-steps, a positive step and "
                     "period");
  }
  const Controller controller = load_controller(o);
  const std::filesystem::path dir(o.output);  // created once there is something to write
  const rl::TrajectoryPlanFile plan = waypoints(o, (dir / "trajectory_plan.json").string());
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = o.module_offset;

  wait_for_master();
  ros::NodeHandle nh;
  Arm robot(nh, o.timeout_s, o.grace_s);
  ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>(Topics::adjusted, 100);
  ros::Publisher log_pub = nh.advertise<std_msgs::String>(Topics::adjustment, 100, true);
  std::vector<Registration> topics = robot.registrations();
  topics.push_back(publishing<geometry_msgs::PoseStamped>(pose_pub));
  topics.push_back(publishing<std_msgs::String>(log_pub));
  const MasterWatch watch(nh, topics);
  robot.wait_for_robot();

  WaypointAdjuster adjuster(o, controller, geometry, robot);
  nlohmann::json out = nlohmann::json::array();
  int settled = 0, total_paused = 0;
  double total_steps = 0.0;
  const double start = wall_seconds();
  for (std::size_t k = 0; k < plan.points.size() && ros::ok(); ++k) {
    const nlohmann::json w = adjuster.adjust(k, plan.points[k], plan.normals[k]);
    out.push_back(w);
    if (!w.at("adjusted")) continue;
    settled += w.at("success").get<bool>();
    total_steps += w.at("steps").get<int>();
    total_paused += w.at("paused_steps").get<int>();
    std_msgs::String msg;
    msg.data = w.dump();
    log_pub.publish(msg);
    if (w.at("success")) {
      geom::Contact c;
      c.position = Eigen::Vector3d(w.at("position")[0], w.at("position")[1], w.at("position")[2]);
      c.normal = plan.normals[k].normalized();
      pose_pub.publish(contact_to_pose(c, adjuster.last_reading().stamp));
    }
  }
  const std::size_t adjusted =
      std::count_if(out.begin(), out.end(), [](const auto& w) { return w.at("adjusted"); });
  const nlohmann::json report = {
      {"format", rl::kAdjustedTrajectoryFormat},
      {"version", 1},
      {"live", true},
      {"plan", o.plan.empty() ? (dir / "trajectory_plan.json").string() : o.plan},
      {"controller", controller.description},
      {"band", {o.band_min, o.band_max}},
      {"settle_readings", o.settle},
      {"max_steps", o.max_steps},
      {"control_period_s", o.period_s},
      {"summary",
       {{"waypoints", plan.points.size()},
        {"adjusted", adjusted},
        {"settled", settled},
        {"mean_steps", adjusted == 0 ? 0.0 : total_steps / adjusted},
        {"paused_steps", total_paused}}},
      {"latency", adjuster.latency()},
      {"rejected_messages", robot.rejected()},
      {"wall_s", wall_seconds() - start},
      {"waypoints", out}};
  std::filesystem::create_directories(dir);
  geom::write_file_atomically((dir / "adjusted.json").string(),
                              [&](std::ostream& s) { s << report.dump(2) << "\n"; });
  std::printf("%d of %zu waypoints settled in the band (%zu adjusted) -> %s\n", settled,
              plan.points.size(), adjusted, (dir / "adjusted.json").c_str());
  ros::WallDuration(0.2).sleep();  // the latched log goes out to present subscribers
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return node_main(
      argc, argv, "tactile_pressure_node", "adjust a trajectory's waypoints live (Eq 4.24)",
      [&](CLI::App& app) {
        app.add_option("--plan", o.plan, "trajectory plan JSON (tactile trajectory plan)");
        app.add_option("--contacts", o.contacts, "or plan on these contacts (a session's CSV)");
        app.add_option("--count", o.count, "waypoints to plan")->capture_default_str();
        app.add_option("--waypoint-spacing", o.spacing_mm, "mm between planned waypoints")
            ->capture_default_str();
        app.add_option("--direction", o.direction, "DX,DY of the planned trajectory")
            ->capture_default_str();
        app.add_option("--start", o.start,
                       "X,Y (mm) of the first planned waypoint (default: centred)");
        app.add_option("--policy", o.policy, "a saved policy directory (tactile rl train)");
        app.add_option("--controller", o.controller, "without --policy: integral or proportional")
            ->capture_default_str();
        app.add_option("--gain", o.gain, "the baseline's gain per 100 counts")
            ->capture_default_str();
        app.add_option("--bias", o.bias, "the proportional baseline's a0")->capture_default_str();
        app.add_option("--band-min", o.band_min, "counts")->capture_default_str();
        app.add_option("--band-max", o.band_max, "counts")->capture_default_str();
        app.add_option("--settle", o.settle, "readings in the band that end a waypoint")
            ->capture_default_str();
        app.add_option("--max-steps", o.max_steps, "control steps per waypoint")
            ->capture_default_str();
        app.add_option("--step", o.step_mm, "mm, Eq 4.24's step")->capture_default_str();
        app.add_option("--period", o.period_s, "s per control step (the servo goal's duration)")
            ->capture_default_str();
        app.add_option("--approach", o.approach_mm, "mm out along the normal before a waypoint")
            ->capture_default_str();
        app.add_option("--module-offset", o.module_offset, "mm")->capture_default_str();
        app.add_option("--truth-surface", o.truth_surface,
                       "the reference surface a simulated robot stands for: named in the plan it "
                       "writes (for `tactile trajectory adjust`), never used for control");
        app.add_option("--timeout", o.timeout_s, "s per servo goal (wall)")->capture_default_str();
        app.add_option("--grace", o.grace_s,
                       "wall s a sensor topic may lag a goal's end before it counts as silent")
            ->capture_default_str();
        app.add_option("--max-pause", o.max_pause_s,
                       "s of holding a waypoint for a silent topic before giving it up")
            ->capture_default_str();
        app.add_option("-o,--output", o.output, "output folder (adjusted.json)")->required();
        return [&] { return run(o); };
      });
}
