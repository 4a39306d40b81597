#include "tactile/sense/bag_recording.hpp"

#include <rosbag/query.h>
#include <rosbag/view.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_msgs/Float32.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>

#include "bag_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/sense/stream_alignment.hpp"

namespace tactile::sense {
namespace {

constexpr double kMicroteslaPerTesla = 1e6;
constexpr double kNanosecondsPerSecond = 1e9;
constexpr int kJointValues = 8;  // j1..j4, e1..e4

// One topic's samples as read: exact integer stamps and `width` values per sample.
struct TopicSamples {
  std::string topic;
  int width = 0;
  std::vector<std::int64_t> ns;
  std::vector<double> values;  // row-major, width per sample
  std::size_t messages = 0;    // messages seen, for "message N" in errors
};

class BagRecordingReader {
 public:
  BagRecordingReader(const std::string& path, const BagTopics& topics)
      : path_(path), topics_(topics) {}

  Recording read();

 private:
  void check_topics(const std::vector<rosbag::ConnectionInfo>& connections);
  void detect_topics(const std::vector<rosbag::ConnectionInfo>& connections);
  void read_messages(rosbag::Bag& bag);
  void read_imu(const rosbag::MessageInstance& m);
  void read_mag(const rosbag::MessageInstance& m);
  void read_joints(const rosbag::MessageInstance& m);
  void read_baro(const rosbag::MessageInstance& m);
  Recording align() const;

  template <class Message>
  boost::shared_ptr<Message> instantiate(const rosbag::MessageInstance& m,
                                         TopicSamples& samples) const;
  std::int64_t stamp(const ros::Time& header, const rosbag::MessageInstance& m,
                     const TopicSamples& samples) const;
  void append(TopicSamples& samples, std::int64_t ns, std::initializer_list<double> values) const;
  std::string at(const TopicSamples& samples) const;
  Stream to_stream(const TopicSamples& samples, std::int64_t origin) const;

