// PLY vertices -> PointCloud: x y z, optional normals, every other scalar vertex property
// as a scalar field. Faces and other elements are skipped (read_geometry decides whether a
// PLY is a mesh); nothing is allocated from a count the file cannot back with bytes.
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <set>
#include <sstream>

#include "cloud_io_common.hpp"
#include "ply_header.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/ply_chunk_reader.hpp"
#include "tactile/geom/byte_order.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval {
namespace {

using detail::PlyElement;
using detail::PlyFormat;
using detail::PlyHeader;
using detail::PlyProperty;
using detail::PlyType;
using detail::printable_excerpt;

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Where each vertex property goes: coordinate or normal component 0..2, or scalar field k.
struct VertexLayout {
  std::size_t xyz[3] = {kNone, kNone, kNone};
  std::size_t normal[3] = {kNone, kNone, kNone};
  std::vector<std::string> scalar_names;  // of the scalar properties, in property order
  std::vector<std::size_t> scalar_of;     // per property: index into scalar_names or kNone
  // Per property, where its value goes: 0-2 point, 3-5 normal, 6 + k scalar field k,
  // -1 nowhere (a list). Precomputed so that each value costs one switch.
  std::vector<int> target;
};

// CloudCompare exports scalar field F as "scalar_F"; reading it back gives F again.
std::string scalar_field_name(const std::string& property_name) {
  const std::string prefix = "scalar_";
  if (property_name.size() > prefix.size() &&
      property_name.compare(0, prefix.size(), prefix) == 0) {
    return property_name.substr(prefix.size());
  }
  return property_name;
}

std::size_t find_scalar_property(const PlyElement& vertex, const char* name) {
  for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
    if (!vertex.properties[i].is_list && vertex.properties[i].name == name) return i;
  }
  return kNone;
}

VertexLayout vertex_layout(const PlyElement& vertex, const std::string& name) {
  VertexLayout layout;
  const char* axes[3] = {"x", "y", "z"};
  const char* short_normals[3] = {"nx", "ny", "nz"};
  const char* pcl_normals[3] = {"normal_x", "normal_y", "normal_z"};
  for (int k = 0; k < 3; ++k) {
    layout.xyz[k] = find_scalar_property(vertex, axes[k]);
    if (layout.xyz[k] == kNone) {
      throw InputError(
          name, "bad header: vertex element has no scalar property '" + std::string(axes[k]) + "'");
    }
  }
  // Normals only when all three components are present in one naming scheme.
  for (const auto& names : {short_normals, pcl_normals}) {
    std::size_t found[3];
    for (int k = 0; k < 3; ++k) found[k] = find_scalar_property(vertex, names[k]);
    if (found[0] != kNone && found[1] != kNone && found[2] != kNone) {
      std::copy(found, found + 3, layout.normal);
      break;
    }
  }
  std::set<std::string> used;
  layout.scalar_of.assign(vertex.properties.size(), kNone);
  for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
    const PlyProperty& p = vertex.properties[i];
    const bool is_xyz = std::find(layout.xyz, layout.xyz + 3, i) != layout.xyz + 3;
    const bool is_normal = std::find(layout.normal, layout.normal + 3, i) != layout.normal + 3;
    if (p.is_list || is_xyz || is_normal) continue;
    const std::string field = scalar_field_name(p.name);
    if (!used.insert(field).second) {
      throw InputError(name, "bad header: two vertex properties give the scalar field '" +
                                 printable_excerpt(field) + "'");
    }
    layout.scalar_of[i] = layout.scalar_names.size();
    layout.scalar_names.push_back(field);
  }
  layout.target.assign(vertex.properties.size(), -1);
  for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (layout.xyz[k] == i) layout.target[i] = k;
      if (layout.normal[k] == i) layout.target[i] = 3 + k;
    }
    if (layout.scalar_of[i] != kNone) layout.target[i] = 6 + static_cast<int>(layout.scalar_of[i]);
  }
  return layout;
}

