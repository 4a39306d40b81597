// tactile_sliding_node: slides the module through a trajectory's adjusted poses and
// recognises the texture on the way (thesis Sections 4.3.2-4.3.5, Figure 4.23 step 3). It
// reads the poses pose_i of the waypoints that settled (an `adjusted.json` of the pressure
// node or of `tactile trajectory adjust`), brings the arm onto the first one along its tool
// axis (servo topic), sends the poses as one slide (slide topic), and streams every frame
// it receives (IMU, magnetometer, barometer, joints, matched by stamp) through the texture
// classifier: libclassify's TextureStream, the logic of `tactile texture classify --stdin`.
// Each completed window's class probabilities go out on /tactile/texture as JSON and into
// texture.csv; slide.csv holds the frames, sliding.json sums the run up. doc/ros.md, "Sliding
// node".
#include <ros/callback_queue.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <deque>
#include <filesystem>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "stream_gate.hpp"
#include "tactile/classify/series.hpp"
#include "tactile/classify/texture_stream.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/rl/trajectory_plan_file.hpp"
#include "tactile/sense/omx_kinematics.hpp"
#include "tactile/sense/probing_simulator.hpp"

using namespace tactile;
using namespace tactile::ros_nodes;

namespace {

struct Options {
  std::string adjusted;
  std::string model;
  int stride = 0;               // windows: the model's stride when 0
  double speed_mm_per_s = 6.0;  // the thesis' sliding speed (the sliding simulator's)
  double approach_mm = 15.0;
  double module_offset = 0.0;
  double timeout_s = 120.0;
  double grace_s = 1.0;  // wall s without a frame after the slide's end before it stops
  std::string output;
};

// The frame columns the node gives the classifier (doc/formats.md's recording names).
std::vector<std::string> frame_columns() {
  std::vector<std::string> c = classify::marg_baro_channels();
  c.insert(c.end(), {"j1", "j2", "j3", "j4"});
  return c;
}

// Sensor messages by topic until all four have one of the same stamp: one frame. A message
// older than the other topics' oldest has lost its partners (dropped elsewhere) and goes.
class FrameAssembler {
 public:
  void add(const sensor_msgs::Imu& m) { imu_.push_back(m); }
  void add(const sensor_msgs::MagneticField& m) { mag_.push_back(m); }
  void add(const sensor_msgs::FluidPressure& m) { baro_.push_back(m); }
  void add(const sensor_msgs::JointState& m) {
    if (m.position.size() >= 4) joints_.push_back(m);
  }

  // The next complete frame (t in s of the message stamps, values in frame_columns()).
  std::optional<std::pair<double, Eigen::VectorXd>> next() {
    while (!imu_.empty() && !mag_.empty() && !baro_.empty() && !joints_.empty()) {
      const ros::Time newest = std::max({imu_.front().header.stamp, mag_.front().header.stamp,
                                         baro_.front().header.stamp, joints_.front().header.stamp});
      if (drop_older(imu_, newest) + drop_older(mag_, newest) + drop_older(baro_, newest) +
              drop_older(joints_, newest) >
          0) {
        continue;
      }
      Eigen::VectorXd v(14);
      const auto& i = imu_.front();
      const auto& m = mag_.front();
      v << i.linear_acceleration.x, i.linear_acceleration.y, i.linear_acceleration.z,
          i.angular_velocity.x, i.angular_velocity.y, i.angular_velocity.z,
          m.magnetic_field.x * 1e6, m.magnetic_field.y * 1e6, m.magnetic_field.z * 1e6,
          baro_.front().fluid_pressure, joints_.front().position[0], joints_.front().position[1],
          joints_.front().position[2], joints_.front().position[3];
      const double t = newest.toSec();
      imu_.pop_front();
      mag_.pop_front();
      baro_.pop_front();
      joints_.pop_front();
      return std::make_pair(t, v);
    }
    return std::nullopt;
  }
  std::size_t unmatched() const { return unmatched_; }

