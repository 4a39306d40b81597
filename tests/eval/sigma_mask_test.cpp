#include "tactile/eval/sigma_mask.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

// The unit square as two triangles, (0,1,2) and (0,2,3), with vertex normals.
Geometry unit_square() {
  geom::Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.normals.assign(4, Vector3d::UnitZ());
  return Geometry(mesh);
}

TEST(SigmaMask, KeepsTrianglesWhoseCornersAreAllWithinTheBound) {
  SigmaMaskReport report;
  // Vertex 3 is uncertain: only triangle (0,1,2) has all three corners within 0.1.
  const Geometry kept = mask_by_sigma(unit_square(), {0.01, 0.02, 0.1, 0.5}, 0.1, "m", &report);
  ASSERT_TRUE(kept.mesh.has_value());
  EXPECT_EQ(kept.mesh->triangles.size(), 1u);
  EXPECT_EQ(kept.mesh->vertices.size(), 3u);  // vertex 3 dropped with its triangle
  EXPECT_EQ(kept.mesh->normals.size(), 3u);
  EXPECT_EQ(kept.cloud.points.size(), 3u);
  EXPECT_EQ(report.kept, 1u);
  EXPECT_EQ(report.total, 2u);
  EXPECT_DOUBLE_EQ(report.kept_area, 0.5);
  EXPECT_DOUBLE_EQ(report.total_area, 1.0);
  // The kept triangle is the first one, re-indexed onto the kept vertices.
  for (int k = 0; k < 3; ++k) {
    const Vector3d& v = kept.mesh->vertices[static_cast<std::size_t>(kept.mesh->triangles[0][k])];
    EXPECT_EQ(v, unit_square().mesh->vertices[static_cast<std::size_t>(k)]);
  }
}

TEST(SigmaMask, CloudKeepsItsPointsAndFieldsInStep) {
  geom::PointCloud cloud;
  cloud.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  cloud.scalars["sigma"] = {0.3, 0.05, 0.2};
  cloud.scalars["other"] = {7, 8, 9};
  SigmaMaskReport report;
  const Geometry kept = mask_by_sigma(Geometry(cloud), cloud.scalars["sigma"], 0.2, "c", &report);
  EXPECT_FALSE(kept.mesh.has_value());
  ASSERT_EQ(kept.cloud.points.size(), 2u);
  EXPECT_EQ(kept.cloud.points[0], Vector3d(1, 0, 0));
  EXPECT_EQ(kept.cloud.points[1], Vector3d(2, 0, 0));  // sigma == bound is kept
  EXPECT_EQ(kept.cloud.scalars.at("other"), (std::vector<double>{8, 9}));
  EXPECT_EQ(report.kept, 2u);
  EXPECT_EQ(report.total, 3u);
}

TEST(SigmaMask, BadInputNamesTheProblem) {
  const auto reason = [](const auto& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  const Geometry square = unit_square();
  EXPECT_NE(reason([&] {
              mask_by_sigma(square, {0, 0, 0}, 1, "m.ply");
            }).find("3 sigma values for 4 vertices"),
            std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(reason([&] {
              mask_by_sigma(square, {0, nan, 0, 0}, 1, "m.ply");
            }).find("sigma of vertex 1 is negative or not finite"),
            std::string::npos);
  EXPECT_NE(reason([&] {
              mask_by_sigma(square, {0, 0, 0, 0}, -1, "m.ply");
            }).find("negative"),
            std::string::npos);
  EXPECT_NE(reason([&] {
              mask_by_sigma(square, {1, 1, 1, 1}, 0.5, "m.ply");
            }).find("no triangle has sigma <= 0.5 mm"),
            std::string::npos);
}

}  // namespace
}  // namespace tactile::eval
