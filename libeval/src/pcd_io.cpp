// PCD -> PointCloud, our own decoder (no PCL). The bytes are validated first
// (pcd_header.cpp: header keywords, field types, point count, body length), then decoded
// here from memory. The three encodings of the PCD format (PCL's, version 0.7; 0.5 reads
// the same):
//   ascii              one point per line, the values of all fields in FIELDS order
//                      (COUNT values for an array field), separated by spaces;
//   binary             points one after the other, each the fields' bytes in order
//                      (little-endian), point size = sum of SIZE x COUNT;
//   binary_compressed  two little-endian uint32 (compressed size, uncompressed size),
//                      then one LZF block (liblzf) that holds the same bytes as binary
//                      but field by field: all points' x, then all y, ... ("structure of
//                      arrays", which compresses better).
// Fields named "_" are padding (skipped); rgb/rgba of 4 bytes are PCL's packed colour
// 0xAARRGGBB and become the scalar fields red, green, blue (and alpha); x y z give the
// points, normal_x normal_y normal_z the normals (when all three exist); every other
// field (any type, any count) a scalar field, named name_0 .. name_{n-1} for count n.
#include <lzf.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <string_view>

#include "pcd_header.hpp"
#include "ply_header.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::PcdData;
using detail::PcdField;
using detail::PcdHeader;

// Reads one value of `field` at p (little-endian, unaligned) as a double.
double field_value(const std::uint8_t* p, const PcdField& field) {
  const auto load = [p](auto value) {
    std::memcpy(&value, p, sizeof value);
    return static_cast<double>(value);
  };
  switch (field.type) {
    case 'F':
      return field.size == 4 ? load(float{}) : load(double{});
    case 'I':
      switch (field.size) {
        case 1:
          return load(std::int8_t{});
        case 2:
          return load(std::int16_t{});
        case 4:
          return load(std::int32_t{});
        default:
          return load(std::int64_t{});
      }
    default:  // 'U'
      switch (field.size) {
        case 1:
          return load(std::uint8_t{});
        case 2:
          return load(std::uint16_t{});
        case 4:
          return load(std::uint32_t{});
        default:
          return load(std::uint64_t{});
      }
  }
}

// Where the bytes of field j of point i are: base[j] + i * stride[j].
struct Layout {
  std::vector<const std::uint8_t*> base;
  std::vector<std::size_t> stride;
};

// How one field maps onto the cloud.
struct FieldTarget {
  std::size_t field = 0;  // index into header.fields
  enum Kind { kCoordinate, kNormal, kScalars, kPackedColor } kind = kScalars;
  int axis = 0;                               // coordinate or normal component
  std::vector<std::vector<double>*> columns;  // kScalars: one per count; kPackedColor: r g b [a]
};

std::vector<FieldTarget> field_targets(const PcdHeader& header, geom::PointCloud* cloud,
                                       const std::string& name) {
  const char* axes[3] = {"x", "y", "z"};
  const char* normal_names[3] = {"normal_x", "normal_y", "normal_z"};
  int normals_found = 0;
  for (const PcdField& f : header.fields) {
    for (const char* n : normal_names) normals_found += (f.name == n && f.count == 1);
  }
  const bool has_normals = normals_found == 3;
  std::vector<FieldTarget> targets;
  std::set<std::string> used;
  const auto add_column = [&](FieldTarget& t, const std::string& column) {
    if (!used.insert(column).second) {
      throw InputError(
          name, "two fields give the scalar field '" + detail::printable_excerpt(column) + "'");
    }
    t.columns.push_back(&cloud->scalars[column]);
  };
  for (std::size_t j = 0; j < header.fields.size(); ++j) {
    const PcdField& f = header.fields[j];
    if (f.name == "_") continue;  // padding
    FieldTarget t;
    t.field = j;
    bool placed = false;
    for (int k = 0; k < 3 && !placed; ++k) {
      if (f.name == axes[k] && f.count == 1) {
        t.kind = FieldTarget::kCoordinate, t.axis = k, placed = true;
      } else if (has_normals && f.name == normal_names[k]) {
        t.kind = FieldTarget::kNormal, t.axis = k, placed = true;
      }
    }
    if (!placed && (f.name == "rgb" || f.name == "rgba") && f.count == 1 && f.size == 4) {
      // PCL packs colour as the bytes of one 32-bit value 0xAARRGGBB.
      t.kind = FieldTarget::kPackedColor;
      for (const char* c : {"red", "green", "blue"}) add_column(t, c);
      if (f.name == "rgba") add_column(t, "alpha");
      placed = true;
    }
    if (!placed) {
      for (std::size_t c = 0; c < f.count; ++c) {
        add_column(t, f.count == 1 ? f.name : f.name + "_" + std::to_string(c));
      }
    }
    targets.push_back(std::move(t));
  }
  return targets;
}

