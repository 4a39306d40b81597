#include "ply_io.hpp"

#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "tactile/geom/byte_order.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"
#include "tactile/geom/ply_header.hpp"

namespace tactile::geom::detail {
namespace {

// ---------------------------------------------------------------------------------------
// Header: the one PLY header parser of the toolkit (tactile/geom/ply_header.hpp), shared
// with libeval's cloud reader.

using Scalar = PlyType;
using Element = PlyElement;
using Property = PlyProperty;
using Header = PlyHeader;

std::size_t scalar_bytes(Scalar t) { return ply_type_size(t); }
bool is_integer(Scalar t) { return ply_is_integer(t); }

// ---------------------------------------------------------------------------------------
// Data sources: one for text, one for binary. Both read one scalar at a time; `item`
// names the element item being read, for the error messages.

struct ItemLabel {
  const Element* element = nullptr;
  std::uint64_t index = 0;
  std::string text() const {
    return "element '" + element->name + "' item " + std::to_string(index) + " (of " +
           std::to_string(element->count) + ")";
  }
};

class AsciiSource {
 public:
  AsciiSource(std::string_view bytes, const Header& h, const std::string& where)
      : bytes_(bytes), pos_(h.body_offset), line_(h.body_line), where_(where) {}

  std::size_t bytes_left() const { return bytes_.size() - pos_; }

  double number(Scalar type, const ItemLabel& item) {
    const std::string_view word = next_word(item);
    const char* end = word.data() + word.size();
    if (is_integer(type)) return static_cast<double>(integer_from(word, item));
    // A float property is read as the float it denotes, then widened (exact).
    double value = 0;
    const auto result = std::from_chars(word.data(), end, value);
    if (result.ec != std::errc() || result.ptr != end) fail("expected a number", word, item);
    if (type == PlyType::kFloat32) {
      if (std::isfinite(value) && std::fabs(value) > FLT_MAX) {
        fail("number outside the float range", word, item);
      }
      return static_cast<float>(value);
    }
    return value;
  }

  std::int64_t integer(Scalar /*type*/, const ItemLabel& item) {
    return integer_from(next_word(item), item);
  }

 private:
  std::int64_t integer_from(std::string_view word, const ItemLabel& item) const {
    std::int64_t value = 0;
    const char* end = word.data() + word.size();
    const auto result = std::from_chars(word.data(), end, value);
    if (result.ec != std::errc() || result.ptr != end) fail("expected an integer", word, item);
    return value;
  }

  std::string_view next_word(const ItemLabel& item) {
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == bytes_.size()) {
      throw InputError(where_, "truncated ASCII PLY: data ends in " + item.text());
    }
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    return std::string_view(bytes_.data() + start, pos_ - start);
  }

  [[noreturn]] void fail(const std::string& expected, std::string_view found,
                         const ItemLabel& item) const {
    throw InputError(where_, "line " + std::to_string(line_) + ": " + expected + " in " +
                                 item.text() + ", found '" + std::string(found.substr(0, 32)) +
                                 "'");
  }

  std::string_view bytes_;
  std::size_t pos_;
  std::size_t line_;
  const std::string& where_;
};

class BinarySource {
 public:
  BinarySource(std::string_view bytes, const Header& h, const std::string& where)
      : bytes_(bytes),
        pos_(h.body_offset),
        big_endian_(h.format == PlyFormat::kBinaryBigEndian),
        where_(where) {}

  std::size_t bytes_left() const { return bytes_.size() - pos_; }

  double number(Scalar type, const ItemLabel& item) {
    const std::uint64_t raw = load(scalar_bytes(type), item);
    switch (type) {
      case PlyType::kFloat32: {
        const auto bits = static_cast<std::uint32_t>(raw);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
      }
      case PlyType::kFloat64: {
        double d;
        std::memcpy(&d, &raw, sizeof d);
        return d;
      }
      default:
        return static_cast<double>(as_integer(type, raw));
    }
  }

  std::int64_t integer(Scalar type, const ItemLabel& item) {
    return as_integer(type, load(scalar_bytes(type), item));
  }

 private:
  // The next `size` bytes as an unsigned number, in the file's byte order.
  std::uint64_t load(std::size_t size, const ItemLabel& item) {
    if (bytes_left() < size) {
      throw InputError(where_, "truncated binary PLY: data ends in " + item.text());
    }
    const char* at = bytes_.data() + pos_;
    pos_ += size;
    // One load per value (a byte loop was most of the time of reading a 200k-face mesh).
    switch (size) {
      case 1:
        return static_cast<unsigned char>(*at);
      case 2:
        return in_file_order<std::uint16_t>(at);
      case 4:
        return in_file_order<std::uint32_t>(at);
      default:
        return in_file_order<std::uint64_t>(at);
    }
  }

  template <typename Bits>
  std::uint64_t in_file_order(const char* at) const {
    return load_bits<Bits>(at, needs_swap(big_endian_));
  }