 private:
  template <class Queue>
  int drop_older(Queue& q, const ros::Time& newest) {
    if (q.front().header.stamp >= newest) return 0;
    q.pop_front();
    ++unmatched_;
    // A message without partners: another topic lost that frame (a silent stream).
    ROS_WARN_THROTTLE(1.0,
                      "tactile_sliding_node: frames lost on a sensor topic (%zu unmatched "
                      "messages so far); the slide goes on without them",
                      unmatched_);
    return 1;
  }
  std::deque<sensor_msgs::Imu> imu_;
  std::deque<sensor_msgs::MagneticField> mag_;
  std::deque<sensor_msgs::FluidPressure> baro_;
  std::deque<sensor_msgs::JointState> joints_;
  std::size_t unmatched_ = 0;
};

// The slide's times: the straight-line distances between the poses' contact points at the
// sliding speed (time_from_start for a real arm; the simulator slides at its own 6 mm/s).
std::vector<double> slide_times(const std::vector<Eigen::Vector4d>& poses,
                                const sense::OpenManipulatorX& arm, double speed) {
  std::vector<double> times;
  double t = 0.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (k > 0) {
      t += std::max(
          0.1,
          (arm.forward(poses[k]).position - arm.forward(poses[k - 1]).position).norm() / speed);
    }
    times.push_back(k == 0 ? 0.1 : t);
  }
  return times;
}

// {"class": value, ...}
nlohmann::json per_class(const Eigen::VectorXd& values, const std::vector<std::string>& classes) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t c = 0; c < classes.size(); ++c)
    j[classes[c]] = values[static_cast<Eigen::Index>(c)];
  return j;
}

