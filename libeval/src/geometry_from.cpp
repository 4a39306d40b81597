#include "tactile/eval/geometry_from.hpp"

#include <utility>

namespace tactile::eval {

Geometry geometry_from_mesh(geom::Mesh mesh) {
  Geometry geometry;
  geometry.cloud.points = mesh.vertices;
  if (mesh.normals.size() == mesh.vertices.size()) geometry.cloud.normals = mesh.normals;
  geometry.mesh = std::move(mesh);
  return geometry;
}

Geometry geometry_from_cloud(geom::PointCloud cloud) {
  Geometry geometry;
  geometry.cloud = std::move(cloud);
  return geometry;
}

}  // namespace tactile::eval
