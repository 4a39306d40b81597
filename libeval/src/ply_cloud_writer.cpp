// PointCloud -> PLY that CloudCompare 2.11 opens with its scalar fields: it loads a vertex
// property as a scalar field only when it is called "scalar_<name>" (and drops others in
// -SILENT mode), so every scalar field is written under that name.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "cloud_io_common.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/atomic_file.hpp"

namespace tactile::eval {
namespace {

std::string ply_header(const geom::PointCloud& cloud, bool binary) {
  std::string h = "ply\n";
  h += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  h += "comment written by tactile\n";
  h += "element vertex " + std::to_string(cloud.size()) + "\n";
  h += "property double x\nproperty double y\nproperty double z\n";
  if (cloud.has_normals()) h += "property double nx\nproperty double ny\nproperty double nz\n";
  for (const auto& [field, values] : cloud.scalars) h += "property double scalar_" + field + "\n";
  h += "end_header\n";
  return h;
}

// Little-endian whatever the host: the bytes of the IEEE-754 value, least significant first.
void append_le_double(std::string* out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

void append_ascii_double(std::string* out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out->append(buffer, static_cast<std::size_t>(n));
}

// The values of point i in header order.
template <typename Append>
void for_each_value(const geom::PointCloud& cloud, std::size_t i, Append append) {
  for (int k = 0; k < 3; ++k) append(cloud.points[i][k]);
  if (cloud.has_normals()) {
    for (int k = 0; k < 3; ++k) append(cloud.normals[i][k]);
  }
  for (const auto& [field, values] : cloud.scalars) append(values[i]);
}

}  // namespace

namespace detail {

void write_ply_cloud(std::ostream& out, const geom::PointCloud& cloud, bool binary) {
  const std::string header = ply_header(cloud, binary);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  std::string chunk;  // written in ~64 KiB pieces: a 1M-point cloud never sits in memory twice
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (binary) {
      for_each_value(cloud, i, [&](double v) { append_le_double(&chunk, v); });
    } else {
      bool first = true;
      for_each_value(cloud, i, [&](double v) {
        if (!first) chunk += ' ';
        first = false;
        append_ascii_double(&chunk, v);
      });
      chunk += '\n';
    }
    if (chunk.size() >= (1u << 16)) {
      out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      chunk.clear();
    }
  }
  out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
}

}  // namespace detail

void write_cloud_ply(const std::string& path, const geom::PointCloud& cloud, bool binary) {
  detail::check_cloud_for_writing(cloud, path);
  geom::write_file_atomically(
      path, [&](std::ostream& out) { detail::write_ply_cloud(out, cloud, binary); });
}

}  // namespace tactile::eval