geom::PointCloud decode(const PcdHeader& header, const Layout& layout, const std::string& name) {
  geom::PointCloud cloud;
  std::vector<FieldTarget> targets = field_targets(header, &cloud, name);
  const std::size_t n = static_cast<std::size_t>(header.points);
  const bool has_normals = std::any_of(targets.begin(), targets.end(), [](const FieldTarget& t) {
    return t.kind == FieldTarget::kNormal;
  });
  cloud.points.resize(n, Eigen::Vector3d::Zero());
  if (has_normals) cloud.normals.resize(n, Eigen::Vector3d::Zero());
  for (FieldTarget& t : targets) {
    for (std::vector<double>* column : t.columns) column->resize(n);
  }
  for (const FieldTarget& t : targets) {
    const PcdField& f = header.fields[t.field];
    const std::uint8_t* base = layout.base[t.field];
    const std::size_t stride = layout.stride[t.field];
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = base + i * stride;
      switch (t.kind) {
        case FieldTarget::kCoordinate:
          cloud.points[i][t.axis] = field_value(p, f);
          break;
        case FieldTarget::kNormal:
          cloud.normals[i][t.axis] = field_value(p, f);
          break;
        case FieldTarget::kPackedColor: {
          std::uint32_t bits;
          std::memcpy(&bits, p, sizeof bits);
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            const int shift = c < 3 ? 16 - 8 * static_cast<int>(c) : 24;  // r g b, then a
            (*t.columns[c])[i] = static_cast<double>((bits >> shift) & 0xffu);
          }
          break;
        }
        case FieldTarget::kScalars:
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            (*t.columns[c])[i] = field_value(p + c * f.size, f);
          }
          break;
      }
    }
  }
  return cloud;
}

// Point after point, each the fields in order (binary, and ascii once encoded).
Layout interleaved(const PcdHeader& header, const std::uint8_t* data) {
  Layout layout;
  std::size_t offset = 0;
  for (const PcdField& f : header.fields) {
    layout.base.push_back(data + offset);
    layout.stride.push_back(header.point_size());
    offset += f.size * f.count;
  }
  return layout;
}

// Field after field (the uncompressed block of binary_compressed).
Layout field_by_field(const PcdHeader& header, const std::uint8_t* data) {
  Layout layout;
  std::size_t offset = 0;
  for (const PcdField& f : header.fields) {
    layout.base.push_back(data + offset);
    layout.stride.push_back(f.size * f.count);
    offset += f.size * f.count * static_cast<std::size_t>(header.points);
  }
  return layout;
}

template <typename T>
void store(T value, std::uint8_t* out) {
  std::memcpy(out, &value, sizeof value);
}

// One ASCII value into the bytes of its field. F: the nearest float or double (out of
// range: +-inf or 0, as a C++ stream would give). I and U: an integer that fits the type,
// written as digits or as a number with an integral value (3.0, 1e3); anything else would
// silently change the value and is refused.
bool encode_ascii_value(std::string_view word, const PcdField& f, std::uint8_t* out) {
  if (!word.empty() && word[0] == '+') word.remove_prefix(1);
  const char* first = word.data();
  const char* last = word.data() + word.size();
  double value = 0.0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (end != last || (ec != std::errc() && ec != std::errc::result_out_of_range)) return false;
  if (f.type == 'F') {
    if (f.size == 8) {
      if (ec == std::errc::result_out_of_range)
        value = std::strtod(std::string(word).c_str(), nullptr);
      store(value, out);
      return true;
    }
    float single = 0.0f;
    const auto r = std::from_chars(first, last, single);
    if (r.ec == std::errc::result_out_of_range)
      single = std::strtof(std::string(word).c_str(), nullptr);
    store(single, out);
    return true;
  }
  if (ec != std::errc() || !std::isfinite(value) || value != std::floor(value)) return false;
  // Exact integers: parse the digits again as such (a double holds only 53 bits).
  std::int64_t si = 0;
  std::uint64_t ui = 0;
  const bool is_signed = f.type == 'I';
  const auto whole = [last](std::from_chars_result r) {
    return r.ec == std::errc() && r.ptr == last;
  };
  const bool digits =
      is_signed ? whole(std::from_chars(first, last, si)) : whole(std::from_chars(first, last, ui));
  if (!digits) {
    if (std::abs(value) > 9007199254740992.0) return false;  // 2^53: not exact as a double
    if (is_signed) {
      si = static_cast<std::int64_t>(value);
    } else {
      if (value < 0.0) return false;
      ui = static_cast<std::uint64_t>(value);
    }
  }
  const auto fits_signed = [&](std::int64_t lo, std::int64_t hi) { return si >= lo && si <= hi; };
  switch (f.size) {
    case 1:
      if (is_signed ? !fits_signed(INT8_MIN, INT8_MAX) : ui > UINT8_MAX) return false;
      is_signed ? store(static_cast<std::int8_t>(si), out)
                : store(static_cast<std::uint8_t>(ui), out);
      return true;
    case 2:
      if (is_signed ? !fits_signed(INT16_MIN, INT16_MAX) : ui > UINT16_MAX) return false;
      is_signed ? store(static_cast<std::int16_t>(si), out)
                : store(static_cast<std::uint16_t>(ui), out);
      return true;
    case 4:
      if (is_signed ? !fits_signed(INT32_MIN, INT32_MAX) : ui > UINT32_MAX) return false;
      is_signed ? store(static_cast<std::int32_t>(si), out)
                : store(static_cast<std::uint32_t>(ui), out);
      return true;
    default:
      is_signed ? store(si, out) : store(ui, out);
      return true;
  }
}

