#include "tactile/geom/tessellate.hpp"

#include <algorithm>
#include <limits>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Lattice index I -> (cell, local parameter) for `cells` cells of k - 1 steps each. The
// last lattice line belongs to the last cell at parameter 1.
std::pair<int, double> locate(int index, int cells, int steps) {
  const int cell = std::min(index / steps, cells - 1);
  return {cell, static_cast<double>(index - cell * steps) / steps};
}

Eigen::Vector3d mean_contact_normal(const PatchGrid& patches) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int r = 0; r <= patches.rows(); ++r) {
    for (int c = 0; c <= patches.cols(); ++c) {
      const int pr = std::min(r, patches.rows() - 1);
      const int pc = std::min(c, patches.cols() - 1);
      sum += patches.normal(pr, pc, r == pr ? 0.0 : 1.0, c == pc ? 0.0 : 1.0);
    }
  }
  return sum.normalized();
}

// Samples the lattice once; `normals` (optional) receives the unit normals.
GridSurface sample_lattice_with_normals(const PatchGrid& patches, int k,
                                        std::vector<Eigen::Vector3d>* normals) {
  if (k < 2) throw InputError("--samples", "needs at least 2 samples per patch side");
  const int steps = k - 1;
  GridSurface lattice;
  lattice.rows = patches.rows() * steps + 1;
  lattice.cols = patches.cols() * steps + 1;
  const std::size_t count = static_cast<std::size_t>(lattice.rows) * lattice.cols;
  lattice.vertices.resize(count);
  if (normals) normals->resize(count);
  for (int i = 0; i < lattice.rows; ++i) {
    const auto [r, a] = locate(i, patches.rows(), steps);
    for (int j = 0; j < lattice.cols; ++j) {
      const auto [c, b] = locate(j, patches.cols(), steps);
      const std::size_t index = static_cast<std::size_t>(i) * lattice.cols + j;
      if (normals) {
        const PatchGrid::Sample s = patches.sample(r, c, a, b);
        lattice.vertices[index] = s.point;
        (*normals)[index] = s.normal;
      } else {
        lattice.vertices[index] = patches.point(r, c, a, b);
      }
    }
  }
  return lattice;
}

}  // namespace

GridSurface sample_lattice(const PatchGrid& patches, int k) {
  return sample_lattice_with_normals(patches, k, nullptr);
}

Mesh tessellate(const PatchGrid& patches, const TessellationOptions& options) {
  std::vector<Eigen::Vector3d> normals;
  const bool want_normals = options.vertex_normals && !options.solid;
  GridSurface lattice = sample_lattice_with_normals(patches, options.samples_per_side,
                                                    want_normals ? &normals : nullptr);
  if (options.solid) {
    const Eigen::Vector3d up = mean_contact_normal(patches);
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : lattice.vertices) lowest = std::min(lowest, v.dot(up));
    return close_grid_to_solid(lattice, up, lowest - options.base_thickness);
    // (a solid's vertex normals would be ambiguous at the rim: none)
  }
  // triangulate_grid's unflipped winding faces (cols x rows) of the lattice; the patches
  // face the contact normals with (rows x cols) unless their u and v are swapped.
  Mesh mesh = triangulate_grid(std::move(lattice), !patches.uv_swapped());
  mesh.normals = std::move(normals);
  return mesh;
}

}  // namespace tactile::geom
