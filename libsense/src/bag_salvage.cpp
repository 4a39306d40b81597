#include "tactile/sense/bag_salvage.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include "bag_file.hpp"
#include "bag_format.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::sense {
namespace {

using namespace detail::bag_format;

constexpr std::size_t kBagHeaderRecordSize = 4096;  // rosbag pads the bag header record to this

void put_u32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }
void put_u64(std::string& s, std::uint64_t v) { s.append(reinterpret_cast<const char*>(&v), 8); }

std::string field(const std::string& name, const std::string& value) {
  std::string s;
  put_u32(s, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  return s + name + "=" + value;
}
std::string u32_value(std::uint32_t v) {
  std::string s;
  put_u32(s, v);
  return s;
}
std::string u64_value(std::uint64_t v) {
  std::string s;
  put_u64(s, v);
  return s;
}
std::string time_value(std::uint64_t t) {
  std::string s;
  put_u32(s, static_cast<std::uint32_t>(t >> 32));
  put_u32(s, static_cast<std::uint32_t>(t & 0xffffffffu));
  return s;
}
std::string record(const std::string& header, const std::string& data) {
  std::string s;
  put_u32(s, static_cast<std::uint32_t>(header.size()));
  s += header;
  put_u32(s, static_cast<std::uint32_t>(data.size()));
  return s + data;
}

// One record read from the file: header fields and data, or why it could not be.
struct RawRecord {
  enum Status { ok, end, cut, corrupt } status = end;
  Fields fields;
  std::string header;  // the raw header bytes
  std::string data;    // when cut inside the data: the bytes there are
};

RawRecord read_record(std::istream& in, std::size_t remaining) {
  RawRecord r;
  if (remaining == 0) return r;
  char length[4];
  if (remaining < 4 || !in.read(length, 4)) {
    r.status = RawRecord::cut;
    return r;
  }
  const std::uint32_t header_length = u32(length);
  if (header_length > kMaxRecordPart) {
    r.status = RawRecord::corrupt;
    return r;
  }
  if (remaining - 4 < header_length) {
    r.status = RawRecord::cut;
    return r;
  }
  r.header.resize(header_length);
  in.read(r.header.data(), header_length);
  const std::optional<Fields> fields = parse_fields(r.header);
  if (!fields || !op_of(*fields)) {
    r.status = RawRecord::corrupt;
    return r;
  }
  r.fields = *fields;
  if (remaining - 4 - header_length < 4 || !in.read(length, 4)) {
    r.status = RawRecord::cut;
    return r;
  }
  const std::uint32_t data_length = u32(length);
  if (data_length > kMaxRecordPart) {
    r.status = RawRecord::corrupt;
    return r;
  }
  if (remaining - 8 - header_length < data_length) {
    r.data.resize(remaining - 8 - header_length);
    in.read(r.data.data(), static_cast<std::streamsize>(r.data.size()));
    r.status = RawRecord::cut;
    return r;
  }
  r.data.resize(data_length);
  in.read(r.data.data(), data_length);
  r.status = in ? RawRecord::ok : RawRecord::cut;
  return r;
}

std::optional<std::string> decompress(const std::string& compression, const std::string& data,
                                      std::uint32_t size) {
  if (compression == "none") {
    if (data.size() != size) return std::nullopt;
    return data;
  }
  std::string out(size, '\0');
  unsigned int out_size = size;
  std::string in = data;  // both C interfaces take non-const input
  if (compression == "bz2") {
    if (BZ2_bzBuffToBuffDecompress(out.data(), &out_size, in.data(),
                                   static_cast<unsigned int>(in.size()), 0, 0) != BZ_OK) {
      return std::nullopt;
    }
  } else if (compression == "lz4") {
    if (roslz4_buffToBuffDecompress(in.data(), static_cast<unsigned int>(in.size()), out.data(),
                                    &out_size) != ROSLZ4_OK) {
      return std::nullopt;
    }
  } else {
    return std::nullopt;
  }
  if (out_size != size) return std::nullopt;
  return out;
}

// What bz2 data cut short decompresses to, as far as it goes (streaming, errors end it).
std::string bz2_prefix(const std::string& data, std::uint32_t size) {
  std::string out(size, '\0');
  std::string in = data;
  bz_stream s;
  std::memset(&s, 0, sizeof s);
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return {};
  s.next_in = in.data();
  s.avail_in = static_cast<unsigned int>(in.size());
  s.next_out = out.data();
  s.avail_out = size;
  while (s.avail_in > 0 && s.avail_out > 0) {
    const unsigned int before = s.avail_in;
    if (BZ2_bzDecompress(&s) != BZ_OK || s.avail_in == before) break;
  }
  out.resize(size - s.avail_out);
  BZ2_bzDecompressEnd(&s);
  return out;
}

struct Connection {
  std::string topic;
  std::string data;  // the connection header (topic, type, md5sum, message_definition, ...)
};
struct IndexEntry {
  std::uint64_t time;
  std::uint32_t offset;  // of the message record in the uncompressed chunk
};
// What one complete chunk holds.
struct ChunkContent {
  std::map<std::uint32_t, std::vector<IndexEntry>> index;  // by connection id
  std::map<std::uint32_t, Connection> connections;         // connection records inside it
  std::uint64_t start = ~std::uint64_t{0}, end = 0;
  std::size_t messages = 0;
};

// The records of an uncompressed chunk; nullopt when any is malformed.
std::optional<ChunkContent> parse_chunk(const std::string& d) {
  ChunkContent c;
  std::size_t p = 0;
  while (p < d.size()) {
    if (d.size() - p < 8) return std::nullopt;
    const std::uint32_t header_length = u32(d.data() + p);
    if (header_length > d.size() - p - 8) return std::nullopt;
    const std::optional<Fields> fields = parse_fields(d.substr(p + 4, header_length));
    const std::uint32_t data_length = u32(d.data() + p + 4 + header_length);
    if (!fields || data_length > d.size() - p - 8 - header_length) return std::nullopt;
    const std::optional<std::uint8_t> op = op_of(*fields);
    const std::optional<std::uint32_t> conn = u32_field(*fields, "conn");
    if (!op || !conn) return std::nullopt;
    if (*op == kOpMessage) {
      const std::optional<std::uint64_t> time = time_field(*fields, "time");
      if (!time) return std::nullopt;
      c.index[*conn].push_back({*time, static_cast<std::uint32_t>(p)});
      c.start = std::min(c.start, *time);
      c.end = std::max(c.end, *time);
      ++c.messages;
    } else if (*op == kOpConnection) {
      const auto topic = fields->find("topic");
      if (topic == fields->end()) return std::nullopt;
      c.connections[*conn] = {topic->second, d.substr(p + 8 + header_length, data_length)};
    } else {
      return std::nullopt;
    }
    p += 8 + header_length + data_length;
  }
  return c;
}

// Message records whose header is complete at the start of cut-off uncompressed chunk data.
std::size_t count_messages(const std::string& d) {
  std::size_t count = 0, p = 0;
  while (d.size() - p >= 4) {
    const std::uint32_t header_length = u32(d.data() + p);
    if (header_length > d.size() - p - 4) break;
    const std::optional<Fields> fields = parse_fields(d.substr(p + 4, header_length));
    if (!fields) break;
    if (op_of(*fields) == kOpMessage) ++count;
    if (d.size() - p - 4 - header_length < 4) break;
    const std::uint32_t data_length = u32(d.data() + p + 4 + header_length);
    if (data_length > d.size() - p - 8 - header_length) break;
    p += 8 + header_length + data_length;
  }
  return count;
}

bool opens_as_is(const std::string& path) {
  try {
    rosbag::Bag bag;
    detail::open_bag(bag, path);
    detail::bag_message_count(bag, path);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

BagSalvageReport salvage_bag(const std::string& path, const std::string& out) {
  BagSalvageReport report;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  in.seekg(0, std::ios::end);
  const std::size_t size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::string magic(kMagicSize, '\0');
  if (size < kMagicSize || !in.read(magic.data(), kMagicSize) || magic != kMagic) {
    throw InputError(path, "not a ROS 1 bag (no '#ROSBAG V2.0' header line): nothing to salvage");
  }
  if (opens_as_is(path)) {
    report.intact = true;
    return report;
  }
  std::size_t pos = kMagicSize;
  const RawRecord bag_header = read_record(in, size - pos);
  if (bag_header.status != RawRecord::ok || op_of(bag_header.fields) != kOpBagHeader) {
    throw InputError(path, "bag cut or corrupt inside its header record: nothing to salvage");
  }
  pos += 8 + bag_header.header.size() + bag_header.data.size();

  std::string body;  // the salvaged chunks, each followed by its index records
  std::string chunk_infos;
  std::map<std::uint32_t, Connection> connections;
  const std::uint64_t body_start = kMagicSize + kBagHeaderRecordSize;
  bool open_chunk = false;  // an unfinished chunk: rosbag writes its records unframed
  // Everything from the first record not kept to the end of the file is dropped.
  const auto drop = [&](std::size_t from) {
    if (report.bytes_dropped == 0) report.bytes_dropped = size - from;
  };
  while (true) {
    const std::size_t record_start = pos;
    const RawRecord r = read_record(in, size - pos);
    if (r.status == RawRecord::end) break;
    if (r.status != RawRecord::ok) {
      if (r.status == RawRecord::cut && op_of(r.fields) == kOpMessage && open_chunk) {
        ++report.messages_dropped;
      } else if (r.status == RawRecord::cut && op_of(r.fields) == kOpChunk) {
        const auto compression = r.fields.find("compression");
        const std::optional<std::uint32_t> chunk_size = u32_field(r.fields, "size");
        if (compression != r.fields.end() && compression->second == "none") {
          report.messages_dropped += count_messages(r.data);
        } else if (compression != r.fields.end() && compression->second == "bz2" && chunk_size) {
          // bzip2 decodes whole blocks (900 kB): a chunk cut inside its only block gives
          // nothing, and its messages stay uncounted.
          const std::size_t counted = count_messages(bz2_prefix(r.data, *chunk_size));
          report.messages_dropped += counted;
          report.uncounted_dropped = counted == 0;
        } else {
          report.uncounted_dropped = true;
        }
      }
      drop(record_start);
      break;
    }
    pos += 8 + r.header.size() + r.data.size();
    const std::uint8_t op = *op_of(r.fields);
    if (open_chunk) {  // the unfinished chunk's own records: counted, not kept
      if (op == kOpMessage) ++report.messages_dropped;
      if (op == kOpMessage || op == kOpConnection) continue;
      drop(record_start);
      break;
    }
    if (op == kOpIndex) continue;                          // rebuilt below from the chunk itself
    if (op == kOpConnection || op == kOpChunkInfo) break;  // the index section: chunks are done
    if (op != kOpChunk) {
      drop(record_start);
      break;
    }
    const auto compression = r.fields.find("compression");
    const std::optional<std::uint32_t> chunk_size = u32_field(r.fields, "size");
    if (compression == r.fields.end() || !chunk_size) {
      drop(record_start);
      break;
    }
    if (r.data.empty() && *chunk_size == 0) {  // the header rosbag had not yet patched
      open_chunk = compression->second == "none";
      report.uncounted_dropped = !open_chunk;
      drop(record_start);
      if (!open_chunk) break;
      continue;
    }
    const std::optional<std::string> plain = decompress(compression->second, r.data, *chunk_size);
    const std::optional<ChunkContent> content = plain ? parse_chunk(*plain) : std::nullopt;
    if (!content || content->messages == 0) {
      report.uncounted_dropped = !plain || compression->second != "none";
      drop(record_start);
      break;
    }
    // Kept: the chunk record as it was, then one index record per connection.
    const std::uint64_t chunk_pos = body_start + body.size();
    body += record(r.header, r.data);
    std::string counts;
    for (const auto& [conn, entries] : content->index) {
      std::string data;
      for (const IndexEntry& e : entries) {
        data += time_value(e.time);
        put_u32(data, e.offset);
      }
      body += record(field("op", std::string(1, static_cast<char>(kOpIndex))) +
                         field("ver", u32_value(1)) + field("conn", u32_value(conn)) +
                         field("count", u32_value(static_cast<std::uint32_t>(entries.size()))),
                     data);
      put_u32(counts, conn);
      put_u32(counts, static_cast<std::uint32_t>(entries.size()));
    }
    chunk_infos +=
        record(field("op", std::string(1, static_cast<char>(kOpChunkInfo))) +
                   field("ver", u32_value(1)) + field("chunk_pos", u64_value(chunk_pos)) +
                   field("start_time", time_value(content->start)) +
                   field("end_time", time_value(content->end)) +
                   field("count", u32_value(static_cast<std::uint32_t>(content->index.size()))),
               counts);
    for (const auto& [conn, c] : content->connections) connections.emplace(conn, c);
    ++report.chunks;
    report.messages += content->messages;
  }
  if (report.chunks == 0) {
    throw InputError(path, "no complete chunk in the bag: nothing to salvage (" +
                               std::to_string(report.messages_dropped) +
                               " messages in the cut-off chunk)");
  }
  // Connections used by the kept chunks must be defined by one of them.
  std::string connection_records;
  for (const auto& [conn, c] : connections) {
    connection_records += record(field("op", std::string(1, static_cast<char>(kOpConnection))) +
                                     field("conn", u32_value(conn)) + field("topic", c.topic),
                                 c.data);
  }
  report.connections = connections.size();
  const std::string header_fields =
      field("op", std::string(1, static_cast<char>(kOpBagHeader))) +
      field("index_pos", u64_value(body_start + body.size())) +
      field("conn_count", u32_value(static_cast<std::uint32_t>(connections.size()))) +
      field("chunk_count", u32_value(static_cast<std::uint32_t>(report.chunks)));
  const std::string padding(kBagHeaderRecordSize - 8 - header_fields.size(), ' ');
  geom::write_file_atomically(out, [&](std::ostream& o) {
    o << kMagic << record(header_fields, padding) << body << connection_records << chunk_infos;
  });
  return report;
}

std::string describe_salvage(const BagSalvageReport& r) {
  if (r.intact) return "the bag is intact: nothing to salvage";
  std::string s = "salvaged " + std::to_string(r.chunks) + " complete chunk" +
                  (r.chunks == 1 ? "" : "s") + " (" + std::to_string(r.messages) + " messages); ";
  if (r.uncounted_dropped) {
    s += "dropped a cut-off compressed chunk (its messages cannot be counted)";
  } else {
    s += "dropped " + std::to_string(r.messages_dropped) + " message" +
         (r.messages_dropped == 1 ? "" : "s");
  }
  return s + " (" + std::to_string(r.bytes_dropped) + " bytes) after the last complete chunk";
}

}  // namespace tactile::sense