// Collects the values of one vertex, property by property, into the cloud.
class VertexSink {
 public:
  VertexSink(const VertexLayout& layout, geom::PointCloud* cloud, std::size_t expected)
      : layout_(layout), cloud_(cloud) {
    cloud_->points.reserve(expected);
    if (layout_.normal[0] != kNone) cloud_->normals.reserve(expected);
    for (const std::string& s : layout_.scalar_names) {
      columns_.push_back(&cloud_->scalars[s]);
      columns_.back()->reserve(expected);
    }
  }
  void begin_vertex() {
    point_.setZero();
    normal_.setZero();
  }
  void set(std::size_t property, double value) {
    const int target = layout_.target[property];
    if (target >= 6) {
      columns_[static_cast<std::size_t>(target - 6)]->push_back(value);
    } else if (target >= 3) {
      normal_[target - 3] = value;
    } else if (target >= 0) {
      point_[target] = value;
    }
  }
  void end_vertex() {
    cloud_->points.push_back(point_);
    if (layout_.normal[0] != kNone) cloud_->normals.push_back(normal_);
  }

 private:
  const VertexLayout& layout_;
  geom::PointCloud* cloud_;
  std::vector<std::vector<double>*> columns_;
  Eigen::Vector3d point_;
  Eigen::Vector3d normal_;
};

// ---- binary ---------------------------------------------------------------------------

template <typename Value, typename Bits>
double load_as(const unsigned char* p, bool swap) {
  const Bits bits = geom::detail::load_bits<Bits>(p, swap);
  Value value;
  std::memcpy(&value, &bits, sizeof value);
  return static_cast<double>(value);
}

// Calls f(Value{}, Bits{}) with the C++ type of a PLY scalar type and the unsigned type of
// its bits: the one switch over the types, shared by the readers below.
template <typename F>
auto with_ply_type(PlyType type, F f) {
  switch (type) {
    case PlyType::kInt8:
      return f(std::int8_t{}, std::uint8_t{});
    case PlyType::kUInt8:
      return f(std::uint8_t{}, std::uint8_t{});
    case PlyType::kInt16:
      return f(std::int16_t{}, std::uint16_t{});
    case PlyType::kUInt16:
      return f(std::uint16_t{}, std::uint16_t{});
    case PlyType::kInt32:
      return f(std::int32_t{}, std::uint32_t{});
    case PlyType::kUInt32:
      return f(std::uint32_t{}, std::uint32_t{});
    case PlyType::kFloat32:
      return f(float{}, std::uint32_t{});
    case PlyType::kFloat64:
      break;
  }
  return f(double{}, std::uint64_t{});
}

// One value of `type` at p, in the file's byte order (swap: it differs from the host's).
double load_value(const unsigned char* p, PlyType type, bool swap) {
  return with_ply_type(type, [&](auto value, auto bits) {
    return load_as<decltype(value), decltype(bits)>(p, swap);
  });
}

// Reads binary values in the file's byte order whatever the host's.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, std::size_t offset, bool big_endian)
      : data_(reinterpret_cast<const unsigned char*>(bytes.data())),
        size_(bytes.size()),
        pos_(offset),
        swap_(geom::detail::needs_swap(big_endian)) {}

  std::size_t remaining() const { return size_ - pos_; }
  const unsigned char* here() const { return data_ + pos_; }
  bool swapped() const { return swap_; }
  bool skip(std::size_t n) {
    if (n > remaining()) return false;
    pos_ += n;
    return true;
  }
  // False when the file ends before the value.
  bool read(PlyType type, double* value) {
    const std::size_t n = detail::ply_type_size(type);
    if (n > remaining()) return false;
    *value = load_value(data_ + pos_, type, swap_);
    pos_ += n;
    return true;
  }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_;
  bool swap_;
};

// Reads a list's item count; false at the end of the file or for a negative count.
bool read_list_count(BinaryCursor& in, PlyType count_type, std::uint64_t* count) {
  double value;
  if (!in.read(count_type, &value) || value < 0) return false;
  *count = static_cast<std::uint64_t>(value);
  return true;
}

bool skip_binary_property(BinaryCursor& in, const PlyProperty& p) {
  std::uint64_t items = 1;
  if (p.is_list && !read_list_count(in, p.count_type, &items)) return false;
  const std::uint64_t item_size = detail::ply_type_size(p.type);
  return items <= in.remaining() / item_size && in.skip(items * item_size);
}

bool skip_binary_instance(BinaryCursor& in, const PlyElement& element) {
  for (const PlyProperty& p : element.properties) {
    if (!skip_binary_property(in, p)) return false;
  }
  return true;
}

