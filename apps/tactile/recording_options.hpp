#pragma once
// The options every command that reads a sensor recording shares: the file (.csv or .bag)
// and, for bags, the topics of each stream.
#include <CLI/CLI.hpp>
#include <string>

#include "tactile/geom/error.hpp"
#include "tactile/sense/bag_recording.hpp"
#include "tactile/sense/sensor_frame.hpp"

namespace tactile::cli {

struct RecordingSource {
  std::string path;
  sense::BagTopics topics;
  bool salvage = false;  // --salvage: read the complete chunks of a bag cut short
};

// Adds --recording (required when `required`), --imu-topic, --mag-topic, --joints-topic,
// --baro-topic, --bag-time and --salvage to `app`.
void add_recording_options(CLI::App& app, RecordingSource& source, bool required = true);

// Reads the recording the options name (sense::read_recording), through SalvagedBag.
sense::Recording load_recording(const RecordingSource& source);

// Adds the --salvage flag (for commands that read a .bag).
void add_salvage_flag(CLI::App& app, bool& salvage);

// --salvage of a .bag (sense::salvage_bag): a bag cut short by a crash is rewritten with its
// complete chunks into a temporary file, removed again when this object goes, and a warning
// naming the messages dropped goes to stderr; an intact bag is read as it is. Without
// --salvage, or for another file, path() is the file itself. --salvage on a file that is not
// a .bag is an InputError.
class SalvagedBag {
 public:
  SalvagedBag(const std::string& path, bool salvage);
  ~SalvagedBag();
  SalvagedBag(const SalvagedBag&) = delete;
  SalvagedBag& operator=(const SalvagedBag&) = delete;
  const std::string& path() const { return read_path_; }

 private:
  std::string read_path_;
  bool temporary_ = false;
};

// read(file) on `path` or on its salvaged copy; errors about the copy name `path`.
template <typename Read>
auto read_salvaged(const std::string& path, bool salvage, Read&& read) -> decltype(read(path)) {
  const SalvagedBag bag(path, salvage);
  try {
    return read(bag.path());
  } catch (const InputError& e) {
    if (bag.path() != path && e.where() == bag.path()) {
      throw InputError(path, e.reason() + " (in the salvaged chunks)");
    }
    throw;
  }
}

}  // namespace tactile::cli
