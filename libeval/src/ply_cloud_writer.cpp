// PointCloud -> PLY that CloudCompare 2.11 opens with its scalar fields: it loads a vertex
// property as a scalar field only when it is called "scalar_<name>" (and drops others in
// -SILENT mode), so every scalar field is written under that name.
//
// The writer reads columns in place (PlyColumn: a strided view, optionally masked to NaN),
// so that a 10M-point evaluation is written from its own arrays without first copying them
// into a PointCloud (write_distances_ply).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "cloud_io_common.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/atomic_file.hpp"

namespace tactile::eval {
namespace {

// Output is buffered in pieces of about this size.
constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::string ply_header(std::size_t count, const std::vector<detail::PlyColumn>& columns,
                       bool binary) {
  std::string h = "ply\n";
  h += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  h += "comment written by tactile\n";
  h += "element vertex " + std::to_string(count) + "\n";
  for (const detail::PlyColumn& c : columns)
    h += std::string("property ") + (c.as_float ? "float " : "double ") + c.name + "\n";
  h += "end_header\n";
  return h;
}

// Little-endian whatever the host: the bytes of the IEEE-754 value, least significant first.
template <class Real, class Bits>
void store_le(char* out, Real value) {
  static_assert(sizeof(Real) == sizeof(Bits), "same width");
  if constexpr (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__) {
    std::memcpy(out, &value, sizeof value);
  } else {
    Bits bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (std::size_t i = 0; i < sizeof bits; ++i)
      out[i] = static_cast<char>((bits >> (8 * i)) & 0xffu);
  }
}

std::size_t value_bytes(const detail::PlyColumn& column) {
  return column.as_float ? sizeof(float) : sizeof(double);
}

// The binary body, a block of rows at a time and a column at a time within it: one tight
// strided loop per column instead of a string append per value (the whole 1M-point C2C
// command, which writes 56 MB, went from 0.44 s to 0.40 s).
void write_binary_rows(std::ostream& out, std::size_t count,
                       const std::vector<detail::PlyColumn>& columns) {
  std::size_t row = 0;
  for (const detail::PlyColumn& c : columns) row += value_bytes(c);
  const std::size_t rows_per_block = std::max<std::size_t>(1, kBufferBytes / row);
  std::vector<char> block(rows_per_block * row);
  for (std::size_t first = 0; first < count; first += rows_per_block) {
    const std::size_t rows = std::min(rows_per_block, count - first);
    char* to = block.data();
    for (const detail::PlyColumn& c : columns) {
      if (c.as_float) {
        for (std::size_t i = 0; i < rows; ++i)
          store_le<float, std::uint32_t>(to + i * row, static_cast<float>(c.at(first + i)));
      } else {
        for (std::size_t i = 0; i < rows; ++i)
          store_le<double, std::uint64_t>(to + i * row, c.at(first + i));
      }
      to += value_bytes(c);
    }
    out.write(block.data(), static_cast<std::streamsize>(rows * row));
  }
}

// %.17g reads back as the same double, also in a "float" column (whose values are exact
// floats): a reader that parses it as double gets the value itself, not its 9-digit twin.
void append_ascii_double(std::string* out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out->append(buffer, static_cast<std::size_t>(n));
}

}  // namespace

namespace detail {

const double* coordinates(const std::vector<Eigen::Vector3d>& v, int axis) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d is three doubles");
  return v.empty() ? nullptr : v.front().data() + axis;
}

std::vector<PlyColumn> coordinate_columns(const std::vector<Eigen::Vector3d>& v,
                                          const char* const (&names)[3], bool as_float) {
  std::vector<PlyColumn> columns;
  for (int k = 0; k < 3; ++k)
    columns.push_back({names[k], coordinates(v, k), 3, nullptr, as_float});
  return columns;
}

bool exactly_floats(const std::vector<Eigen::Vector3d>& v) {
  return std::all_of(v.begin(), v.end(),
                     [](const Eigen::Vector3d& p) { return p.cast<float>().cast<double>() == p; });
}

std::vector<PlyColumn> coordinate_columns(const std::vector<Eigen::Vector3d>& v,
                                          const char* const (&names)[3]) {
  return coordinate_columns(v, names, exactly_floats(v));
}

std::vector<PlyColumn> cloud_columns(const geom::PointCloud& cloud) {
  std::vector<PlyColumn> columns = coordinate_columns(cloud.points, {"x", "y", "z"});
  if (cloud.has_normals()) {
    for (PlyColumn& c : coordinate_columns(cloud.normals, {"nx", "ny", "nz"}))
      columns.push_back(std::move(c));
  }
  for (const auto& [field, values] : cloud.scalars)
    columns.push_back({"scalar_" + field, values.data(), 1});
  return columns;
}

void write_ply_header(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                      bool binary) {
  const std::string header = ply_header(count, columns, binary);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
}

void write_ply_columns(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                       bool binary) {
  write_ply_header(out, count, columns, binary);
  write_ply_rows(out, count, columns, binary);
}

void write_ply_rows(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                    bool binary) {
  if (binary) {
    write_binary_rows(out, count, columns);
    return;
  }
  std::string chunk;
  chunk.reserve(kBufferBytes + 64 * columns.size());
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) chunk += ' ';
      append_ascii_double(&chunk, columns[c].at(i));
    }
    chunk += '\n';
    if (chunk.size() >= kBufferBytes) {
      out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      chunk.clear();
    }
  }
  out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
}

void write_ply_cloud(std::ostream& out, const geom::PointCloud& cloud, bool binary) {
  write_ply_columns(out, cloud.size(), cloud_columns(cloud), binary);
}

}  // namespace detail

void write_cloud_ply(const std::string& path, const geom::PointCloud& cloud, bool binary) {
  detail::check_cloud_for_writing(cloud, path);
  geom::write_file_atomically(
      path, [&](std::ostream& out) { detail::write_ply_cloud(out, cloud, binary); });
}

}  // namespace tactile::eval
