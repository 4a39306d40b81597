// libFuzzer target for libeval's XYZ/ASC reader (parse_xyz_cloud, from memory). A
// tactile::Error is the expected answer to bad bytes; any other exception, a sanitizer
// report or a broken invariant is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The exact bytes, not a NUL-terminated copy (files are mapped: geom::FileView).
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tactile::geom::PointCloud cloud = tactile::eval::parse_xyz_cloud(text, "fuzz");
    if (!cloud.normals.empty() && cloud.normals.size() != cloud.size()) std::abort();
    for (const auto& [name, values] : cloud.scalars) {
      if (values.size() != cloud.size()) std::abort();
    }
    for (const Eigen::Vector3d& p : cloud.points) {
      if (!p.allFinite()) std::abort();
    }
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
