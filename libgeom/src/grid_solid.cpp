#include "tactile/geom/grid_solid.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

const char* const kWhere = "grid surface";

void check_lattice_shape(const GridSurface& grid) {
  if (grid.rows < 2 || grid.cols < 2) {
    throw InputError(kWhere, "needs at least 2 x 2 vertices, got " + std::to_string(grid.rows) +
                                 " x " + std::to_string(grid.cols));
  }
  const std::size_t expected = static_cast<std::size_t>(grid.rows) * grid.cols;
  if (grid.vertices.size() != expected) {
    throw InputError(kWhere, std::to_string(grid.vertices.size()) + " vertices for a " +
                                 std::to_string(grid.rows) + " x " + std::to_string(grid.cols) +
                                 " lattice");
  }
}

int lattice_index(const GridSurface& grid, int r, int c) { return r * grid.cols + c; }

// The lattice boundary as a closed loop of vertex indices, in the direction the boundary
// edges have in the unflipped triangulation: along row 0 with increasing c, up the last
// column, back along the last row, down the first column.
std::vector<int> boundary_loop(const GridSurface& grid) {
  std::vector<int> loop;
  loop.reserve(2 * (grid.rows + grid.cols) - 4);
  for (int c = 0; c < grid.cols - 1; ++c) loop.push_back(lattice_index(grid, 0, c));
  for (int r = 0; r < grid.rows - 1; ++r) loop.push_back(lattice_index(grid, r, grid.cols - 1));
  for (int c = grid.cols - 1; c > 0; --c) loop.push_back(lattice_index(grid, grid.rows - 1, c));
  for (int r = grid.rows - 1; r > 0; --r) loop.push_back(lattice_index(grid, r, 0));
  return loop;
}

// Twice the signed area of triangle t projected onto the plane normal to `up`.
double projected_double_area(const Mesh& mesh, const Eigen::Vector3i& t,
                             const Eigen::Vector3d& up) {
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).dot(up);
}

void check_vertices_above_base(const GridSurface& top, const Eigen::Vector3d& up,
                               double base_level) {
  for (std::size_t i = 0; i < top.vertices.size(); ++i) {
    const Eigen::Vector3d& v = top.vertices[i];
    if (!v.allFinite()) {
      throw InputError(kWhere, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    if (!(v.dot(up) > base_level)) {
      throw InputError(kWhere, "vertex " + std::to_string(i) + " is at level " +
                                   std::to_string(v.dot(up)) + ", not above the base level " +
                                   std::to_string(base_level));
    }
  }
}

struct UpwardTop {
  Mesh mesh;
  bool flipped = false;  // the winding passed to triangulate_grid
};

// Picks the winding whose normals point along `up` on average, then requires every
// triangle to face up: a single folded or collapsed cell would make the solid invalid.
UpwardTop upward_top(const GridSurface& top, const Eigen::Vector3d& up) {
  UpwardTop result{triangulate_grid(top, false), false};
  Mesh& mesh = result.mesh;
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) total += projected_double_area(mesh, t, up);
  if (total < 0.0) result = UpwardTop{triangulate_grid(top, true), true};
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!(projected_double_area(mesh, mesh.triangles[i], up) > 0.0)) {
      const int cell = static_cast<int>(i / 2);
      const int r = cell / (top.cols - 1);
      const int c = cell % (top.cols - 1);
      throw InputError(kWhere, "not a height field along up: cell (" + std::to_string(r) + ", " +
                                   std::to_string(c) + ") is folded or collapsed");
    }
  }
  return result;
}

}  // namespace

Mesh triangulate_grid(GridSurface grid, bool flip) {
  check_lattice_shape(grid);
  Mesh mesh;
  mesh.vertices = std::move(grid.vertices);
  mesh.triangles.reserve(2 * static_cast<std::size_t>(grid.rows - 1) * (grid.cols - 1));
  for (int r = 0; r + 1 < grid.rows; ++r) {
    for (int c = 0; c + 1 < grid.cols; ++c) {
      const int v00 = lattice_index(grid, r, c);
      const int v01 = lattice_index(grid, r, c + 1);
      const int v11 = lattice_index(grid, r + 1, c + 1);
      const int v10 = lattice_index(grid, r + 1, c);
      if (flip) {
        mesh.triangles.emplace_back(v00, v11, v01);
        mesh.triangles.emplace_back(v00, v10, v11);
      } else {
        mesh.triangles.emplace_back(v00, v01, v11);
        mesh.triangles.emplace_back(v00, v11, v10);
      }
    }
  }
  return mesh;
}

Mesh close_grid_to_solid(const GridSurface& top, const Eigen::Vector3d& up, double base_level) {
  check_lattice_shape(top);
  if (!up.allFinite() || std::abs(up.norm() - 1.0) > 1e-9) {
    throw InputError(kWhere, "the up direction must be a unit vector");
  }
  if (!std::isfinite(base_level)) throw InputError(kWhere, "the base level must be finite");
  check_vertices_above_base(top, up, base_level);

  UpwardTop upward = upward_top(top, up);
  Mesh& solid = upward.mesh;
  const int n = static_cast<int>(top.vertices.size());

  // Base: the projected lattice with reversed winding, so that it faces -up.
  solid.vertices.reserve(2 * top.vertices.size());
  for (const Eigen::Vector3d& v : top.vertices) {
    solid.vertices.push_back(v - (v.dot(up) - base_level) * up);
  }
  const std::size_t top_triangles = solid.triangles.size();
  for (std::size_t i = 0; i < top_triangles; ++i) {
    const Eigen::Vector3i t = solid.triangles[i];
    solid.triangles.emplace_back(t[0] + n, t[2] + n, t[1] + n);
  }

  // Walls: the top uses each boundary edge a -> b, so its wall uses b -> a; the base
  // (reversed) uses b' -> a', so the wall uses a' -> b'.
  std::vector<int> loop = boundary_loop(top);
  if (upward.flipped) std::reverse(loop.begin(), loop.end());
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int a = loop[k];
    const int b = loop[(k + 1) % loop.size()];
    solid.triangles.emplace_back(b, a, a + n);
    solid.triangles.emplace_back(b, a + n, b + n);
  }
  return std::move(solid);
}

}  // namespace tactile::geom
