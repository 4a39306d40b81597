#pragma once
// The geometry MeshQuery keeps of a mesh: its vertices and triangles, copied (24 bytes a
// vertex and 12 a triangle, about 24 a triangle on a closed mesh, where a copy of three
// corners per triangle took 72).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace tactile::geom::detail {

struct IndexedTriangles {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // validated: every index is a vertex

  std::size_t size() const { return triangles.size(); }
  std::array<Eigen::Vector3d, 3> corners(std::size_t t) const {
    const Eigen::Vector3i& i = triangles[t];
    return {vertices[static_cast<std::size_t>(i[0])], vertices[static_cast<std::size_t>(i[1])],
            vertices[static_cast<std::size_t>(i[2])]};
  }
};

}  // namespace tactile::geom::detail
