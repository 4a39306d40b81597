// libFuzzer target for read_mesh on .obj (through assimp) and .off (libgeom's own reader
// since assimp crashed on two of this target's inputs; the first input byte picks the
// extension, the rest is the file). A tactile::Error is the
// expected answer to bad bytes; any other exception escaping, a sanitizer report or a
// broken invariant of read_mesh's result is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_temp_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const tactile::fuzz::TempFile file(data + 1, size - 1, data[0] % 2 ? ".off" : ".obj");
  try {
    const tactile::geom::Mesh mesh = tactile::geom::read_mesh(file.path());
    if (mesh.triangles.empty()) std::abort();
    for (const Eigen::Vector3i& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size()) std::abort();
      }
    }
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (!v.allFinite()) std::abort();
    }
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size()) std::abort();
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
