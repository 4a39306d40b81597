#include "bag_file.hpp"

#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bag_format.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::sense::detail {
namespace {

// rosbag says "Error reading version line" for anything that is not a bag; looking at the
// first bytes ourselves lets the message say what the file is instead.
void check_bag_magic(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "file does not exist");
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "is a directory, not a ROS 1 bag file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  char head[16] = {};
  in.read(head, sizeof head);
  const std::string start(head, static_cast<std::size_t>(in.gcount()));
  const std::string magic = "#ROSBAG V2.0";
  if (start.rfind(magic, 0) == 0) return;
  if (!start.empty() && start.size() < magic.size() && magic.rfind(start, 0) == 0) {
    throw InputError(path, "truncated ROS 1 bag (ends inside its header line)");
  }
  if (start.rfind("#ROSBAG V", 0) == 0) {
    throw InputError(path, "is a ROS bag of an old format version (only V2.0 is read)");
  }
  if (start.rfind("SQLite format 3", 0) == 0) {
    throw InputError(path, "is an SQLite file (a ROS 2 bag?); only ROS 1 bags are read");
  }
  if (start.rfind("\x89MCAP", 0) == 0) {
    throw InputError(path, "is an MCAP file (a ROS 2 bag?); only ROS 1 bags are read");
  }
  throw InputError(path, start.empty() ? "file is empty, not a ROS 1 bag"
                                       : "not a ROS 1 bag (no '#ROSBAG V2.0' header line)");
}

}  // namespace

void open_bag(rosbag::Bag& bag, const std::string& path) {
  check_bag_magic(path);
  bag_format::check_bag_structure(path);  // rosbag allocates whatever a length says
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw InputError(path, "bag has no index (recording interrupted?); run 'rosbag reindex'");
  } catch (const std::exception& e) {
    throw InputError(path, std::string("truncated or corrupt ROS 1 bag (") + e.what() + ")");
  }
}

std::vector<rosbag::ConnectionInfo> bag_connections(rosbag::Bag& bag, const std::string& path) {
  std::vector<rosbag::ConnectionInfo> out;
  try {
    rosbag::View view(bag);
    for (const rosbag::ConnectionInfo* c : view.getConnections()) out.push_back(*c);
  } catch (...) {
    rethrow_read_error(path);
  }
  std::sort(
      out.begin(), out.end(),
      [](const rosbag::ConnectionInfo& a, const rosbag::ConnectionInfo& b) { return a.id < b.id; });
  return out;
}

std::size_t bag_message_count(rosbag::Bag& bag, const std::string& path) {
  try {
    return rosbag::View(bag).size();
  } catch (...) {
    rethrow_read_error(path);
  }
}

std::string describe_topics(const std::vector<rosbag::ConnectionInfo>& connections) {
  std::vector<std::string> seen;  // one entry per topic and type, in connection order
  for (const rosbag::ConnectionInfo& c : connections) {
    const std::string entry = c.topic + " (" + c.datatype + ")";
    if (std::find(seen.begin(), seen.end(), entry) == seen.end()) seen.push_back(entry);
  }
  if (seen.empty()) return "none";
  std::string out;
  for (const std::string& s : seen) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string topic_datatype(const std::vector<rosbag::ConnectionInfo>& connections,
                           const std::string& path, const std::string& topic,
                           const std::vector<std::string>& accepted,
                           const std::vector<std::string>& accepted_md5) {
  std::string found;
  for (const rosbag::ConnectionInfo& c : connections) {
    if (c.topic != topic) continue;
    const auto it = std::find(accepted.begin(), accepted.end(), c.datatype);
    if (it == accepted.end()) {
      std::string expected;
      for (const std::string& a : accepted) expected += (expected.empty() ? "" : " or ") + a;
      throw InputError(path,
                       "topic '" + topic + "' carries " + c.datatype + ", expected " + expected);
    }
    const std::string& md5 = accepted_md5[static_cast<std::size_t>(it - accepted.begin())];
    if (c.md5sum != md5) {
      throw InputError(path, "topic '" + topic + "' has a " + c.datatype +
                                 " definition of another version (md5 " + c.md5sum +
                                 ", this reader knows " + md5 + ")");
    }
    if (!found.empty() && found != c.datatype) {
      throw InputError(path, "topic '" + topic + "' mixes " + found + " and " + c.datatype);
    }
    found = c.datatype;
  }
  if (found.empty()) {
    throw InputError(path, "topic '" + topic + "' is not in the bag (its topics: " +
                               describe_topics(connections) + ")");
  }
  return found;
}

void rethrow_read_error(const std::string& path) {
  try {
    throw;
  } catch (const tactile::Error&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("truncated or corrupt ROS 1 bag (") + e.what() + ")");
  }
}

std::string format_stamp(std::int64_t nanoseconds) {
  const bool negative = nanoseconds < 0;
  const std::uint64_t ns = negative ? static_cast<std::uint64_t>(-(nanoseconds + 1)) + 1
                                    : static_cast<std::uint64_t>(nanoseconds);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%09llu s", negative ? "-" : "",
                static_cast<unsigned long long>(ns / 1000000000ull),
                static_cast<unsigned long long>(ns % 1000000000ull));
  return buffer;
}

}  // namespace tactile::sense::detail
