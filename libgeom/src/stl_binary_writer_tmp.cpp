// TODO(merge): replace by geom::write_stl (tactile/geom/stl_io.hpp) and delete.
#include "tactile/geom/stl_binary_writer_tmp.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

void append_u32(std::string& out, std::uint32_t value) {
  for (int byte = 0; byte < 4; ++byte)
    out.push_back(static_cast<char>((value >> (8 * byte)) & 0xff));
}

// Little-endian whatever the host order: go through the bit pattern.
void append_float(std::string& out, double value) {
  const float f = static_cast<float>(value);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  append_u32(out, bits);
}

void append_vector(std::string& out, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) append_float(out, v[k]);
}

void check_mesh(const Mesh& mesh) {
  const double float_max = std::numeric_limits<float>::max();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > float_max) {
      throw InputError("STL", "a vertex coordinate is not finite or not representable as float");
    }
  }
  const long n = static_cast<long>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) throw InputError("STL", "a triangle index is out of range");
    }
  }
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("STL", "too many triangles for binary STL");
  }
}

}  // namespace

std::string binary_stl_bytes_for_now(const Mesh& mesh, const std::string& header) {
  check_mesh(mesh);
  std::string out = header.substr(0, 80);
  out.resize(80, '\0');
  out.reserve(84 + 50 * mesh.triangles.size());
  append_u32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    append_vector(out, triangle_normal(mesh, t));
    for (int k = 0; k < 3; ++k) append_vector(out, mesh.vertices[mesh.triangles[t][k]]);
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

void write_binary_stl_for_now(const std::string& path, const Mesh& mesh,
                              const std::string& header) {
  const std::string bytes = binary_stl_bytes_for_now(mesh, header);
  write_file_atomically(path, [&bytes](std::ostream& stream) {
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace tactile::geom
