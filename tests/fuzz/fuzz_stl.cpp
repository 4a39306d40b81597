// libFuzzer target for parse_stl. A tactile::Error is the expected answer to bad bytes;
// any other exception, a sanitizer report or a broken invariant below is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tactile/geom/error.hpp"
#include "tactile/geom/stl_io.hpp"

namespace {

using tactile::geom::Mesh;
using tactile::geom::StlFormat;

void require(bool condition) {
  if (!condition) std::abort();
}

// What parse_stl promises: indices in range, finite coordinates, and a mesh that writes
// and reads back to itself exactly (binary and ASCII).
void check_invariants(const Mesh& mesh) {
  require(!mesh.triangles.empty());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      require(t[k] >= 0 && static_cast<std::size_t>(t[k]) < mesh.vertices.size());
    }
  }
  for (const Eigen::Vector3d& v : mesh.vertices) require(v.allFinite());
  tactile::geom::count_degenerate_triangles(mesh);
  for (StlFormat format : {StlFormat::Binary, StlFormat::Ascii}) {
    const Mesh back = tactile::geom::parse_stl(tactile::geom::stl_to_bytes(mesh, format), "again");
    require(back.triangles == mesh.triangles);
    require(back.vertices == mesh.vertices);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The exact bytes, not a NUL-terminated copy: files are mapped (geom::FileView), and a
  // read past the end of a file whose size is a multiple of the page size would fault.
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check_invariants(tactile::geom::parse_stl(bytes, "fuzz"));
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
