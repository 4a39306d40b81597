#include "recording_options.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>

#include "tactile/sense/bag_salvage.hpp"
#include "tactile/sense/recording_io.hpp"

namespace tactile::cli {

void add_recording_options(CLI::App& app, RecordingSource& source, bool required) {
  auto* option = app.add_option("--recording", source.path,
                                "Sensor recording: our CSV (doc/formats.md) or a ROS 1 bag");
  if (required) option->required();
  app.add_option("--imu-topic", source.topics.imu, "Bag topic of sensor_msgs/Imu")
      ->capture_default_str();
  app.add_option("--mag-topic", source.topics.mag,
                 "Bag topic of sensor_msgs/MagneticField (empty: none)")
      ->capture_default_str();
  app.add_option(
      "--joints-topic", source.topics.joints,
      "Bag topic of sensor_msgs/JointState (empty: the bag's only JointState topic, if any)");
  app.add_option(
      "--baro-topic", source.topics.baro,
      "Bag topic of the barometer, std_msgs/Float32 or sensor_msgs/FluidPressure (empty: the bag's "
      "only FluidPressure topic, else its only Float32 topic named *baro*)");
  app.add_option("--bag-time", source.topics.time,
                 "Bag time stamps: header (the messages' own stamps) or record (when recorded)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, sense::BagTime>{
          {"header", sense::BagTime::header}, {"record", sense::BagTime::record}}));
  add_salvage_flag(app, source.salvage);
}

sense::Recording load_recording(const RecordingSource& source) {
  return read_salvaged(source.path, source.salvage, [&](const std::string& file) {
    return sense::read_recording(file, source.topics);
  });
}

void add_salvage_flag(CLI::App& app, bool& salvage) {
  app.add_flag("--salvage", salvage,
               "Read a ROS 1 bag cut short by a crash: its complete chunks, with a warning "
               "naming the messages dropped (doc/rosbag.md)");
}

SalvagedBag::SalvagedBag(const std::string& path, bool salvage) : read_path_(path) {
  if (!salvage) return;
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".bag") throw InputError("--salvage", "only for ROS 1 bags (.bag), not " + path);
  static std::atomic<int> counter{0};
  const std::string copy =
      (std::filesystem::temp_directory_path() / ("tactile-salvaged-" + std::to_string(::getpid()) +
                                                 "-" + std::to_string(counter++) + ".bag"))
          .string();
  const sense::BagSalvageReport report = sense::salvage_bag(path, copy);
  if (report.intact) return;
  read_path_ = copy;
  temporary_ = true;
  std::fprintf(stderr, "tactile: warning: %s: %s\n", path.c_str(),
               sense::describe_salvage(report).c_str());
}

SalvagedBag::~SalvagedBag() {
  if (!temporary_) return;
  std::error_code ec;
  std::filesystem::remove(read_path_, ec);
}

}  // namespace tactile::cli