  static std::int64_t as_integer(Scalar type, std::uint64_t raw) {
    switch (type) {
      case PlyType::kInt8:
        return static_cast<std::int8_t>(raw);
      case PlyType::kInt16:
        return static_cast<std::int16_t>(raw);
      case PlyType::kInt32:
        return static_cast<std::int32_t>(raw);
      default:
        return static_cast<std::int64_t>(raw);  // unsigned types (floats never get here)
    }
  }

  std::string_view bytes_;
  std::size_t pos_;
  bool big_endian_;
  const std::string& where_;
};

// ---------------------------------------------------------------------------------------
// Body

// Triangles as read, before their indices are checked against the vertex count (the
// vertex element may come after the face element).
struct RawTriangle {
  std::int64_t corner[3];
  std::uint64_t face;
};

constexpr const char* kNoIndexList = "element 'face' has no list property 'vertex_indices'";

template <class Source>
class BodyReader {
 public:
  BodyReader(Source& source, const std::string& where) : source_(source), where_(where) {}

  void read(const Element& element, Mesh& mesh, std::vector<RawTriangle>& triangles) {
    if (element.properties.empty()) {
      if (element.name == "vertex")
        throw InputError(where_, "element 'vertex' has no property 'x'");
      if (element.name == "face") throw InputError(where_, kNoIndexList);
      return;  // nothing stored per item
    }
    check_plausible_count(element);
    if (element.name == "vertex") {
      read_vertices(element, mesh);
    } else if (element.name == "face") {
      read_faces(element, triangles);
    } else {
      ItemLabel item{&element, 0};
      for (; item.index < element.count; ++item.index) {
        for (const Property& p : element.properties) skip(p, item);
      }
    }
  }

 private:
  // Refuses counts the remaining bytes cannot hold before anything is allocated for them.
  void check_plausible_count(const Element& element) const {
    // Text needs at least two bytes per value ("0 "); binary at least the fixed sizes.
    const std::uint64_t per_item = std::is_same_v<Source, AsciiSource>
                                       ? 2 * element.properties.size() - 1
                                       : element.min_binary_bytes();
    if (element.count > (source_.bytes_left() + 1) / per_item) {
      throw InputError(where_, "PLY too short for its header: element '" + element.name +
                                   "' declares " + std::to_string(element.count) +
                                   " items, but only " + std::to_string(source_.bytes_left()) +
                                   " bytes of data follow");
    }
  }

  void skip(const Property& p, const ItemLabel& item) {
    if (!p.is_list) {
      source_.number(p.type, item);
      return;
    }
    const std::int64_t n = list_size(p, item);
    for (std::int64_t k = 0; k < n; ++k) source_.number(p.type, item);
  }

  std::int64_t list_size(const Property& p, const ItemLabel& item) {
    const std::int64_t n = source_.integer(p.count_type, item);
    if (n < 0) {
      throw InputError(where_, "negative list length " + std::to_string(n) + " in " + item.text());
    }
    return n;
  }

  void read_vertices(const Element& element, Mesh& mesh) {
    if (!mesh.vertices.empty()) throw InputError(where_, "PLY has two 'vertex' elements");
    if (element.count > static_cast<std::uint64_t>(INT_MAX)) {
      throw InputError(where_, "PLY has too many vertices");
    }
    // Slot of each property in (x, y, z, nx, ny, nz), or -1 for one to skip.
    static const char* const kNames[6] = {"x", "y", "z", "nx", "ny", "nz"};
    std::vector<int> slot(element.properties.size(), -1);
    bool present[6] = {};
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      for (int s = 0; s < 6; ++s) {
        if (!element.properties[i].is_list && element.properties[i].name == kNames[s]) {
          slot[i] = s;
          present[s] = true;
        }
      }
    }
    for (int s = 0; s < 3; ++s) {
      if (!present[s]) {
        throw InputError(where_,
                         std::string("element 'vertex' has no property '") + kNames[s] + "'");
      }
    }
    const bool with_normals = present[3] && present[4] && present[5];
    reserve_on_huge_pages(mesh.vertices, static_cast<std::size_t>(element.count));
    if (with_normals) reserve_on_huge_pages(mesh.normals, static_cast<std::size_t>(element.count));
    ItemLabel item{&element, 0};
    for (; item.index < element.count; ++item.index) {
      double value[6] = {};
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        if (slot[i] < 0) {
          skip(element.properties[i], item);
        } else {
          value[slot[i]] = source_.number(element.properties[i].type, item);
        }
      }
      if (!std::isfinite(value[0]) || !std::isfinite(value[1]) || !std::isfinite(value[2])) {
        throw InputError(
            where_, "vertex index " + std::to_string(item.index) + " has a non-finite coordinate");
      }
      if (with_normals &&
          (!std::isfinite(value[3]) || !std::isfinite(value[4]) || !std::isfinite(value[5]))) {
        throw InputError(where_,
                         "vertex index " + std::to_string(item.index) + " has a non-finite normal");
      }
      mesh.vertices.emplace_back(value[0], value[1], value[2]);
      if (with_normals) mesh.normals.emplace_back(value[3], value[4], value[5]);
    }
  }

  void read_faces(const Element& element, std::vector<RawTriangle>& triangles) {
    const Property* indices = element.find("vertex_indices");
    if (indices == nullptr) indices = element.find("vertex_index");
    if (indices == nullptr || !indices->is_list) {
      throw InputError(where_, kNoIndexList);
    }
    if (!is_integer(indices->type)) {
      throw InputError(where_, "face vertex indices must have an integer type");
    }
    reserve_on_huge_pages(triangles, static_cast<std::size_t>(element.count));
    std::vector<std::int64_t> polygon;
    ItemLabel item{&element, 0};
    for (; item.index < element.count; ++item.index) {
      for (const Property& p : element.properties) {
        if (&p != indices) {
          skip(p, item);
          continue;
        }
        const std::int64_t n = list_size(p, item);
        if (n < 3) {
          throw InputError(where_, "face index " + std::to_string(item.index) + " has " +
                                       std::to_string(n) + " vertices (a face needs 3 or more)");
        }
        polygon.clear();
        for (std::int64_t k = 0; k < n; ++k) polygon.push_back(source_.integer(p.type, item));
        // Fan triangulation, as a convex polygon is meant.
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
          triangles.push_back({{polygon[0], polygon[k], polygon[k + 1]}, item.index});
        }
      }
    }
  }

  Source& source_;
  const std::string& where_;
};

