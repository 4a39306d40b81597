#pragma once
// Uniform, area-weighted random points on a triangle mesh: the compared cloud when the
// compared data is a mesh, or a dense cloud of a reference. Seeded and reproducible on
// every platform (the same seed gives the same points bit for bit).
#include <cstddef>
#include <cstdint>

#include "tactile/geom/mesh.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct SamplingOptions {
  std::size_t count = 0;  // exactly this many points, or
  double density = 0.0;   // points per mm^2 (expected count = area x density);
                          // exactly one of count and density must be > 0
  std::uint64_t seed = 1;
  bool normals = true;  // give each point the unit normal of its triangle (from winding)
};

// Samples `mesh` uniformly with respect to area.
//   count mode:   each point picks a triangle with probability area / total area (binary
//                 search on the cumulative areas), then a point in it by the square-root
//                 barycentric formula of Osada et al. (2002), p = (1 - sqrt r1) a +
//                 sqrt r1 (1 - r2) b + sqrt r1 r2 c; exactly `count` points.
//   density mode: triangle t gets floor(area_t x density) points plus one more with
//                 probability equal to the fractional part (CloudCompare's rule, but
//                 seeded); points in mesh triangle order.
// Random numbers: std::mt19937_64(seed), doubles in [0, 1) from its top 53 bits (no
// std::uniform_real_distribution, whose output differs between standard libraries).
// Degenerate (zero-area) triangles never receive points. Output in the mesh's units.
// Throws InputError("mesh sampling", reason) for: neither or both of count and density,
// a non-finite or negative density, a mesh without triangles, a vertex index out of
// range, a non-finite vertex, zero total area, or a density that would give more than
// 2^31 points.
geom::PointCloud sample_mesh(const geom::Mesh& mesh, const SamplingOptions& options);

}  // namespace tactile::eval