void skip_binary_element(BinaryCursor& in, const PlyElement& element, const std::string& name) {
  const auto fail = [&] {
    throw InputError(name, "file ends inside element '" + printable_excerpt(element.name) + "'");
  };
  if (element.properties.empty()) return;
  if (!element.has_lists()) {
    const std::size_t stride = element.fixed_stride();
    if (element.count > in.remaining() / stride) fail();
    in.skip(element.count * stride);
    return;
  }
  // Each instance consumes at least one byte (its first list count), so this ends.
  for (std::uint64_t i = 0; i < element.count; ++i) {
    if (!skip_binary_instance(in, element)) fail();
  }
}

[[noreturn]] void throw_truncated_vertices(const PlyElement& vertex, std::uint64_t complete,
                                           const std::string& name) {
  throw InputError(name, "expected " + std::to_string(vertex.count) +
                             " vertices, file ends after " + std::to_string(complete));
}

// Calls store(v, value) for property values at first, first + stride, ... (count of them).
template <typename Value, typename Bits, typename Store>
void gather_column(const unsigned char* first, std::size_t stride, std::size_t count, bool swap,
                   Store store) {
  for (std::size_t v = 0; v < count; ++v) store(v, load_as<Value, Bits>(first + v * stride, swap));
}

template <typename Store>
void gather_column(PlyType type, const unsigned char* first, std::size_t stride, std::size_t count,
                   bool swap, Store store) {
  with_ply_type(type, [&](auto value, auto bits) {
    gather_column<decltype(value), decltype(bits)>(first, stride, count, swap, store);
  });
}

// A vertex element without lists (what CloudCompare, Open3D and PCL write) has a fixed
// stride, so each property is one typed column: read without a switch per value, straight
// into arrays sized once (on huge pages: faulting in 24 MB of points for 1M points on small
// pages cost as much as parsing them). Same values and errors as the general reader.
void read_fixed_stride_vertices(BinaryCursor& in, const PlyElement& vertex,
                                const VertexLayout& layout, geom::PointCloud* cloud,
                                const std::string& name) {
  const std::size_t stride = vertex.fixed_stride();
  if (vertex.count > in.remaining() / stride) {
    throw_truncated_vertices(vertex, in.remaining() / stride, name);
  }
  const auto count = static_cast<std::size_t>(vertex.count);
  geom::detail::assign_on_huge_pages(cloud->points, count, Eigen::Vector3d::Zero().eval());
  if (layout.normal[0] != kNone) {
    geom::detail::assign_on_huge_pages(cloud->normals, count, Eigen::Vector3d::Zero().eval());
  }
  std::vector<std::vector<double>*> columns;
  for (const std::string& s : layout.scalar_names) {
    columns.push_back(&cloud->scalars[s]);
    geom::detail::assign_on_huge_pages(*columns.back(), count, 0.0);
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
    const PlyProperty& p = vertex.properties[i];
    const unsigned char* first = in.here() + offset;
    offset += detail::ply_type_size(p.type);
    const int target = layout.target[i];
    if (target >= 6) {
      std::vector<double>& column = *columns[static_cast<std::size_t>(target - 6)];
      gather_column(p.type, first, stride, count, in.swapped(),
                    [&](std::size_t v, double x) { column[v] = x; });
    } else if (target >= 0) {
      std::vector<Eigen::Vector3d>& vectors = target >= 3 ? cloud->normals : cloud->points;
      const int axis = target % 3;
      gather_column(p.type, first, stride, count, in.swapped(),
                    [&](std::size_t v, double x) { vectors[v][axis] = x; });
    }
  }
  in.skip(count * stride);
}

void read_binary_vertices(BinaryCursor& in, const PlyElement& vertex, const VertexLayout& layout,
                          geom::PointCloud* cloud, const std::string& name) {
  if (!vertex.has_lists() && !vertex.properties.empty()) {
    read_fixed_stride_vertices(in, vertex, layout, cloud, name);
    return;
  }
  const std::size_t min_stride = std::max<std::size_t>(1, vertex.fixed_stride());
  const std::size_t expected =
      static_cast<std::size_t>(std::min<std::uint64_t>(vertex.count, in.remaining() / min_stride));
  VertexSink sink(layout, cloud, expected);
  for (std::uint64_t v = 0; v < vertex.count; ++v) {
    sink.begin_vertex();
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      const PlyProperty& p = vertex.properties[i];
      bool ok = true;
      if (p.is_list) {
        ok = skip_binary_property(in, p);
      } else {
        double value;
        ok = in.read(p.type, &value);
        if (ok) sink.set(i, value);
      }
      if (!ok) throw_truncated_vertices(vertex, v, name);
    }
    sink.end_vertex();
  }
}