// The ASCII body as the binary encoding would hold it. check_pcd_body has already made
// sure that there are exactly `points` non-empty lines of values_per_point() numbers.
std::vector<std::uint8_t> encode_ascii(std::string_view bytes, const PcdHeader& h,
                                       const std::string& name) {
  const std::size_t point_size = h.point_size();
  std::vector<std::uint8_t> data(static_cast<std::size_t>(h.points) * point_size);
  std::size_t line_number =
      1 + static_cast<std::size_t>(std::count(
              bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(h.data_offset), '\n'));
  std::uint64_t point = 0;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  for (std::size_t pos = h.data_offset; pos < bytes.size() && point < h.points; ++line_number) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string_view line(bytes.data() + pos, end - pos);
    pos = end + 1;
    if (line.empty()) continue;
    std::uint8_t* out = data.data() + point * point_size;
    std::size_t at = 0;
    for (const PcdField& f : h.fields) {
      for (std::size_t c = 0; c < f.count; ++c, out += f.size) {
        while (at < line.size() && is_space(line[at])) ++at;
        const std::size_t start = at;
        while (at < line.size() && !is_space(line[at])) ++at;
        const std::string_view word = line.substr(start, at - start);
        if (f.name == "_") continue;  // padding: any number
        if (!encode_ascii_value(word, f, out)) {
          throw InputError(name, "line " + std::to_string(line_number) + ": value '" +
                                     detail::printable_excerpt(std::string(word)) +
                                     "' does not fit field '" + detail::printable_excerpt(f.name) +
                                     "' (" + f.type + std::to_string(f.size) + ")");
        }
      }
    }
    ++point;
  }
  return data;
}

std::uint32_t read_le_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

std::vector<std::uint8_t> decompress(std::string_view bytes, const PcdHeader& h,
                                     const std::string& name) {
  // Sizes already checked against the file and the header by check_pcd_body.
  const std::uint32_t compressed = read_le_u32(bytes, h.data_offset);
  const std::uint32_t uncompressed = read_le_u32(bytes, h.data_offset + 4);
  std::vector<std::uint8_t> data(uncompressed);
  const unsigned int got =
      lzf_decompress(bytes.data() + h.data_offset + 8, compressed, data.data(), uncompressed);
  if (got != uncompressed) {
    throw InputError(name, "corrupt compressed block (LZF decodes " + std::to_string(got) + " of " +
                               std::to_string(uncompressed) + " bytes)");
  }
  return data;
}

}  // namespace

geom::PointCloud parse_pcd_cloud(std::string_view bytes, const std::string& name) {
  const PcdHeader header = detail::parse_pcd_header(bytes, name);
  detail::check_pcd_body(bytes, header, name);
  if (header.points == 0) return {};
  switch (header.data) {
    case PcdData::kAscii: {
      const std::vector<std::uint8_t> data = encode_ascii(bytes, header, name);
      return decode(header, interleaved(header, data.data()), name);
    }
    case PcdData::kBinary:
      return decode(header,
                    interleaved(header, reinterpret_cast<const std::uint8_t*>(bytes.data()) +
                                            header.data_offset),
                    name);
    case PcdData::kBinaryCompressed: {
      const std::vector<std::uint8_t> data = decompress(bytes, header, name);
      return decode(header, field_by_field(header, data.data()), name);
    }
  }
  return {};
}

}  // namespace tactile::eval