  std::string path_;
  BagTopics topics_;
  TopicSamples imu_{"", 6, {}, {}, 0};  // gyro xyz, acc xyz
  TopicSamples mag_{"", 3, {}, {}, 0};
  TopicSamples joints_{"", kJointValues, {}, {}, 0};
  TopicSamples baro_{"", 1, {}, {}, 0};
  bool baro_is_float32_ = false;
  std::size_t joint_messages_with_efforts_ = 0;
  std::vector<std::string> joint_names_seen_;  // the last JointState.name, and its indices
  std::array<std::size_t, 4> joint_index_{};
  bool joints_mapped_ = false;
  std::optional<double> first_baro_;
};

std::string BagRecordingReader::at(const TopicSamples& samples) const {
  return "topic '" + samples.topic + "', message " + std::to_string(samples.messages);
}

void BagRecordingReader::check_topics(const std::vector<rosbag::ConnectionInfo>& connections) {
  using detail::datatype_of;
  using detail::md5_of;
  if (topics_.imu.empty()) throw InputError(path_, "no IMU topic given");
  detail::topic_datatype(connections, path_, topics_.imu, {datatype_of<sensor_msgs::Imu>()},
                         {md5_of<sensor_msgs::Imu>()});
  if (!topics_.mag.empty()) {
    detail::topic_datatype(connections, path_, topics_.mag,
                           {datatype_of<sensor_msgs::MagneticField>()},
                           {md5_of<sensor_msgs::MagneticField>()});
  }
  if (!topics_.joints.empty()) {
    detail::topic_datatype(connections, path_, topics_.joints,
                           {datatype_of<sensor_msgs::JointState>()},
                           {md5_of<sensor_msgs::JointState>()});
  }
  if (!topics_.baro.empty()) {
    const std::string type = detail::topic_datatype(
        connections, path_, topics_.baro,
        {datatype_of<std_msgs::Float32>(), datatype_of<sensor_msgs::FluidPressure>()},
        {md5_of<std_msgs::Float32>(), md5_of<sensor_msgs::FluidPressure>()});
    baro_is_float32_ = type == datatype_of<std_msgs::Float32>();
  }
}

template <class Message>
boost::shared_ptr<Message> BagRecordingReader::instantiate(const rosbag::MessageInstance& m,
                                                           TopicSamples& samples) const {
  ++samples.messages;
  boost::shared_ptr<Message> msg = m.instantiate<Message>();
  // check_topics has matched type and md5 of every connection; null here is a bag whose
  // connection records contradict each other.
  if (!msg) throw InputError(path_, at(samples) + " is not a " + detail::datatype_of<Message>());
  return msg;
}

std::int64_t BagRecordingReader::stamp(const ros::Time& header, const rosbag::MessageInstance& m,
                                       const TopicSamples& samples) const {
  if (topics_.time == BagTime::record) return static_cast<std::int64_t>(m.getTime().toNSec());
  if (header.isZero()) {
    throw InputError(
        path_, at(samples) + " has a zero header stamp; read the bag with record time instead");
  }
  return static_cast<std::int64_t>(header.toNSec());
}

void BagRecordingReader::append(TopicSamples& samples, std::int64_t ns,
                                std::initializer_list<double> values) const {
  if (!samples.ns.empty() && ns <= samples.ns.back()) {
    throw InputError(path_, at(samples) + ": time stamps do not strictly increase (" +
                                detail::format_stamp(ns) + " after " +
                                detail::format_stamp(samples.ns.back()) + ")");
  }
  for (double v : values) {
    if (!std::isfinite(v)) throw InputError(path_, at(samples) + " holds a non-finite value");
  }
  samples.ns.push_back(ns);
  samples.values.insert(samples.values.end(), values.begin(), values.end());
}

void BagRecordingReader::read_imu(const rosbag::MessageInstance& m) {
  const auto msg = instantiate<sensor_msgs::Imu>(m, imu_);
  // sensor_msgs/Imu: covariance[0] = -1 marks a quantity the driver does not measure.
  if (msg->angular_velocity_covariance[0] == -1.0) {
    throw InputError(path_, at(imu_) + " has no angular velocity (covariance[0] = -1)");
  }
  if (msg->linear_acceleration_covariance[0] == -1.0) {
    throw InputError(path_, at(imu_) + " has no linear acceleration (covariance[0] = -1)");
  }
  const auto& w = msg->angular_velocity;
  const auto& a = msg->linear_acceleration;
  append(imu_, stamp(msg->header.stamp, m, imu_), {w.x, w.y, w.z, a.x, a.y, a.z});
}

void BagRecordingReader::read_mag(const rosbag::MessageInstance& m) {
  const auto msg = instantiate<sensor_msgs::MagneticField>(m, mag_);
  const auto& b = msg->magnetic_field;
  append(mag_, stamp(msg->header.stamp, m, mag_),
         {b.x * kMicroteslaPerTesla, b.y * kMicroteslaPerTesla, b.z * kMicroteslaPerTesla});
}

void BagRecordingReader::read_joints(const rosbag::MessageInstance& m) {
  const auto msg = instantiate<sensor_msgs::JointState>(m, joints_);
  // Drivers send the same names every time: map them once.
  if (!joints_mapped_ || msg->name != joint_names_seen_) {
    for (std::size_t k = 0; k < 4; ++k) {
      const auto it = std::find(msg->name.begin(), msg->name.end(), topics_.joint_names[k]);
      if (it == msg->name.end()) {
        std::string names;
        for (const std::string& n : msg->name) names += (names.empty() ? "" : ", ") + n;
        throw InputError(path_, at(joints_) + " has no joint '" + topics_.joint_names[k] +
                                    "' (its joints: " + (names.empty() ? "none" : names) + ")");
      }
      joint_index_[k] = static_cast<std::size_t>(it - msg->name.begin());
    }
    joint_names_seen_ = msg->name;
    joints_mapped_ = true;
  }
  if (msg->position.size() != msg->name.size()) {
    throw InputError(path_, at(joints_) + " has " + std::to_string(msg->position.size()) +
                                " positions for " + std::to_string(msg->name.size()) + " joints");
  }
  const bool has_efforts = !msg->effort.empty();
  if (has_efforts && msg->effort.size() != msg->name.size()) {
    throw InputError(path_, at(joints_) + " has " + std::to_string(msg->effort.size()) +
                                " efforts for " + std::to_string(msg->name.size()) + " joints");
  }
  joint_messages_with_efforts_ += has_efforts;
  const auto& p = msg->position;
  const auto effort = [&](std::size_t k) {
    return has_efforts ? msg->effort[joint_index_[k]] : 0.0;
  };
  append(joints_, stamp(msg->header.stamp, m, joints_),
         {p[joint_index_[0]], p[joint_index_[1]], p[joint_index_[2]], p[joint_index_[3]], effort(0),
          effort(1), effort(2), effort(3)});
}

void BagRecordingReader::read_baro(const rosbag::MessageInstance& m) {
  double raw = 0.0;
  std::int64_t ns = 0;
  if (baro_is_float32_) {  // no header: the record time is the only time there is
    raw = instantiate<std_msgs::Float32>(m, baro_)->data;
    ns = static_cast<std::int64_t>(m.getTime().toNSec());
  } else {
    const auto msg = instantiate<sensor_msgs::FluidPressure>(m, baro_);
    raw = msg->fluid_pressure;
    ns = stamp(msg->header.stamp, m, baro_);
  }
  if (!first_baro_) first_baro_ = raw;
  const double reference =
      topics_.baro_reference_from_first ? *first_baro_ : topics_.baro_reference;
  append(baro_, ns, {(raw - reference) * topics_.baro_scale});
}

void BagRecordingReader::read_messages(rosbag::Bag& bag) {
  std::vector<std::string> wanted;
  for (TopicSamples* s : {&imu_, &mag_, &joints_, &baro_}) {
    if (!s->topic.empty()) wanted.push_back(s->topic);
  }
  try {
    rosbag::View view(bag, rosbag::TopicQuery(wanted));
    for (const rosbag::MessageInstance& m : view) {  // record-time order, all topics at once
      const std::string& topic = m.getTopic();
      if (topic == imu_.topic) read_imu(m);
      if (topic == mag_.topic) read_mag(m);
      if (topic == joints_.topic) read_joints(m);
      if (topic == baro_.topic) read_baro(m);
    }
  } catch (...) {
    detail::rethrow_read_error(path_);
  }
  for (const TopicSamples* s : {&imu_, &mag_, &joints_, &baro_}) {
    if (!s->topic.empty() && s->ns.empty()) {
      throw InputError(path_, "topic '" + s->topic + "' has no messages");
    }
  }
  if (joint_messages_with_efforts_ != 0 && joint_messages_with_efforts_ != joints_.messages) {
    throw InputError(path_, "topic '" + joints_.topic + "': only " +
                                std::to_string(joint_messages_with_efforts_) + " of " +
                                std::to_string(joints_.messages) + " messages carry efforts");
  }
}

Stream BagRecordingReader::to_stream(const TopicSamples& samples, std::int64_t origin) const {
  Stream s;
  s.name = samples.topic;
  s.t.reserve(samples.ns.size());
  // Integer nanoseconds first, then one correctly rounded division: exact relative times.
  for (std::int64_t ns : samples.ns) {
    s.t.push_back(static_cast<double>(ns - origin) / kNanosecondsPerSecond);
  }
  s.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          samples.values.data(), static_cast<Eigen::Index>(samples.ns.size()), samples.width);
  return s;
}

Recording BagRecordingReader::align() const {
  const std::int64_t origin = topics_.absolute_time ? 0 : imu_.ns.front();
  const Stream imu = to_stream(imu_, origin);
  std::vector<Stream> others;
  for (const TopicSamples* s : {&mag_, &joints_, &baro_}) {
    if (!s->topic.empty()) others.push_back(to_stream(*s, origin));
  }
  std::vector<const Stream*> all{&imu};
  for (const Stream& s : others) all.push_back(&s);
  std::pair<double, double> interval;
  try {
    interval = common_interval(all);
  } catch (const InputError&) {
    std::string ranges;
    for (const Stream* s : all) {
      ranges += (ranges.empty() ? "" : ", ") + s->name + " " + std::to_string(s->t.front()) + ".." +
                std::to_string(s->t.back()) + " s";
    }
    throw InputError(path_, "the topics do not overlap in time (" + ranges + ")");
  }

  std::vector<double> clock;
  std::vector<Eigen::Index> rows;  // IMU rows kept
  for (std::size_t i = 0; i < imu.t.size(); ++i) {
    if (imu.t[i] >= interval.first && imu.t[i] <= interval.second) {
      clock.push_back(imu.t[i]);
      rows.push_back(static_cast<Eigen::Index>(i));
    }
  }
  if (clock.empty()) {
    throw InputError(path_, "no IMU message lies in the time interval that every topic covers");
  }
  std::vector<Eigen::MatrixXd> aligned;
  try {
    for (const Stream& s : others) aligned.push_back(interpolate_stream(s, clock));
  } catch (const InputError& e) {
    throw InputError(path_, "topic '" + e.where() + "': " + e.reason());
  }

  Recording rec;
  rec.channels.mag = !topics_.mag.empty();
  rec.channels.joints = !topics_.joints.empty();
  rec.channels.efforts = rec.channels.joints && joint_messages_with_efforts_ > 0;
  rec.channels.baro = !topics_.baro.empty();
  rec.frames.resize(clock.size());
  for (std::size_t k = 0; k < clock.size(); ++k) {
    SensorFrame& f = rec.frames[k];
    const auto row = static_cast<Eigen::Index>(k);
    f.t = clock[k];
    f.gyro = imu.values.row(rows[k]).head<3>().transpose();
    f.acc = imu.values.row(rows[k]).tail<3>().transpose();
    std::size_t next = 0;
    if (rec.channels.mag) f.mag = aligned[next++].row(row).transpose();
    if (rec.channels.joints) {
      const Eigen::MatrixXd& j = aligned[next++];
      f.joints = j.row(row).head<4>().transpose();
      if (rec.channels.efforts) f.efforts = j.row(row).tail<4>().transpose();
    }
    if (rec.channels.baro) f.baro = aligned[next++](row, 0);
  }
  return rec;
}

// The one topic of `datatype` whose name contains `fragment`; empty when none or several.
std::string only_topic_of(const std::vector<rosbag::ConnectionInfo>& connections,
                          const std::string& datatype, const std::string& fragment = "") {
  std::string found;
  for (const rosbag::ConnectionInfo& c : connections) {
    if (c.datatype != datatype || c.topic.find(fragment) == std::string::npos) continue;
    if (!found.empty() && found != c.topic) return {};
    found = c.topic;
  }
  return found;
}

void BagRecordingReader::detect_topics(const std::vector<rosbag::ConnectionInfo>& connections) {
  using detail::datatype_of;
  if (!topics_.detect_topics) return;
  if (topics_.joints.empty()) {
    topics_.joints = only_topic_of(connections, datatype_of<sensor_msgs::JointState>());
  }
  if (topics_.baro.empty()) {
    topics_.baro = only_topic_of(connections, datatype_of<sensor_msgs::FluidPressure>());
  }
  if (topics_.baro.empty()) {
    topics_.baro = only_topic_of(connections, datatype_of<std_msgs::Float32>(), "baro");
  }
}

Recording BagRecordingReader::read() {
  rosbag::Bag bag;
  detail::open_bag(bag, path_);
  const std::vector<rosbag::ConnectionInfo> connections = detail::bag_connections(bag, path_);
  if (detail::bag_message_count(bag, path_) == 0) throw InputError(path_, "bag holds no messages");
  detect_topics(connections);
  imu_.topic = topics_.imu;
  mag_.topic = topics_.mag;
  joints_.topic = topics_.joints;
  baro_.topic = topics_.baro;
  check_topics(connections);
  read_messages(bag);
  return align();
}

}  // namespace

Recording read_bag_recording(const std::string& path, const BagTopics& topics) {
  return BagRecordingReader(path, topics).read();
}

}  // namespace tactile::sense