template <class Source>
void read_body(Source& source, const Header& header, const std::string& where, Mesh& mesh,
               std::vector<RawTriangle>& triangles) {
  BodyReader<Source> reader(source, where);
  for (const Element& element : header.elements) reader.read(element, mesh, triangles);
}

void check_and_store(const std::vector<RawTriangle>& raw, const std::string& where, Mesh& mesh) {
  const auto vertex_count = static_cast<std::int64_t>(mesh.vertices.size());
  mesh.triangles.reserve(raw.size());
  for (const RawTriangle& t : raw) {
    for (std::int64_t index : t.corner) {
      if (index < 0 || index >= vertex_count) {
        throw InputError(where, "face index " + std::to_string(t.face) +
                                    " refers to vertex index " + std::to_string(index) +
                                    ", but the file has " + std::to_string(vertex_count) +
                                    " vertices");
      }
    }
    mesh.triangles.emplace_back(static_cast<int>(t.corner[0]), static_cast<int>(t.corner[1]),
                                static_cast<int>(t.corner[2]));
  }
}

// ---------------------------------------------------------------------------------------
// Writing

void append_le(std::string& out, std::uint64_t bits, int bytes) {
  for (int k = 0; k < bytes; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xff);
}

void append_double(std::string& out, double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  append_le(out, bits, 8);
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& where) {
  if (bytes.empty()) throw InputError(where, "empty file");
  const Header header = parse_ply_header(bytes, where);
  Mesh mesh;
  std::vector<RawTriangle> triangles;
  bool has_vertex_element = false;
  for (const Element& e : header.elements) has_vertex_element |= e.name == "vertex";
  if (!has_vertex_element) throw InputError(where, "PLY has no 'vertex' element");
  if (header.format == PlyFormat::kAscii) {
    AsciiSource source(bytes, header, where);
    read_body(source, header, where, mesh, triangles);
  } else {
    BinarySource source(bytes, header, where);
    read_body(source, header, where, mesh, triangles);
  }
  if (triangles.empty()) throw InputError(where, "has no faces (a point cloud?)");
  check_and_store(triangles, where, mesh);
  return mesh;
}

std::string ply_to_bytes(const Mesh& mesh,
                         const std::map<std::string, std::vector<double>>& vertex_scalars) {
  const bool with_normals = !mesh.normals.empty() && mesh.normals.size() == mesh.vertices.size();
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by tactile (units: mm)\n"
      "element vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty double x\nproperty double y\nproperty double z\n";
  if (with_normals) out += "property double nx\nproperty double ny\nproperty double nz\n";
  for (const auto& [name, values] : vertex_scalars) out += "property double scalar_" + name + "\n";
  out += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * (with_normals ? 48 : 24) +
              mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) append_double(out, mesh.vertices[i][c]);
    if (with_normals) {
      for (int c = 0; c < 3; ++c) append_double(out, mesh.normals[i][c]);
    }
    for (const auto& [name, values] : vertex_scalars) append_double(out, values[i]);
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out += '\3';
    for (int c = 0; c < 3; ++c) append_le(out, static_cast<std::uint32_t>(t[c]), 4);
  }
  return out;
}

}  // namespace tactile::geom::detail
