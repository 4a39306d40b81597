// libFuzzer target for libeval's PCD reader (parse_pcd_cloud: own validation of header and
// body, then our own decoder with liblzf for binary_compressed, from memory, so no
// temporary file). A tactile::Error is the expected answer to bad bytes; any other
// exception, a sanitizer report or a broken invariant is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The exact bytes, not a NUL-terminated copy: files are mapped (geom::FileView), and a
  // read past the end of a file whose size is a multiple of the page size would fault.
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tactile::geom::PointCloud cloud = tactile::eval::parse_pcd_cloud(bytes, "fuzz");
    require(cloud.normals.empty() || cloud.normals.size() == cloud.size());
    for (const auto& [name, values] : cloud.scalars) require(values.size() == cloud.size());
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
