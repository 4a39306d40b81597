#include "tactile/sense/bag_salvage.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"
#include "tactile/sense/bag_recording.hpp"
#include "test_support.hpp"

namespace tactile::sense {
namespace {

namespace fs = std::filesystem;

constexpr int kMessages = 200;
constexpr std::uint32_t kChunkThreshold = 4096;  // bytes: about a dozen Imu messages a chunk

sensor_msgs::Imu imu_msg(int k) {
  sensor_msgs::Imu m;
  m.header.stamp.fromNSec(1000000000000ull + static_cast<std::uint64_t>(k) * 10000000ull);
  m.header.frame_id = "imu";
  m.angular_velocity.x = 0.001 * k;
  m.linear_acceleration.z = 9.81;
  return m;
}

BagTopics imu_only() {
  BagTopics t;
  t.mag.clear();
  return t;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A top-level record of a bag file: where it starts and ends, and its op code.
struct TopRecord {
  std::size_t start, data_start, end;
  std::uint8_t op;
};
std::uint32_t u32_at(const std::string& b, std::size_t p) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + p, 4);
  return v;
}
// The records after the version line (an independent, minimal reader of format 2.0).
std::vector<TopRecord> top_records(const std::string& b) {
  std::vector<TopRecord> out;
  std::size_t p = 13;
  while (p + 8 <= b.size()) {
    const std::uint32_t header_length = u32_at(b, p);
    std::uint8_t op = 0;
    for (std::size_t q = p + 4; q < p + 4 + header_length;) {
      const std::uint32_t field_length = u32_at(b, q);
      if (b.compare(q + 4, 3, "op=") == 0) op = static_cast<std::uint8_t>(b[q + 7]);
      q += 4 + field_length;
    }
    const std::size_t data_start = p + 8 + header_length;
    const std::size_t end = data_start + u32_at(b, p + 4 + header_length);
    out.push_back({p, data_start, end, op});
    p = end;
  }
  return out;
}

class BagSalvageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tactile_bag_salvage_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write_bag(const std::string& name,
                        rosbag::CompressionType compression = rosbag::compression::Uncompressed) {
    rosbag::Bag bag(path(name), rosbag::bagmode::Write);
    bag.setCompression(compression);
    bag.setChunkThreshold(kChunkThreshold);
    for (int k = 0; k < kMessages; ++k) {
      bag.write("/imu/data_raw", imu_msg(k).header.stamp, imu_msg(k));
    }
    bag.close();
    return read_bytes(path(name));
  }
  fs::path dir_;
};

// The salvaged recording is the first `n` messages of the whole one, sample for sample.
void expect_first_messages(const Recording& r, std::size_t n) {
  ASSERT_EQ(r.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(r.frames[i].t, 0.01 * static_cast<double>(i));
    EXPECT_DOUBLE_EQ(r.frames[i].gyro.x(), 0.001 * static_cast<double>(i));
  }
}

TEST_F(BagSalvageTest, IntactBagIsReportedAndNotRewritten) {
  write_bag("whole.bag");
  const BagSalvageReport report = salvage_bag(path("whole.bag"), path("out.bag"));
  EXPECT_TRUE(report.intact);
  EXPECT_FALSE(fs::exists(path("out.bag")));
}

// What a crash leaves: no index (index_pos 0), and the last chunk's header still with the
// size 0 rosbag writes first, followed by that chunk's records written straight to the file.
TEST_F(BagSalvageTest, BagOfACrashKeepsItsCompleteChunksAndCountsTheMessagesDropped) {
  const std::string bytes = write_bag("whole.bag");
  std::vector<TopRecord> chunks;
  for (const TopRecord& r : top_records(bytes)) {
    if (r.op == 0x05) chunks.push_back(r);
  }
  ASSERT_GE(chunks.size(), 5u);
  const TopRecord& open = chunks[3];  // the crash happened while chunk 3 was being written
  // Messages before chunk 3: the index records after each chunk say how many.
  const BagSalvageReport whole_before = [&] {
    write_bytes(path("three.bag"), bytes.substr(0, open.start));
    return salvage_bag(path("three.bag"), path("three_out.bag"));
  }();
  ASSERT_EQ(whole_before.chunks, 3u);
  ASSERT_EQ(whole_before.messages_dropped, 0u);

  std::string crashed = bytes.substr(0, open.start);
  // The bag header's index_pos (its first field after op) back to 0, as before close().
  const std::size_t index_pos = crashed.find("index_pos=");
  ASSERT_NE(index_pos, std::string::npos);
  std::memset(crashed.data() + index_pos + 10, 0, 8);
  // The unfinished chunk: header fields with size 0, data length 0, then its records.
  const std::string header = bytes.substr(open.start + 4, open.data_start - open.start - 8);
  std::string patched = header;
  const std::size_t size_field = patched.find("size=");
  ASSERT_NE(size_field, std::string::npos);
  std::memset(patched.data() + size_field + 5, 0, 4);
  const std::uint32_t header_length = static_cast<std::uint32_t>(patched.size()), zero = 0;
  crashed.append(reinterpret_cast<const char*>(&header_length), 4);
  crashed += patched;
  crashed.append(reinterpret_cast<const char*>(&zero), 4);
  const std::string records = bytes.substr(open.data_start, open.end - open.data_start);
  crashed += records.substr(0, records.size() - 7);  // the last record cut mid-way
  write_bytes(path("crashed.bag"), crashed);

  testing::expect_input_error([&] { read_bag_recording(path("crashed.bag"), imu_only()); },
                              path("crashed.bag"), "run 'rosbag reindex'");
  const BagSalvageReport report = salvage_bag(path("crashed.bag"), path("salvaged.bag"));
  EXPECT_FALSE(report.intact);
  EXPECT_EQ(report.chunks, 3u);
  EXPECT_EQ(report.messages, whole_before.messages);
  EXPECT_EQ(report.connections, 1u);
  EXPECT_FALSE(report.uncounted_dropped);
  EXPECT_EQ(report.bytes_dropped, crashed.size() - open.start);
  // Every message record of chunk 3 (the last one cut, but its header is there).
  std::size_t in_chunk = 0;
  for (std::size_t p = 0; p + 8 <= records.size();) {
    const std::uint32_t h = u32_at(records, p);
    if (records.find("op=\x02", p + 4) < p + 4 + h) ++in_chunk;
    p += 8 + h + u32_at(records, p + 4 + h);
  }
  EXPECT_EQ(report.messages_dropped, in_chunk);
  EXPECT_GT(in_chunk, 0u);
  expect_first_messages(read_bag_recording(path("salvaged.bag"), imu_only()), report.messages);
  EXPECT_NE(describe_salvage(report).find("dropped " + std::to_string(in_chunk) + " messages"),
            std::string::npos)
      << describe_salvage(report);
}

