#pragma once
// The record layout of ROS 1 bags, format 2.0 (http://wiki.ros.org/Bags/Format/2.0): what
// --salvage (bag_salvage.cpp) parses itself and what open_bag checks before rosbag reads
// a file (bag_structure_check.cpp). Private to libsense.
//
// A bag is the line "#ROSBAG V2.0\n", then records: a 4-byte header length, the header
// (fields, each a 4-byte length and "name=value"), a 4-byte data length, the data. All
// integers little-endian.
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>

namespace tactile::sense::detail::bag_format {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
// Record op codes.
constexpr std::uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                       kOpChunkInfo = 0x06, kOpConnection = 0x07;
// Larger records are corruption, not data (rosbag's chunks are 768 KB by default).
constexpr std::uint32_t kMaxRecordPart = 1u << 30;

inline std::uint32_t u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // the format is little-endian, as is every machine this builds on
  return v;
}

// A record's header fields; nullopt when they are malformed.
using Fields = std::map<std::string, std::string>;
inline std::optional<Fields> parse_fields(const std::string& header) {
  Fields fields;
  std::size_t p = 0;
  while (p < header.size()) {
    if (header.size() - p < 4) return std::nullopt;
    const std::uint32_t length = u32(header.data() + p);
    p += 4;
    if (length > header.size() - p) return std::nullopt;
    const std::string field = header.substr(p, length);
    p += length;
    const std::size_t eq = field.find('=');
    if (eq == std::string::npos) return std::nullopt;
    fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return fields;
}

inline std::optional<std::uint8_t> op_of(const Fields& f) {
  const auto it = f.find("op");
  if (it == f.end() || it->second.size() != 1) return std::nullopt;
  return static_cast<std::uint8_t>(it->second[0]);
}
inline std::optional<std::uint32_t> u32_field(const Fields& f, const char* name) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 4) return std::nullopt;
  return u32(it->second.data());
}
inline std::optional<std::uint64_t> u64_field(const Fields& f, const char* name) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 8) return std::nullopt;
  return (static_cast<std::uint64_t>(u32(it->second.data() + 4)) << 32) | u32(it->second.data());
}
// A ROS time (sec, nsec) as one ordered 64-bit number, sec in the high half.
inline std::optional<std::uint64_t> time_field(const Fields& f, const char* name) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != 8) return std::nullopt;
  return (static_cast<std::uint64_t>(u32(it->second.data())) << 32) | u32(it->second.data() + 4);
}

// Walks the top-level records of the bag at `path` (which starts with kMagic) and throws
// InputError(path, "truncated or corrupt ROS 1 bag (...)") where rosbag would trust a
// length or an offset that the file cannot hold: a record running past the end of the
// file or longer than kMaxRecordPart, an index position or a chunk position that is no
// record of the right kind, a chunk of unknown compression or of an uncompressed size
// beyond kMaxRecordPart (rosbag allocates these sizes as they stand; a mutated length made
// it ask for 2.3 GB). A bag whose header says it has no index (a recording that was
// interrupted) passes: rosbag itself reports that. Reads the headers only.
void check_bag_structure(const std::string& path);

}  // namespace tactile::sense::detail::bag_format
