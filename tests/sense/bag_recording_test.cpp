#include "tactile/sense/bag_recording.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_msgs/Float32.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "tactile/geom/error.hpp"
#include "tactile/sense/recording_io.hpp"
#include "test_support.hpp"

namespace tactile::sense {
namespace {

namespace fs = std::filesystem;

// The synthetic bags tick at 1/512 s: every stamp is a dyadic number of seconds, so times,
// interpolation weights and the linear test signals below are exact in double and the
// reader's output can be compared with ==.
constexpr std::int64_t kTickNs = 1953125;  // 1/512 s
constexpr std::int64_t kBaseNs = 1000LL * 1000000000LL;
constexpr std::int64_t kRecordLatencyNs = 1000000;  // record time = header stamp + 1 ms
constexpr double kTick = 1.0 / 512.0;

ros::Time at_ns(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}
ros::Time at_tick(int tick) { return at_ns(kBaseNs + tick * kTickNs); }

// The signals of the synthetic bag, as functions of the tick.
Eigen::Vector3d gyro_at(int k) { return {0.5 + k * kTick, -0.25 * k * kTick, 2.0}; }
Eigen::Vector3d acc_at(int k) { return {k * kTick, 9.75, -0.125 * k}; }
// Tesla as integers times 2^-26: times 1e6 (= 2^6 * 15625) the µT are exact dyadics.
Eigen::Vector3d mag_counts_at(int k) { return {3000.0 + 2 * k, -1000.0 - k, 500.0 + 4 * k}; }
Eigen::Vector3d mag_tesla_at(int k) { return mag_counts_at(k) * std::ldexp(1.0, -26); }
Eigen::Vector3d mag_microtesla_at(int k) {
  return mag_counts_at(k) * 15625.0 * std::ldexp(1.0, -20);
}
Eigen::Vector4d joints_at(int k) {
  return {0.25 + k * kTick, -0.5 * k * kTick, 1.0 - 0.125 * k * kTick, 0.0625 * k};
}
Eigen::Vector4d efforts_at(int k) { return {0.5, -0.25 * k * kTick, 0.125 * k, 2.0 - k * kTick}; }
double baro_at(int k) { return 100.0 + 0.5 * k; }

// Message streams of the synthetic bag, in ticks: IMU 128 Hz from 0, magnetometer 32 Hz
// from 8, joints 64 Hz from 2, barometer 16 Hz from 1. The common interval is [8, 225].
constexpr int kImuFirst = 0, kImuStep = 4, kImuCount = 64;
constexpr int kMagFirst = 8, kMagStep = 16, kMagCount = 16;
constexpr int kJointFirst = 2, kJointStep = 8, kJointCount = 32;
constexpr int kBaroFirst = 1, kBaroStep = 32, kBaroCount = 8;
constexpr int kFirstKeptTick = 8, kLastKeptTick = 224;  // IMU ticks inside [8, 225]

std_msgs::Header header_at(int tick, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = at_tick(tick);
  h.frame_id = frame;
  return h;
}

sensor_msgs::Imu imu_msg(int k) {
  sensor_msgs::Imu m;
  m.header = header_at(k, "imu");
  m.orientation_covariance[0] = -1.0;  // no orientation, as a raw IMU publishes
  const Eigen::Vector3d w = gyro_at(k), a = acc_at(k);
  m.angular_velocity.x = w.x(), m.angular_velocity.y = w.y(), m.angular_velocity.z = w.z();
  m.linear_acceleration.x = a.x(), m.linear_acceleration.y = a.y(), m.linear_acceleration.z = a.z();
  return m;
}

sensor_msgs::MagneticField mag_msg(int k) {
  sensor_msgs::MagneticField m;
  m.header = header_at(k, "imu");
  const Eigen::Vector3d b = mag_tesla_at(k);
  m.magnetic_field.x = b.x(), m.magnetic_field.y = b.y(), m.magnetic_field.z = b.z();
  return m;
}

// The OpenMANIPULATOR-X driver's order differs from ours, and it adds the gripper.
sensor_msgs::JointState joint_msg(int k, bool with_efforts = true) {
  sensor_msgs::JointState m;
  m.header = header_at(k, "");
  m.name = {"gripper", "joint3", "joint1", "joint4", "joint2"};
  const Eigen::Vector4d q = joints_at(k), e = efforts_at(k);
  m.position = {0.01, q[2], q[0], q[3], q[1]};
  if (with_efforts) m.effort = {-7.0, e[2], e[0], e[3], e[1]};
  return m;
}

struct SyntheticBag {
  std::string imu = "/imu/data_raw";
  std::string mag = "/imu/mag";
  std::string joints = "/joint_states";
  std::string baro = "/barometer";
  rosbag::CompressionType compression = rosbag::compression::Uncompressed;
  // Record time of the k-th message of a stream with header stamp tick `tick`.
  std::function<ros::Time(int tick, int k)> record_time = [](int tick, int) {
    return at_ns(kBaseNs + tick * kTickNs + kRecordLatencyNs);
  };
};

void write_synthetic_bag(const std::string& path, const SyntheticBag& spec = {}) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(spec.compression);
  // Written stream by stream: rosbag sorts by record time on reading, as with any bag
  // whose messages were appended out of order.
  for (int i = 0; i < kImuCount; ++i) {
    const int k = kImuFirst + i * kImuStep;
    bag.write(spec.imu, spec.record_time(k, i), imu_msg(k));
  }
  for (int i = 0; !spec.mag.empty() && i < kMagCount; ++i) {
    const int k = kMagFirst + i * kMagStep;
    bag.write(spec.mag, spec.record_time(k, i), mag_msg(k));
  }
  for (int i = 0; !spec.joints.empty() && i < kJointCount; ++i) {
    const int k = kJointFirst + i * kJointStep;
    bag.write(spec.joints, spec.record_time(k, i), joint_msg(k));
  }
  for (int i = 0; !spec.baro.empty() && i < kBaroCount; ++i) {
    const int k = kBaroFirst + i * kBaroStep;
    std_msgs::Float32 m;
    m.data = static_cast<float>(baro_at(k));
    bag.write(spec.baro, at_tick(k), m);  // no header: only the record time places it
  }
  bag.close();
}

BagTopics all_topics() {
  BagTopics t;
  t.joints = "/joint_states";
  t.baro = "/barometer";
  return t;
}

class BagRecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("tactile_bag_recording_" + std::string(info->name()) + "_" +
                                        std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Every frame of a recording read from write_synthetic_bag with all_topics(): the IMU
// ticks inside the common interval, the other streams at exactly their linear values.
void expect_synthetic_frames(const Recording& r) {
  ASSERT_EQ(r.size(), static_cast<std::size_t>((kLastKeptTick - kFirstKeptTick) / kImuStep + 1));
  EXPECT_TRUE(r.channels.mag && r.channels.joints && r.channels.efforts && r.channels.baro);
  EXPECT_FALSE(r.channels.label);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const int k = kFirstKeptTick + static_cast<int>(i) * kImuStep;
    const SensorFrame& f = r.frames[i];
    SCOPED_TRACE("tick " + std::to_string(k));
    EXPECT_EQ(f.t, k * kTick);  // seconds since the first IMU message (tick 0)
    EXPECT_EQ(f.gyro, gyro_at(k));
    EXPECT_EQ(f.acc, acc_at(k));
    EXPECT_EQ(f.mag, mag_microtesla_at(k));
    EXPECT_EQ(f.joints, joints_at(k));
    EXPECT_EQ(f.efforts, efforts_at(k));
    // The barometer's linear signal is sampled at record time, which is the tick itself.
    EXPECT_EQ(f.baro, baro_at(k));
  }
}

TEST_F(BagRecordingTest, AlignsEveryStreamOntoImuStampsInsideTheCommonIntervalExactly) {
  write_synthetic_bag(path("all.bag"));
  expect_synthetic_frames(read_bag_recording(path("all.bag"), all_topics()));
}

TEST_F(BagRecordingTest, ReadRecordingDispatchesBagFilesHere) {
  write_synthetic_bag(path("all.BAG"));
  expect_synthetic_frames(read_recording(path("all.BAG"), all_topics()));
}

TEST_F(BagRecordingTest, ReadsBz2AndLz4CompressedChunks) {
  for (const auto compression : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    SyntheticBag spec;
    spec.compression = compression;
    write_synthetic_bag(path("compressed.bag"), spec);
    expect_synthetic_frames(read_bag_recording(path("compressed.bag"), all_topics()));
  }
}

TEST_F(BagRecordingTest, JointNamesChooseWhichJointIsWhich) {
  write_synthetic_bag(path("all.bag"));
  BagTopics topics = all_topics();
  topics.joint_names = {"joint2", "joint1", "gripper", "joint3"};
  const Recording r = read_bag_recording(path("all.bag"), topics);
  ASSERT_FALSE(r.empty());
  const int k = kFirstKeptTick;
  const Eigen::Vector4d q = joints_at(k), e = efforts_at(k);
  EXPECT_EQ(r.frames[0].joints, Eigen::Vector4d(q[1], q[0], 0.01, q[2]));
  EXPECT_EQ(r.frames[0].efforts, Eigen::Vector4d(e[1], e[0], -7.0, e[2]));
}

TEST_F(BagRecordingTest, OptionalTopicsLeftEmptyAreAbsentChannels) {
  SyntheticBag spec;
  spec.joints.clear();
  spec.baro.clear();
  write_synthetic_bag(path("marg.bag"), spec);
  const Recording r = read_bag_recording(path("marg.bag"), BagTopics{});
  EXPECT_TRUE(r.channels.mag);
  EXPECT_FALSE(r.channels.joints || r.channels.efforts || r.channels.baro);
  // Magnetometer from 8 to 248: IMU ticks 8..248.
  ASSERT_EQ(r.size(), static_cast<std::size_t>((248 - 8) / kImuStep + 1));
  EXPECT_EQ(r.frames.back().mag, mag_microtesla_at(248));
  EXPECT_EQ(r.frames.back().baro, 0.0);
  EXPECT_EQ(r.frames.back().joints, Eigen::Vector4d::Zero());
}

TEST_F(BagRecordingTest, JointStatesWithoutEffortsGiveNoEffortChannel) {
  {
    rosbag::Bag bag(path("no_effort.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 8; ++k) bag.write("/imu/data_raw", at_tick(k), imu_msg(k));
    for (int k = 0; k < 8; k += 2) bag.write("/joint_states", at_tick(k), joint_msg(k, false));
  }
  BagTopics topics;
  topics.mag.clear();
  topics.joints = "/joint_states";
  const Recording r = read_bag_recording(path("no_effort.bag"), topics);
  ASSERT_EQ(r.size(), 7u);  // IMU ticks 0..6, joints end at 6
  EXPECT_TRUE(r.channels.joints);
  EXPECT_FALSE(r.channels.efforts);
  EXPECT_EQ(r.frames[3].joints, joints_at(3));
  EXPECT_EQ(r.frames[3].efforts, Eigen::Vector4d::Zero());
}

TEST_F(BagRecordingTest, RecordTimeOptionPlacesMessagesByWhenRosbagGotThem) {
  // Latency 0, 1, 2 ticks in turn: header stamps and record times disagree.
  SyntheticBag spec;
  spec.record_time = [](int tick, int k) { return at_tick(tick + k % 3); };
  write_synthetic_bag(path("late.bag"), spec);
  BagTopics topics = all_topics();
  topics.time = BagTime::record;
  const Recording r = read_bag_recording(path("late.bag"), topics);
  ASSERT_FALSE(r.empty());
  // IMU message i, header tick 4i, recorded at tick 4i + i % 3; the first one at tick 0.
  // The common interval starts at the first magnetometer record time, tick 8.
  const int first_message = 2;  // recorded at tick 8 + 2 = 10
  for (std::size_t n = 0; n < 5; ++n) {
    const int i = first_message + static_cast<int>(n);
    EXPECT_EQ(r.frames[n].t, (kImuStep * i + i % 3) * kTick);
    EXPECT_EQ(r.frames[n].gyro, gyro_at(kImuStep * i));
  }
}

TEST_F(BagRecordingTest, AbsoluteTimeGivesSecondsSinceTheEpoch) {
  write_synthetic_bag(path("all.bag"));
  BagTopics topics = all_topics();
  topics.absolute_time = true;
  const Recording r = read_bag_recording(path("all.bag"), topics);
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.frames[0].t, 1000.0 + kFirstKeptTick * kTick);
  EXPECT_EQ(r.frames[0].mag, mag_microtesla_at(kFirstKeptTick));
}

TEST_F(BagRecordingTest, FluidPressureIsScaledFromItsReference) {
  {
    rosbag::Bag bag(path("pressure.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 16; ++k) bag.write("/imu/data_raw", at_tick(k), imu_msg(k));
    for (int k = 0; k < 16; k += 4) {
      sensor_msgs::FluidPressure p;
      p.header = header_at(k, "baro");
      p.fluid_pressure = 101000.0 + 16.0 * k;  // Pa
      bag.write("/pressure", at_tick(k + 1), p);
    }
  }
  BagTopics topics;
  topics.mag.clear();
  topics.baro = "/pressure";
  topics.baro_reference = 100000.0;
  topics.baro_scale = 0.5;  // counts per Pa
  Recording r = read_bag_recording(path("pressure.bag"), topics);
  ASSERT_EQ(r.size(), 13u);  // IMU ticks 0..12 (header stamps, not record times)
  EXPECT_TRUE(r.channels.baro);
  EXPECT_EQ(r.frames[0].baro, 500.0);
  EXPECT_EQ(r.frames[6].baro, (1000.0 + 16.0 * 6) * 0.5);

  topics.baro_reference_from_first = true;
  r = read_bag_recording(path("pressure.bag"), topics);
  ASSERT_EQ(r.size(), 13u);
  EXPECT_EQ(r.frames[0].baro, 0.0);
  EXPECT_EQ(r.frames[6].baro, 16.0 * 6 * 0.5);
}

// --- errors -------------------------------------------------------------------------

using testing::expect_input_error;

void expect_bag_error(const std::string& path, const BagTopics& topics,
                      const std::string& fragment) {
  expect_input_error([&] { read_bag_recording(path, topics); }, path, fragment);
}

TEST_F(BagRecordingTest, MissingFileIsAnInputError) {
  expect_bag_error(path("nothing.bag"), BagTopics{}, "file does not exist");
}

TEST_F(BagRecordingTest, FileThatIsNotABagIsAnInputError) {
  std::ofstream(path("text.bag")) << "t,ax,ay,az,gx,gy,gz\n0,0,0,9.81,0,0,0\n";
  expect_bag_error(path("text.bag"), BagTopics{}, "not a ROS 1 bag");
  std::ofstream(path("empty.bag")).close();
  expect_bag_error(path("empty.bag"), BagTopics{}, "file is empty");
  std::ofstream(path("ros2.bag")) << "SQLite format 3" << '\0' << "...";
  expect_bag_error(path("ros2.bag"), BagTopics{}, "only ROS 1 bags are read");
}

TEST_F(BagRecordingTest, BagWithoutMessagesIsAnInputError) {
  { rosbag::Bag bag(path("empty.bag"), rosbag::bagmode::Write); }
  expect_bag_error(path("empty.bag"), BagTopics{}, "bag holds no messages");
}

TEST_F(BagRecordingTest, TruncatedBagIsAnInputErrorWhereverItIsCut) {
  write_synthetic_bag(path("all.bag"));
  std::ifstream in(path("all.bag"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 5000u);
  for (const std::size_t size :
       {std::size_t{5}, std::size_t{13}, std::size_t{100}, bytes.size() / 2, bytes.size() - 10}) {
    SCOPED_TRACE("cut to " + std::to_string(size) + " bytes");
    std::ofstream(path("cut.bag"), std::ios::binary) << bytes.substr(0, size);
    expect_bag_error(path("cut.bag"), all_topics(), "truncated");
  }
}

// A little-endian u32 written into `bytes` at `at`.
void poke_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
}

// Lengths and offsets that rosbag would trust as they stand (it allocated 2.3 GB for one
// that fuzz_bag mutated) are refused by open_bag's structure check first, naming the
// record.
TEST_F(BagRecordingTest, CorruptLengthsAndOffsetsAreInputErrorsBeforeRosbagReadsThem) {
  write_synthetic_bag(path("all.bag"));
  std::ifstream in(path("all.bag"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto mutated = [&](const std::function<void(std::string&)>& change) {
    std::string b = bytes;
    change(b);
    std::ofstream(path("bad.bag"), std::ios::binary) << b;
    return path("bad.bag");
  };
  // The field value that follows `name=` in the first record header holding it.
  const auto value_at = [&](const std::string& name, std::size_t from = 0) {
    const std::size_t at = bytes.find(name + "=", from);
    EXPECT_NE(at, std::string::npos) << name;
    return at + name.size() + 1;
  };
  const std::size_t index_field = value_at("index_pos");
  std::uint32_t index_pos = 0;  // low half; the synthetic bag is far below 4 GB
  std::memcpy(&index_pos, bytes.data() + index_field, 4);
  ASSERT_GT(index_pos, 4096u);
  ASSERT_LT(index_pos, bytes.size());

  // The first connection record's header length, beyond the end of the file.
  expect_bag_error(mutated([&](std::string& b) { poke_u32(b, index_pos, 0x7fffffffu); }),
                   all_topics(), "has a header of 2147483647 bytes, past the end of the file");
  // The index position one byte into that record.
  expect_bag_error(mutated([&](std::string& b) { poke_u32(b, index_field, index_pos + 1); }),
                   all_topics(), "is not a record");
  // A chunk claiming 4 GB once decompressed.
  const std::size_t size_field = value_at("size", bytes.find("compression="));
  expect_bag_error(mutated([&](std::string& b) { poke_u32(b, size_field, 0xfffffff0u); }),
                   all_topics(), "no plausible uncompressed size");
  // A chunk info pointing to no chunk.
  const std::size_t chunk_pos_field = value_at("chunk_pos");
  expect_bag_error(mutated([&](std::string& b) { poke_u32(b, chunk_pos_field, 13); }), all_topics(),
                   "points to no chunk");
  // Unchanged, it reads.
  EXPECT_NO_THROW(read_bag_recording(mutated([](std::string&) {}), all_topics()));
}

TEST_F(BagRecordingTest, MissingTopicIsAnInputErrorListingTheBagsTopics) {
  SyntheticBag spec;
  spec.baro.clear();
  write_synthetic_bag(path("no_baro.bag"), spec);
  expect_bag_error(path("no_baro.bag"), all_topics(),
                   "topic '/barometer' is not in the bag (its topics: /imu/data_raw "
                   "(sensor_msgs/Imu), /imu/mag (sensor_msgs/MagneticField), /joint_states "
                   "(sensor_msgs/JointState))");
}

TEST_F(BagRecordingTest, TopicOfAnotherTypeIsAnInputError) {
  write_synthetic_bag(path("all.bag"));
  BagTopics topics = all_topics();
  topics.mag = "/joint_states";
  expect_bag_error(path("all.bag"), topics,
                   "topic '/joint_states' carries sensor_msgs/JointState, expected "
                   "sensor_msgs/MagneticField");
  topics = all_topics();
  topics.baro = "/imu/mag";
  expect_bag_error(path("all.bag"), topics,
                   "expected std_msgs/Float32 or sensor_msgs/FluidPressure");
}

TEST_F(BagRecordingTest, NonIncreasingStampsAreAnInputError) {
  {
    rosbag::Bag bag(path("repeat.bag"), rosbag::bagmode::Write);
    int n = 0;  // record times increase: rosbag keeps this order on reading
    for (int k : {0, 1, 2, 2, 3}) bag.write("/imu/data_raw", at_tick(20 + n++), imu_msg(k));
  }
  BagTopics topics;
  topics.mag.clear();
  expect_bag_error(path("repeat.bag"), topics,
                   "topic '/imu/data_raw', message 4: time stamps do not strictly increase "
                   "(1000.003906250 s after 1000.003906250 s)");
}

TEST_F(BagRecordingTest, JointStateWithoutAConfiguredJointIsAnInputError) {
  write_synthetic_bag(path("all.bag"));
  BagTopics topics = all_topics();
  topics.joint_names[3] = "joint5";
  expect_bag_error(path("all.bag"), topics,
                   "topic '/joint_states', message 1 has no joint 'joint5' (its joints: "
                   "gripper, joint3, joint1, joint4, joint2)");
}

TEST_F(BagRecordingTest, JointStateWithoutNamesIsAnInputError) {
  {
    rosbag::Bag bag(path("unnamed.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 4; ++k) bag.write("/imu/data_raw", at_tick(k), imu_msg(k));
    sensor_msgs::JointState j;  // no names, no positions: nothing to map
    j.header = header_at(1, "");
    bag.write("/joint_states", at_tick(1), j);
  }
  BagTopics topics;
  topics.mag.clear();
  topics.joints = "/joint_states";
  expect_bag_error(path("unnamed.bag"), topics,
                   "topic '/joint_states', message 1 has no joint 'joint1' (its joints: none)");
}

TEST_F(BagRecordingTest, StreamsThatDoNotOverlapAreAnInputError) {
  {
    rosbag::Bag bag(path("apart.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 4; ++k) bag.write("/imu/data_raw", at_tick(k), imu_msg(k));
    for (int k = 10; k < 14; ++k) bag.write("/imu/mag", at_tick(k), mag_msg(k));
  }
  expect_bag_error(path("apart.bag"), BagTopics{}, "the topics do not overlap in time");
}

TEST_F(BagRecordingTest, ZeroHeaderStampsAreAnInputErrorThatSuggestsRecordTime) {
  {
    rosbag::Bag bag(path("unstamped.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 4; ++k) {
      sensor_msgs::Imu m = imu_msg(k);
      m.header.stamp = ros::Time();
      bag.write("/imu/data_raw", at_tick(k), m);
    }
  }
  BagTopics topics;
  topics.mag.clear();
  expect_bag_error(path("unstamped.bag"), topics,
                   "zero header stamp; read the bag with record time");
  topics.time = BagTime::record;
  EXPECT_EQ(read_bag_recording(path("unstamped.bag"), topics).size(), 4u);
}

// --- the real bag -----------------------------------------------------------------------

// The CSV exports beside the bag print 9 significant digits: the bag's value `b` must be
// the one that rounds to the CSV's `c`, i.e. lie within half a unit of its 9th digit.
void expect_rounds_to(double b, double c, const std::string& what) {
  if (c == 0.0) {
    EXPECT_EQ(b, 0.0) << what;
    return;
  }
  const double half_unit = 0.5 * std::pow(10.0, std::floor(std::log10(std::fabs(c))) - 8);
  // Plus a few ulps of c: a tie (8.630859375 -> 8.63085938) sits exactly on the bound.
  const double slack = 4 * std::numeric_limits<double>::epsilon() * std::fabs(c);
  EXPECT_LE(std::fabs(b - c), half_unit + slack) << what << ": bag " << b << ", csv " << c;
}

struct CsvRow {
  std::int64_t ns = 0;
  std::vector<double> values;  // the columns after stamp_s and frame_id
};

std::vector<CsvRow> read_export(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    CsvRow row;
    std::getline(cells, cell, ',');  // "sec.nnnnnnnnn", exact to the nanosecond
    const auto dot = cell.find('.');
    row.ns = std::stoll(cell.substr(0, dot)) * 1000000000LL + std::stoll(cell.substr(dot + 1));
    std::getline(cells, cell, ',');  // frame_id
    while (std::getline(cells, cell, ',')) row.values.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(BagRecordingRealData, SparkfunRazorMatchesItsCsvExportsSampleBySample) {
  const std::string dir = std::string(TACTILE_SHARED_DIR) + "/data/rosbags/";
  if (!fs::exists(dir + "sparkfun_razor.bag")) {
    GTEST_SKIP() << "../shared/data/rosbags/sparkfun_razor.bag is absent";
  }
  const std::vector<CsvRow> imu = read_export(dir + "sparkfun_razor_imu_data_raw.csv");
  const std::vector<CsvRow> mag = read_export(dir + "sparkfun_razor_imu_mag.csv");
  ASSERT_EQ(imu.size(), 2144u);
  ASSERT_EQ(mag.size(), imu.size());

  const Recording r = read_bag_recording(dir + "sparkfun_razor.bag", BagTopics{});
  // Both topics carry the same stamps: the common interval keeps every IMU message.
  ASSERT_EQ(r.size(), imu.size());
  EXPECT_TRUE(r.channels.mag);
  EXPECT_NEAR(r.mean_rate(), 69.0, 0.5);
  EXPECT_NEAR(r.frames.back().t, 31.0, 0.1);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const SensorFrame& f = r.frames[i];
    const std::string where = "sample " + std::to_string(i);
    ASSERT_EQ(mag[i].ns, imu[i].ns);
    // The exporter's stamps are off by one nanosecond in about half the rows (its own
    // rounding: the bag's header stamps, read directly, are one ns lower there).
    EXPECT_NEAR(f.t, static_cast<double>(imu[i].ns - imu[0].ns) / 1e9, 1.5e-9) << where;
    // columns: orient_x..w, gyr_x..z (rad/s), acc_x..z (m/s²); mag_x..z (T)
    for (int k = 0; k < 3; ++k) {
      expect_rounds_to(f.gyro[k], imu[i].values[4 + k], where + " gyro");
      expect_rounds_to(f.acc[k], imu[i].values[7 + k], where + " acc");
      expect_rounds_to(f.mag[k] / 1e6, mag[i].values[k], where + " mag");
    }
  }
}

}  // namespace
}  // namespace tactile::sense
