#pragma once
// Salvaging a ROS 1 bag that a crash cut short (`--salvage` of the commands that read bags,
// doc/rosbag.md). rosbag writes a bag's index (connection and chunk-info records) only when
// the bag is closed, and patches the size of a chunk into its header only when the chunk is
// finished: a recording killed mid-way has no index, and its last chunk has no size. Such a
// bag is refused by rosbag ("unindexed" or "truncated"); `rosbag reindex` needs ROS's Python
// tools. salvage_bag reads the bag record by record (format 2.0: http://wiki.ros.org/Bags/
// Format/2.0), keeps every complete chunk (none, bz2 or lz4 compressed), and writes a new,
// indexed bag holding exactly those chunks, which the readers then open as any other.
#include <cstddef>
#include <string>

namespace tactile::sense {

struct BagSalvageReport {
  bool intact = false;          // the bag opens as it is: nothing was salvaged or written
  std::size_t chunks = 0;       // complete chunks copied into the salvaged bag
  std::size_t messages = 0;     // messages in them
  std::size_t connections = 0;  // connections (topic + type) they use
  // Message records after the last complete chunk whose header is there (those of a
  // cut-off bz2 chunk as far as its data decompresses: whole 900 kB blocks only).
  std::size_t messages_dropped = 0;
  // A cut-off compressed chunk whose messages cannot be counted (lz4, or bz2 cut inside
  // its first block).
  bool uncounted_dropped = false;
  std::size_t bytes_dropped = 0;  // bytes after the last complete chunk
};

// Writes to `out` an indexed ROS 1 bag with every complete chunk of the bag `path`, unless
// `path` opens as it is (then report.intact is true and `out` is not written).
// Throws InputError(path, reason) for a file that is not a ROS 1 (V2.0) bag, a bag cut
// inside its header, and a bag without one complete chunk ("nothing to salvage").
BagSalvageReport salvage_bag(const std::string& path, const std::string& out);

// One line for the warning the commands print: "salvaged 3 complete chunks (1200 messages);
// dropped 57 messages (8212 bytes) after the last complete chunk".
std::string describe_salvage(const BagSalvageReport& report);

}  // namespace tactile::sense
