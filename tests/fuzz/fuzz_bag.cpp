// libFuzzer target for libsense's ROS 1 bag readers: the recording reader (Imu, magnetometer,
// joints, barometer), the PointCloud2 reader and --salvage (salvage_bag, then the recording
// reader on what it wrote). rosbag reads files by name: the input goes to a temporary .bag.
// A tactile::Error is the expected answer to bad bytes; any other exception escaping (from
// rosbag or the message deserialisers), a sanitizer report or a broken invariant is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_temp_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/sense/bag_point_cloud.hpp"
#include "tactile/sense/bag_recording.hpp"
#include "tactile/sense/bag_salvage.hpp"

namespace {

void check(const tactile::sense::Recording& r) {
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    if (!(r.frames[i].t > r.frames[i - 1].t)) std::abort();  // the reader promises this
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const tactile::fuzz::TempFile file(data, size, ".bag");
  tactile::sense::BagTopics topics;
  topics.joints = "/joint_states";
  topics.baro = "/barometer";
  try {
    check(tactile::sense::read_bag_recording(file.path(), topics));
  } catch (const tactile::Error&) {
  }
  try {
    tactile::sense::read_bag_point_cloud_message(file.path());
  } catch (const tactile::Error&) {
  }
  const std::string salvaged = file.path() + ".salvaged.bag";
  try {
    const tactile::sense::BagSalvageReport report =
        tactile::sense::salvage_bag(file.path(), salvaged);
    if (!report.intact) {
      if (report.chunks == 0) std::abort();  // salvage_bag throws rather than write nothing
      check(tactile::sense::read_bag_recording(salvaged, topics));
    }
  } catch (const tactile::Error&) {
  }
  std::remove(salvaged.c_str());
  return 0;
}