// ---- ascii ----------------------------------------------------------------------------

// Lines of the body, one element instance per line; blank lines are skipped.
class LineCursor {
 public:
  LineCursor(std::string_view text, std::size_t offset) : text_(text), pos_(offset) {}
  bool next(std::vector<std::string_view>* words) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string::npos) end = text_.size();
      const std::string_view line(text_.data() + pos_, end - pos_);
      pos_ = end + 1;
      split(line, words);
      if (!words->empty()) return true;
    }
    return false;
  }

 private:
  static void split(std::string_view line, std::vector<std::string_view>* words) {
    words->clear();
    std::size_t i = 0;
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) words->push_back(line.substr(start, i - start));
    }
  }
  std::string_view text_;
  std::size_t pos_;
};

bool parse_ascii_number(std::string_view word, double* value) {
  if (!word.empty() && word[0] == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), *value);
  return ec == std::errc() && end == word.data() + word.size();
}

void read_ascii_vertices(LineCursor& lines, const PlyElement& vertex, const VertexLayout& layout,
                         std::size_t body_bytes, geom::PointCloud* cloud, const std::string& name) {
  // A vertex line has at least six bytes ("0 0 0\n"): the reservation is bounded by the file.
  VertexSink sink(layout, cloud,
                  static_cast<std::size_t>(std::min<std::uint64_t>(vertex.count, body_bytes / 6)));
  std::vector<std::string_view> words;
  for (std::uint64_t v = 0; v < vertex.count; ++v) {
    if (!lines.next(&words)) {
      throw InputError(name, "expected " + std::to_string(vertex.count) +
                                 " vertices, file ends after " + std::to_string(v));
    }
    const std::string where = "vertex " + std::to_string(v) + ": ";
    std::size_t w = 0;
    const auto next_number = [&](const PlyProperty& p) {
      if (w >= words.size()) {
        throw InputError(name,
                         where + "too few values for property '" + printable_excerpt(p.name) + "'");
      }
      double value;
      if (!parse_ascii_number(words[w], &value)) {
        throw InputError(name, where + "bad number '" + printable_excerpt(std::string(words[w])) +
                                   "' for property '" + printable_excerpt(p.name) + "'");
      }
      ++w;
      return value;
    };
    sink.begin_vertex();
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      const PlyProperty& p = vertex.properties[i];
      if (!p.is_list) {
        sink.set(i, next_number(p));
        continue;
      }
      const double items = next_number(p);
      if (!(items >= 0) || items != static_cast<double>(static_cast<std::uint64_t>(items)) ||
          items > static_cast<double>(words.size() - w)) {
        throw InputError(
            name, where + "bad list length for property '" + printable_excerpt(p.name) + "'");
      }
      w += static_cast<std::size_t>(items);
    }
    if (w != words.size()) {
      throw InputError(name, where + std::to_string(words.size()) + " values, the header gives " +
                                 std::to_string(w));
    }
    sink.end_vertex();
  }
}

void skip_ascii_element(LineCursor& lines, const PlyElement& element, const std::string& name) {
  if (element.properties.empty()) return;
  std::vector<std::string_view> words;
  for (std::uint64_t i = 0; i < element.count; ++i) {
    if (!lines.next(&words)) {
      throw InputError(name, "file ends inside element '" + printable_excerpt(element.name) + "'");
    }
  }
}

}  // namespace

geom::PointCloud parse_ply_cloud(std::string_view bytes, const std::string& name) {
  const PlyHeader header = detail::parse_ply_header(bytes, name);
  const PlyElement* vertex = header.find("vertex");
  if (vertex == nullptr) throw InputError(name, "bad header: no 'vertex' element");
  const VertexLayout layout = vertex_layout(*vertex, name);

  geom::PointCloud cloud;
  if (header.format == PlyFormat::kAscii) {
    LineCursor lines(bytes, header.body_offset);
    for (const PlyElement& element : header.elements) {
      if (&element == vertex) {
        read_ascii_vertices(lines, element, layout, bytes.size() - header.body_offset, &cloud,
                            name);
        break;  // later elements (faces) are not needed
      }
      skip_ascii_element(lines, element, name);
    }
  } else {
    BinaryCursor in(bytes, header.body_offset, header.format == PlyFormat::kBinaryBigEndian);
    for (const PlyElement& element : header.elements) {
      if (&element == vertex) {
        read_binary_vertices(in, element, layout, &cloud, name);
        break;
      }
      skip_binary_element(in, element, name);
    }
  }
  return cloud;
}