int run(const Options& o) {
  const std::vector<Eigen::Vector4d> poses = rl::read_settled_poses(o.adjusted);
  const classify::TextureModel model = classify::TextureModel::load(o.model);
  classify::TextureStream stream(model, frame_columns(),
                                 (std::filesystem::path(o.model) / "preprocess.json").string(),
                                 "the sensor topics", o.stride);
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = o.module_offset;
  const sense::OpenManipulatorX arm(geometry);

  wait_for_master();
  ros::NodeHandle nh;
  ros::Publisher servo = nh.advertise<trajectory_msgs::JointTrajectory>(Topics::servo, 10);
  ros::Publisher slide = nh.advertise<trajectory_msgs::JointTrajectory>(Topics::slide, 10);
  ros::Publisher texture = nh.advertise<std_msgs::String>(Topics::texture, 1000, true);
  SensorGates gates;
  FrameAssembler frames;
  std::deque<std_msgs::Header> servo_done, slide_done;
  auto imu = nh.subscribe<sensor_msgs::Imu>(Topics::imu, 10000, [&](const auto& m) {
    if (gates.imu.accept(*m)) frames.add(*m);
  });
  auto mag = nh.subscribe<sensor_msgs::MagneticField>(Topics::mag, 10000, [&](const auto& m) {
    if (gates.mag.accept(*m)) frames.add(*m);
  });
  auto baro = nh.subscribe<sensor_msgs::FluidPressure>(Topics::baro, 10000, [&](const auto& m) {
    if (gates.baro.accept(*m)) frames.add(*m);
  });
  auto joints = nh.subscribe<sensor_msgs::JointState>(Topics::joints, 10000, [&](const auto& m) {
    if (gates.joints.accept(*m)) frames.add(*m);
  });
  auto servo_sub = nh.subscribe<std_msgs::Header>(
      Topics::servo_done, 10,
      [&](const std_msgs::Header::ConstPtr& h) { servo_done.push_back(*h); });
  auto slide_sub = nh.subscribe<std_msgs::Header>(
      Topics::slide_done, 10,
      [&](const std_msgs::Header::ConstPtr& h) { slide_done.push_back(*h); });
  const MasterWatch watch(
      nh,
      {publishing<trajectory_msgs::JointTrajectory>(servo),
       publishing<trajectory_msgs::JointTrajectory>(slide), publishing<std_msgs::String>(texture),
       subscribing<sensor_msgs::Imu>(imu), subscribing<sensor_msgs::MagneticField>(mag),
       subscribing<sensor_msgs::FluidPressure>(baro), subscribing<sensor_msgs::JointState>(joints),
       subscribing<std_msgs::Header>(servo_sub), subscribing<std_msgs::Header>(slide_sub)});
  if (!wait_for(
          [&] {
            return servo.getNumSubscribers() > 0 && slide.getNumSubscribers() > 0 &&
                   imu.getNumPublishers() > 0 && mag.getNumPublishers() > 0 &&
                   baro.getNumPublishers() > 0 && joints.getNumPublishers() > 0 &&
                   servo_sub.getNumPublishers() > 0 && slide_sub.getNumPublishers() > 0;
          },
          o.timeout_s)) {
    throw InputError("ROS", std::string("no robot on ") + Topics::slide + " within " +
                                std::to_string(o.timeout_s) + " s");
  }
  // Onto the first pose along the tool axis, from above it.
  const sense::ToolPose first = arm.forward(poses.front());
  const Eigen::Vector3d up = sense::module_axes(first).col(2);
  const Eigen::Vector4d above =
      arm.inverse(first.position + o.approach_mm * up, first.pitch).joints;
  servo.publish(joint_trajectory({above, poses.front()}, {1.0, 2.0}));
  take_motion_end(servo_done, o.timeout_s, "the approach");
  wait_for([] { return false; }, 0.2);  // the approach's frames: not part of the slide
  while (frames.next()) {
  }
  const double sent = wall_seconds();
  slide.publish(joint_trajectory(poses, slide_times(poses, arm, o.speed_mm_per_s)));

  const std::vector<std::string>& classes = stream.classes();
  std::string csv = classify::texture_window_header(classes) + "\n";
  nlohmann::json windows = nlohmann::json::array();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(stream.classes().size()));
  std::size_t received = 0;
  double last_t = 0.0;  // stamp of the last frame assembled
  double last_wall = wall_seconds();
  auto take = [&](const std::optional<classify::TextureStreamResult>& r) {
    if (!r) return;
    const double t_end = r->t_end - kSimulatedEpoch;
    sum += r->probabilities.cast<double>();
    const nlohmann::json w = {
        {"t_end", t_end},
        {"first_frame", r->first_frame},
        {"last_frame", r->last_frame},
        {"label", classes[static_cast<std::size_t>(r->label)]},
        {"probabilities", per_class(r->probabilities.cast<double>(), classes)},
        // The running mean over the windows so far: what the slide says up to now.
        {"running_mean", per_class(sum / static_cast<double>(windows.size() + 1), classes)}};
    std_msgs::String msg;
    msg.data = w.dump();
    texture.publish(msg);
    windows.push_back(w);
    csv += classify::texture_window_line(r->first_frame, r->last_frame, t_end, r->probabilities,
                                         classes) +
           "\n";
  };
  // The slide's frames, for slide.csv: `tactile texture classify --recording` on it gives
  // texture.csv's windows.
  std::vector<double> frame_t;
  std::vector<Eigen::VectorXd> frame_values;
  auto drain = [&] {
    while (auto f = frames.next()) {
      ++received;
      last_t = f->first;
      last_wall = wall_seconds();
      frame_t.push_back(f->first - kSimulatedEpoch);
      frame_values.push_back(f->second);
      take(stream.push(f->first, f->second));
    }
  };
  std::optional<std_msgs::Header> end;
  const double deadline = wall_seconds() + o.timeout_s;
  while (ros::ok() && wall_seconds() < deadline) {
    // The queued callbacks, or a wait of up to 10 ms for one (as wait_for).
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    drain();
    if (!end && !slide_done.empty()) end = take_motion_end(slide_done, 0.0, "the slide");
    // Done once the slide has ended and its last frame has come in on every topic, or
    // when no frame has come for --grace s after its end (a topic silent at the end).
    if (end && last_t >= end->stamp.toSec() - 1e-6) break;
    if (end && wall_seconds() - last_wall > o.grace_s) {
      ROS_WARN(
          "tactile_sliding_node: no frame for %.1f s after the slide's end; a sensor topic "
          "is silent (%zu unmatched messages)",
          o.grace_s, frames.unmatched());
      break;
    }
  }
  if (!end) throw InputError("ROS", "the robot did not finish the slide");
  take(stream.finish());
  if (windows.empty()) {
    throw InputError("sliding", std::to_string(received) + " frames, " +
                                    std::to_string(stream.usable_frames()) +
                                    " usable: shorter than one window of the model");
  }
  Eigen::Index best = 0;
  const Eigen::VectorXd mean = sum / static_cast<double>(windows.size());
  mean.maxCoeff(&best);
  classify::Series series;
  series.name = "slide";
  series.channels = frame_columns();
  series.t =
      Eigen::Map<const Eigen::VectorXd>(frame_t.data(), static_cast<Eigen::Index>(frame_t.size()));
  series.values.resize(static_cast<Eigen::Index>(frame_values.size()),
                       static_cast<Eigen::Index>(series.channels.size()));
  for (std::size_t i = 0; i < frame_values.size(); ++i)
    series.values.row(static_cast<Eigen::Index>(i)) = frame_values[i].transpose();
  std::filesystem::create_directories(o.output);
  const std::filesystem::path dir(o.output);
  const nlohmann::json report = {{"model", o.model},
                                 {"adjusted", o.adjusted},
                                 {"poses", poses.size()},
                                 {"frames", received},
                                 {"usable_frames", stream.usable_frames()},
                                 {"unmatched_messages", frames.unmatched()},
                                 {"rejected_messages", gates.counts()},
                                 {"windows", windows.size()},
                                 {"mean_probabilities", per_class(mean, classes)},
                                 {"label", classes[static_cast<std::size_t>(best)]},
                                 {"wall_s", wall_seconds() - sent}};
  geom::StagedOutputs outputs;  // both files or neither
  outputs.stage((dir / "texture.csv").string(),
                [&](const std::string& tmp) { std::ofstream(tmp) << csv; });
  outputs.stage((dir / "sliding.json").string(),
                [&](const std::string& tmp) { std::ofstream(tmp) << report.dump(2) << "\n"; });
  outputs.stage((dir / "slide.csv").string(),
                [&](const std::string& tmp) { classify::write_series_csv(tmp, series); });
  outputs.commit();
  std::printf("%zu windows over %zu frames: '%s' (mean probability %.3f) -> %s\n", windows.size(),
              received, report.at("label").get<std::string>().c_str(), mean[best],
              (dir / "sliding.json").c_str());
  ros::WallDuration(0.2).sleep();  // the latched windows go out to present subscribers
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return node_main(
      argc, argv, "tactile_sliding_node", "slide through adjusted poses and recognise the texture",
      [&](CLI::App& app) {
        app.add_option("--adjusted", o.adjusted, "adjusted trajectory JSON (the pressure node's)")
            ->required();
        app.add_option("--model", o.model, "texture model directory (tactile texture train, LSTM)")
            ->required();
        app.add_option("--stride", o.stride, "frames between windows (0: the model's)")
            ->capture_default_str();
        app.add_option("--slide-speed", o.speed_mm_per_s, "mm/s, the slide's time_from_start")
            ->capture_default_str();
        app.add_option("--approach", o.approach_mm, "mm along the tool axis onto the first pose")
            ->capture_default_str();
        app.add_option("--module-offset", o.module_offset, "mm")->capture_default_str();
        app.add_option("--timeout", o.timeout_s, "s per motion (wall)")->capture_default_str();
        app.add_option("--grace", o.grace_s,
                       "wall s without a frame after the slide's end before it stops waiting")
            ->capture_default_str();
        app.add_option("-o,--output", o.output,
                       "output folder (texture.csv, slide.csv, sliding.json)")
            ->required();
        return [&] { return run(o); };
      });
}
