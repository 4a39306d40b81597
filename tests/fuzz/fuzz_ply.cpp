// libFuzzer target for the PLY parser behind read_mesh. A tactile::Error is the expected
// answer to bad bytes; any other exception, a sanitizer report or a broken invariant below
// is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ply_io.hpp"
#include "tactile/geom/error.hpp"

namespace {

using tactile::geom::Mesh;

void require(bool condition) {
  if (!condition) std::abort();
}

// What parse_ply promises: indices in range, finite coordinates, normals absent or one per
// vertex, and a mesh that writes and reads back to itself exactly.
void check_invariants(const Mesh& mesh) {
  require(!mesh.triangles.empty());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      require(t[k] >= 0 && static_cast<std::size_t>(t[k]) < mesh.vertices.size());
    }
  }
  for (const Eigen::Vector3d& v : mesh.vertices) require(v.allFinite());
  require(mesh.normals.empty() || mesh.normals.size() == mesh.vertices.size());
  for (const Eigen::Vector3d& n : mesh.normals) require(n.allFinite());
  const Mesh back =
      tactile::geom::detail::parse_ply(tactile::geom::detail::ply_to_bytes(mesh), "again");
  require(back.triangles == mesh.triangles);
  require(back.vertices == mesh.vertices);
  require(back.normals == mesh.normals);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The exact bytes, not a NUL-terminated copy: files are mapped (geom::FileView), and a
  // read past the end of a file whose size is a multiple of the page size would fault.
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check_invariants(tactile::geom::detail::parse_ply(bytes, "fuzz"));
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
