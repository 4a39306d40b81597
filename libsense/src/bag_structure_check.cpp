// The structure check open_bag runs before rosbag reads a file (bag_format.hpp).
#include <algorithm>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "bag_format.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::sense::detail::bag_format {
namespace {

struct RecordHead {
  std::uint64_t pos = 0;
  std::uint8_t op = 0;
  Fields fields;
  std::uint64_t data_length = 0;
  std::uint64_t end = 0;  // where the next record starts
};

class BagWalker {
 public:
  explicit BagWalker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path, "cannot be opened for reading");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }

  std::uint64_t size() const { return size_; }

  [[noreturn]] void corrupt(const std::string& why) const {
    throw InputError(path_, "truncated or corrupt ROS 1 bag (" + why + ")");
  }

  // The record starting at `pos` (< size()): its header and lengths, checked against the
  // file's end.
  RecordHead read(std::uint64_t pos) {
    RecordHead r;
    r.pos = pos;
    const std::string at = "the record at byte " + std::to_string(pos);
    const std::uint32_t header_length = length_at(pos, at);
    if (header_length > kMaxRecordPart || header_length > size_ - pos - 4) {
      corrupt(at + " has a header of " + std::to_string(header_length) +
              " bytes, past the end of the file");
    }
    std::string header(header_length, '\0');
    in_.read(header.data(), header_length);
    const std::optional<Fields> fields = parse_fields(header);
    if (!in_ || !fields || !op_of(*fields)) corrupt(at + " has a malformed header");
    r.fields = *fields;
    r.op = *op_of(r.fields);
    const std::uint64_t data_at = pos + 4 + header_length;
    if (size_ - data_at < 4) corrupt(at + " is cut before its data length");
    r.data_length = length_at(data_at, at);
    if (r.data_length > kMaxRecordPart || r.data_length > size_ - data_at - 4) {
      corrupt(at + " has " + std::to_string(r.data_length) +
              " data bytes, past the end of the file");
    }
    r.end = data_at + 4 + r.data_length;
    return r;
  }

 private:
  std::uint32_t length_at(std::uint64_t pos, const std::string& at) {
    if (size_ - pos < 4) corrupt(at + " is cut inside its length");
    char bytes[4];
    in_.seekg(static_cast<std::streamoff>(pos));
    if (!in_.read(bytes, 4)) corrupt(at + " cannot be read");
    return u32(bytes);
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

void check_chunk(const BagWalker& walk, const RecordHead& r) {
  const auto compression = r.fields.find("compression");
  const std::optional<std::uint32_t> size = u32_field(r.fields, "size");
  const std::string at = "the chunk at byte " + std::to_string(r.pos);
  if (compression == r.fields.end() ||
      (compression->second != "none" && compression->second != "bz2" &&
       compression->second != "lz4")) {
    walk.corrupt(at + " has no known compression");
  }
  if (!size || *size > kMaxRecordPart) walk.corrupt(at + " has no plausible uncompressed size");
  if (compression->second == "none" && *size != r.data_length) {
    walk.corrupt(at + " is uncompressed but its size differs from its data");
  }
}

// Index data (12 bytes an entry) and chunk info (8 bytes a connection) hold `count` entries.
void check_count(const BagWalker& walk, const RecordHead& r, std::uint64_t entry_bytes) {
  const std::optional<std::uint32_t> count = u32_field(r.fields, "count");
  if (!count || r.data_length != entry_bytes * *count) {
    walk.corrupt("the " + std::string(r.op == kOpIndex ? "index" : "chunk info") +
                 " record at byte " + std::to_string(r.pos) +
                 " has a count its data does not hold");
  }
}

// rosbag reads, from the index position on, `conn_count` connection records and then
// `chunk_count` chunk info records; after each chunk, one index record per connection
// the chunk info lists.
void check_index(const BagWalker& walk, const std::vector<RecordHead>& records,
                 const Fields& bag_header, std::uint64_t index_pos) {
  const std::optional<std::uint32_t> connections = u32_field(bag_header, "conn_count");
  const std::optional<std::uint32_t> chunks = u32_field(bag_header, "chunk_count");
  if (!connections || !chunks) walk.corrupt("the bag header has no connection or chunk count");
  // The records are in file order: find a position by binary search.
  const auto record_at = [&](std::uint64_t pos) {
    const auto it =
        std::lower_bound(records.begin(), records.end(), pos,
                         [](const RecordHead& r, std::uint64_t p) { return r.pos < p; });
    return it != records.end() && it->pos == pos ? static_cast<std::size_t>(it - records.begin())
                                                 : records.size();
  };
  std::size_t i = record_at(index_pos);
  if (i == records.size() && (index_pos != walk.size() || *connections + *chunks > 0)) {
    walk.corrupt("the index position " + std::to_string(index_pos) + " is not a record");
  }
  const std::string after = "after the index position " + std::to_string(index_pos);
  for (std::uint64_t k = 0; k < *connections; ++k, ++i) {
    if (i >= records.size() || records[i].op != kOpConnection) {
      walk.corrupt(after + ", fewer connection records than the header's " +
                   std::to_string(*connections));
    }
  }
  for (std::uint64_t k = 0; k < *chunks; ++k, ++i) {
    if (i >= records.size() || records[i].op != kOpChunkInfo) {
      walk.corrupt(after + ", fewer chunk info records than the header's " +
                   std::to_string(*chunks));
    }
    const std::optional<std::uint64_t> chunk_pos = u64_field(records[i].fields, "chunk_pos");
    const std::size_t c = chunk_pos ? record_at(*chunk_pos) : records.size();
    if (c == records.size() || records[c].op != kOpChunk) {
      walk.corrupt("the chunk info at byte " + std::to_string(records[i].pos) +
                   " points to no chunk");
    }
    const std::uint64_t listed = records[i].data_length / 8;
    for (std::uint64_t k2 = 1; k2 <= listed; ++k2) {
      if (c + k2 >= records.size() || records[c + k2].op != kOpIndex) {
        walk.corrupt("the chunk at byte " + std::to_string(records[c].pos) +
                     " is followed by fewer index records than its chunk info lists");
      }
    }
  }
}

}  // namespace

void check_bag_structure(const std::string& path) {
  BagWalker walk(path);
  if (walk.size() <= kMagicSize) walk.corrupt("no bag header record");
  RecordHead header = walk.read(kMagicSize);
  if (header.op != kOpBagHeader) walk.corrupt("the first record is not the bag header");
  const std::optional<std::uint64_t> index_pos = u64_field(header.fields, "index_pos");
  if (!index_pos) walk.corrupt("the bag header has no index position");
  if (*index_pos == 0) return;  // never indexed (interrupted): rosbag says so
  const std::uint64_t first = header.end;
  std::vector<RecordHead> records;
  records.push_back(std::move(header));
  for (std::uint64_t pos = first; pos < walk.size();) {
    records.push_back(walk.read(pos));
    const RecordHead& r = records.back();
    if (r.op == kOpChunk) check_chunk(walk, r);
    if (r.op == kOpIndex) check_count(walk, r, 12);
    if (r.op == kOpChunkInfo) check_count(walk, r, 8);
    pos = r.end;
  }
  check_index(walk, records, records.front().fields, *index_pos);
}

}  // namespace tactile::sense::detail::bag_format