TEST_F(BagSalvageTest, BagCutAnywhereKeepsTheChunksBeforeTheCut) {
  for (const auto compression :
       {rosbag::compression::Uncompressed, rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    SCOPED_TRACE("compression " + std::to_string(static_cast<int>(compression)));
    const std::string bytes = write_bag("whole.bag", compression);
    std::size_t chunks_before = 0, last_chunk_end = 0;
    const std::size_t cut = bytes.size() * 3 / 5;
    std::uint8_t cut_op = 0;  // the record the cut falls in
    for (const TopRecord& r : top_records(bytes)) {
      if (r.op == 0x05 && r.end <= cut) ++chunks_before;
      if (r.end <= cut) last_chunk_end = r.end;
      if (r.start < cut && cut < r.end) cut_op = r.op;
    }
    ASSERT_GE(chunks_before, 2u);
    write_bytes(path("cut.bag"), bytes.substr(0, cut));
    const BagSalvageReport report = salvage_bag(path("cut.bag"), path("salvaged.bag"));
    SCOPED_TRACE(describe_salvage(report));
    EXPECT_EQ(report.chunks, chunks_before);
    EXPECT_GT(report.messages, 0u);
    EXPECT_LT(report.messages, static_cast<std::size_t>(kMessages));
    EXPECT_EQ(report.bytes_dropped, cut - last_chunk_end);
    if (cut_op != 0x05) {  // cut inside the index records after a complete chunk
      EXPECT_EQ(report.messages_dropped, 0u);
      EXPECT_FALSE(report.uncounted_dropped);
    } else if (compression == rosbag::compression::Uncompressed) {
      EXPECT_FALSE(report.uncounted_dropped);
      EXPECT_GT(report.messages_dropped, 0u);
      EXPECT_LE(report.messages + report.messages_dropped, static_cast<std::size_t>(kMessages));
    } else {  // counted as far as the cut chunk decodes, else said to be uncounted
      EXPECT_TRUE(report.uncounted_dropped || report.messages_dropped > 0);
      EXPECT_LE(report.messages + report.messages_dropped, static_cast<std::size_t>(kMessages));
    }
    expect_first_messages(read_bag_recording(path("salvaged.bag"), imu_only()), report.messages);
  }
}

TEST_F(BagSalvageTest, NothingToSalvageIsAnInputError) {
  const std::string bytes = write_bag("whole.bag");
  write_bytes(path("header.bag"), bytes.substr(0, 100));
  testing::expect_input_error([&] { salvage_bag(path("header.bag"), path("out.bag")); },
                              path("header.bag"), "nothing to salvage");
  const std::vector<TopRecord> records = top_records(bytes);
  ASSERT_GE(records.size(), 2u);
  write_bytes(path("one.bag"), bytes.substr(0, records[1].start + 100));  // inside chunk 0
  testing::expect_input_error([&] { salvage_bag(path("one.bag"), path("out.bag")); },
                              path("one.bag"), "no complete chunk");
  write_bytes(path("text.bag"), "not a bag at all");
  testing::expect_input_error([&] { salvage_bag(path("text.bag"), path("out.bag")); },
                              path("text.bag"), "not a ROS 1 bag");
  EXPECT_FALSE(fs::exists(path("out.bag")));
}

}  // namespace
}  // namespace tactile::sense
