#pragma once
// The header of a PLY file (Turk's format as written by CloudCompare, MeshLab, PCL,
// Open3D and libgeom): encoding, elements in file order and their properties. One parser
// for meshes (libgeom's read_mesh) and clouds (libeval's read_cloud). Semi-private: for
// the readers of libgeom and libeval, not part of the toolkit's documented API.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tactile::geom {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

// Size in bytes of one binary value of `type`.
std::size_t ply_type_size(PlyType type);

bool ply_is_integer(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // of the values (the items of a list)
  bool is_list = false;
  PlyType count_type = PlyType::kUInt8;  // lists only: type of the leading item count
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool has_lists() const;
  std::size_t fixed_stride() const;        // bytes per instance when there are no lists
  std::uint64_t min_binary_bytes() const;  // fewest bytes of one instance (lists empty)
  const PlyProperty* find(const std::string& property_name) const;  // nullptr: none
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after the "end_header" line
  std::size_t body_line = 0;    // line number (from 1) of the first body line (ASCII)
  // Pointer into `elements` (valid while this header lives), nullptr when absent.
  const PlyElement* find(const std::string& element_name) const;
};

// Parses the header at the start of `bytes`. Throws InputError(name, "bad header: ...")
// for a missing magic, format or end_header line, an unknown keyword, type or version, a
// property outside an element, a duplicate name or a malformed count.
PlyHeader parse_ply_header(std::string_view bytes, const std::string& name);

// `text` cut to `max_chars` with non-printable bytes replaced by '?', for quoting file
// content in a one-line error message.
std::string printable_excerpt(const std::string& text, std::size_t max_chars = 40);

}  // namespace tactile::geom
