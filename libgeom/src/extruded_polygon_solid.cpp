#include "extruded_polygon_solid.hpp"

namespace tactile::geom::detail {

Mesh extruded_polygon_solid(const std::vector<Eigen::Vector2d>& outline,
                            const std::vector<Eigen::Vector3i>& cap, double length,
                            const Eigen::Matrix3d& frame, const Eigen::Vector3d& origin) {
  const int n = static_cast<int>(outline.size());
  Mesh mesh;
  mesh.vertices.reserve(2 * outline.size());
  for (const double w : {0.0, length}) {
    for (const Eigen::Vector2d& p : outline) {
      mesh.vertices.push_back(origin + frame * Eigen::Vector3d(p.x(), p.y(), w));
    }
  }
  mesh.triangles.reserve(2 * cap.size() + 2 * outline.size());
  for (const Eigen::Vector3i& t : cap) mesh.triangles.emplace_back(t[0], t[2], t[1]);
  for (const Eigen::Vector3i& t : cap) mesh.triangles.emplace_back(t[0] + n, t[1] + n, t[2] + n);
  // The outline runs counter-clockwise, so edge a -> b has the outside on its right:
  // (a, b, b') turns from the edge towards +w, which gives the outward normal.
  for (int a = 0; a < n; ++a) {
    const int b = (a + 1) % n;
    mesh.triangles.emplace_back(a, b, b + n);
    mesh.triangles.emplace_back(a, b + n, a + n);
  }
  return mesh;
}

}  // namespace tactile::geom::detail
