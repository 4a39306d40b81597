// libFuzzer target for libeval's PLY cloud readers: parse_ply_cloud (behind read_cloud and
// read_geometry) and PlyChunkReader (tactile eval --chunk), which must read the points
// parse_ply_cloud reads wherever both accept a file. A tactile::Error is the expected
// answer to bad bytes; any other exception, a sanitizer report or a broken invariant below
// is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "cloud_io_common.hpp"
#include "fuzz_temp_file.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/ply_chunk_reader.hpp"
#include "tactile/geom/error.hpp"

namespace {

using tactile::geom::PointCloud;

void require(bool condition) {
  if (!condition) std::abort();
}

bool same_value(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same_cloud(const PointCloud& a, const PointCloud& b) {
  if (a.size() != b.size() || a.normals.size() != b.normals.size() ||
      a.scalars.size() != b.scalars.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!same_value(a.points[i][k], b.points[i][k])) return false;
      if (a.has_normals() && !same_value(a.normals[i][k], b.normals[i][k])) return false;
    }
  }
  for (const auto& [name, values] : a.scalars) {
    const auto it = b.scalars.find(name);
    if (it == b.scalars.end()) return false;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!same_value(values[i], it->second[i])) return false;
    }
  }
  return true;
}

// What parse_ply_cloud promises: normals absent or one per point, every scalar field one
// value per point; and a cloud the writer accepts reads back to itself, in both encodings.
void check_invariants(const PointCloud& cloud) {
  require(cloud.normals.empty() || cloud.normals.size() == cloud.size());
  for (const auto& [name, values] : cloud.scalars) require(values.size() == cloud.size());
  try {
    tactile::eval::detail::check_cloud_for_writing(cloud, "again");
  } catch (const tactile::InputError&) {
    return;  // empty, non-finite or a name the writer refuses: nothing to round-trip
  }
  for (const bool binary : {true, false}) {
    std::ostringstream out;
    tactile::eval::detail::write_ply_cloud(out, cloud, binary);
    require(same_cloud(cloud, tactile::eval::parse_ply_cloud(out.str(), "again")));
  }
}

// The same file read in blocks of 3 points: nullptr where the chunk reader refuses it.
std::unique_ptr<std::vector<Eigen::Vector3d>> read_in_blocks(const std::uint8_t* data,
                                                             std::size_t size) {
  const tactile::fuzz::TempFile file(data, size, ".ply");
  try {
    tactile::eval::PlyChunkReader reader(file.path());
    auto all = std::make_unique<std::vector<Eigen::Vector3d>>();
    std::vector<Eigen::Vector3d> block;
    while (reader.read(3, block) > 0) {
      require(block.size() <= 3);
      all->insert(all->end(), block.begin(), block.end());
    }
    require(all->size() == reader.size() && reader.position() == reader.size());
    return all;
  } catch (const tactile::Error&) {
    return nullptr;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The exact bytes, not a NUL-terminated copy: files are mapped (geom::FileView), and a
  // read past the end of a file whose size is a multiple of the page size would fault.
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto blocks = read_in_blocks(data, size);
  try {
    const PointCloud cloud = tactile::eval::parse_ply_cloud(bytes, "fuzz");
    check_invariants(cloud);
    if (blocks) {
      require(blocks->size() == cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) require(blocks->at(i) == cloud.points[i]);
    }
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