// ---- a block at a time ------------------------------------------------------------------

namespace {

// At most this much of the file is read to find the header (comments included).
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

}  // namespace

PlyChunkReader::PlyChunkReader(const std::string& path, double scale)
    : path_(path), file_(path, std::ios::binary), scale_(scale) {
  detail::check_scale(scale, path);
  if (!file_) throw InputError(path, "cannot open the file");
  file_.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(file_.tellg());
  file_.seekg(0);
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(file_size, kMaxHeaderBytes)),
                   '\0');
  file_.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!file_) throw InputError(path, "cannot read the file");
  const PlyHeader header = detail::parse_ply_header(head, path);
  if (header.format == PlyFormat::kAscii) {
    throw InputError(path, "an ASCII PLY: reading in chunks needs a binary one");
  }
  if (header.find("face") != nullptr && header.find("face")->count > 0) {
    throw InputError(path, "a mesh (it has faces): reading in chunks is for clouds");
  }
  const PlyElement* vertex = header.find("vertex");
  if (vertex == nullptr) throw InputError(path, "bad header: no 'vertex' element");
  if (vertex->has_lists()) {
    throw InputError(path,
                     "the vertex element has list properties: reading in chunks needs "
                     "fixed-size rows");
  }
  const VertexLayout layout = vertex_layout(*vertex, path);
  std::uint64_t body = header.body_offset;
  for (const PlyElement& element : header.elements) {
    if (&element == vertex) break;
    if (element.has_lists()) {
      throw InputError(path, "element '" + printable_excerpt(element.name) +
                                 "' with list properties comes before the vertices");
    }
    body += element.count * element.fixed_stride();
  }
  stride_ = vertex->fixed_stride();
  if (body > file_size || vertex->count > (file_size - body) / stride_) {
    throw_truncated_vertices(*vertex, body > file_size ? 0 : (file_size - body) / stride_, path);
  }
  if (vertex->count == 0) throw InputError(path, "no points");
  body_ = body;
  count_ = static_cast<std::size_t>(vertex->count);
  floats_ = scale == 1.0;
  for (int k = 0; k < 3; ++k) {
    std::size_t offset = 0;
    for (std::size_t i = 0; i < layout.xyz[k]; ++i) {
      offset += detail::ply_type_size(vertex->properties[i].type);
    }
    offset_[k] = offset;
    const PlyType type = vertex->properties[layout.xyz[k]].type;
    type_[k] = static_cast<int>(type);
    floats_ = floats_ && type == PlyType::kFloat32;
  }
  swap_ = geom::detail::needs_swap(header.format == PlyFormat::kBinaryBigEndian);
}

std::size_t PlyChunkReader::read(std::size_t max_points, std::vector<Eigen::Vector3d>& points) {
  const std::size_t n = std::min(max_points, count_ - next_);
  points.resize(n);
  if (n == 0) return 0;
  rows_.resize(n * stride_);
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(body_ + static_cast<std::uint64_t>(next_) * stride_));
  file_.read(reinterpret_cast<char*>(rows_.data()), static_cast<std::streamsize>(rows_.size()));
  if (!file_) throw InputError(path_, "cannot read the vertices (read error)");
  for (int k = 0; k < 3; ++k) {
    gather_column(static_cast<PlyType>(type_[k]), rows_.data() + offset_[k], stride_, n, swap_,
                  [&](std::size_t v, double x) { points[v][k] = x; });
  }
  for (std::size_t v = 0; v < n; ++v) {
    const std::size_t index = next_ + v;
    if (!points[v].allFinite()) {
      throw InputError(path_, "point " + std::to_string(index) + " has a non-finite coordinate");
    }
    points[v] *= scale_;
    if (!points[v].allFinite()) {
      std::ostringstream reason;
      reason << "point " << index << " overflows when scaled by " << scale_;
      throw InputError(path_, reason.str());
    }
  }
  next_ += n;
  return n;
}

}  // namespace tactile::eval
