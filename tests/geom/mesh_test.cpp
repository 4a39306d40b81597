#include "tactile/geom/mesh.hpp"

#include <gtest/gtest.h>

namespace tactile::geom {
namespace {

// Unit cube, outward-oriented, 12 triangles.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(Mesh, ClosedCubeIsWatertightWithUnitVolumeAndAreaSix) {
  const Mesh cube = unit_cube();
  const EdgeReport report = edge_report(cube);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.interior_edges, 18u);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-15);
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-15);
}

TEST(Mesh, FlippedTriangleIsReportedNonManifold) {
  Mesh cube = unit_cube();
  std::swap(cube.triangles[0][1], cube.triangles[0][2]);
  const EdgeReport report = edge_report(cube);
  EXPECT_FALSE(report.watertight());
  EXPECT_EQ(report.non_manifold_edges, 3u);
}

TEST(Mesh, RemovedTriangleLeavesThreeBoundaryEdges) {
  Mesh cube = unit_cube();
  cube.triangles.pop_back();
  EXPECT_EQ(edge_report(cube).boundary_edges, 3u);
}

TEST(Mesh, BoundingBoxAndTriangleNormal) {
  const Mesh cube = unit_cube();
  const BoundingBox box = bounding_box(cube);
  EXPECT_EQ(box.min, Eigen::Vector3d::Zero());
  EXPECT_EQ(box.max, Eigen::Vector3d::Ones());
  EXPECT_EQ(triangle_normal(cube, 0), Eigen::Vector3d(0, 0, -1));
}

}  // namespace
}  // namespace tactile::geom
