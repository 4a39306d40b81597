// The CloudCompare 2.13 options of evaluate(): unsigned C2M, the XY/Z split, the two
// max-distance semantics, compared meshes by their vertices, and distribution fits, each
// against a closed-form case.
#include <gtest/gtest.h>

#include <cmath>

#include "tactile/eval/evaluation.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

geom::Mesh square(double z) {
  geom::Mesh m;
  m.vertices = {{0, 0, z}, {10, 0, z}, {10, 10, z}, {0, 10, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

Geometry mesh_geometry(double z) {
  Geometry g;
  g.mesh = square(z);
  return g;
}

Geometry cloud_geometry(const std::vector<Vector3d>& points) {
  Geometry g;
  g.cloud.points = points;
  return g;
}

EvaluationOptions c2m_only() {
  EvaluationOptions o;
  o.c2c = o.hausdorff = o.thesis_octree = false;
  return o;
}

const std::vector<Vector3d> kHeights{{2, 2, 1}, {3, 3, -2}, {5, 5, 3}, {7, 7, -0.5}};

TEST(EvaluationOptions, UnsignedC2MHasNoSignedField) {
  EvaluationOptions o = c2m_only();
  o.c2m_unsigned_only = true;
  const EvaluationResult r = evaluate(mesh_geometry(0), cloud_geometry(kHeights), o);
  ASSERT_NE(r.find_stats("c2m"), nullptr);
  EXPECT_EQ(r.find_stats("c2m_signed"), nullptr);
  EXPECT_NEAR(r.find_stats("c2m")->mean, 6.5 / 4, 1e-12);
  EXPECT_TRUE(r.field.c2m_signed.empty());
  EXPECT_EQ(distances_as_cloud(r).scalars.count("c2m_signed"), 0u);
}

TEST(EvaluationOptions, MaxDistanceApartLeavesPointsOutClampKeepsThemAtTheLimit) {
  EvaluationOptions o = c2m_only();
  o.max_distance = 2.5;
  const EvaluationResult apart = evaluate(mesh_geometry(0), cloud_geometry(kHeights), o);
  EXPECT_EQ(apart.find_stats("c2m")->count, 3u);
  EXPECT_EQ(apart.find_stats("c2m")->invalid, 1u);
  EXPECT_NEAR(apart.find_stats("c2m")->mean, 3.5 / 3, 1e-12);
  o.max_distance_mode = MaxDistanceMode::Clamp;
  const EvaluationResult clamp = evaluate(mesh_geometry(0), cloud_geometry(kHeights), o);
  EXPECT_EQ(clamp.find_stats("c2m")->count, 4u);
  EXPECT_EQ(clamp.find_stats("c2m")->invalid, 0u);
  EXPECT_NEAR(clamp.find_stats("c2m")->mean, 6.0 / 4, 1e-12);
  EXPECT_NEAR(clamp.find_stats("c2m_signed")->mean, (1 - 2 + 2.5 - 0.5) / 4, 1e-12);
  // C2C the same way: nearest reference point (0, 0, 0).
  EvaluationOptions c = o;
  c.c2m = false;
  c.c2c = true;
  const EvaluationResult cc =
      evaluate(cloud_geometry({{0, 0, 0}}), cloud_geometry({{1, 0, 0}, {0, 4, 0}}), c);
  EXPECT_NEAR(cc.find_stats("c2c")->mean, (1 + 2.5) / 2, 1e-12);
}

TEST(EvaluationOptions, SplitXYZSeparatesHorizontalAndVertical) {
  EvaluationOptions o;
  o.c2m = o.hausdorff = o.thesis_octree = false;
  o.c2c_split = C2CSplit::XY_Z;
  const EvaluationResult r =
      evaluate(cloud_geometry({{0, 0, 0}}), cloud_geometry({{3, 4, 5}, {-6, 8, -1}}), o);
  ASSERT_NE(r.find_stats("c2c_xy"), nullptr);
  EXPECT_EQ(r.find_stats("c2c_x"), nullptr);
  EXPECT_NEAR(r.find_stats("c2c_xy")->mean, 7.5, 1e-12);
  EXPECT_NEAR(r.find_stats("c2c_z")->mean, 2.0, 1e-12);
  EXPECT_EQ(distances_as_cloud(r).scalars.count("c2c_xy"), 1u);
}

TEST(EvaluationOptions, ComparedMeshByItsVertices) {
  EvaluationOptions o = c2m_only();
  o.compared_vertices = true;
  const EvaluationResult r = evaluate(mesh_geometry(0), mesh_geometry(1.5), o);
  EXPECT_EQ(r.compared_points.size(), 4u);
  EXPECT_NEAR(r.find_stats("c2m")->mean, 1.5, 1e-12);
  EXPECT_NEAR(r.find_stats("c2m")->std, 0.0, 1e-12);
}

TEST(EvaluationOptions, FitsEveryMetric) {
  EvaluationOptions o = c2m_only();
  o.fit_distributions = true;
  const EvaluationResult r = evaluate(mesh_geometry(0), cloud_geometry(kHeights), o);
  ASSERT_NE(r.find_fits("c2m"), nullptr);
  ASSERT_NE(r.find_fits("c2m_signed"), nullptr);
  EXPECT_NEAR(r.find_fits("c2m")->gaussian.mean, r.find_stats("c2m")->mean, 1e-12);
}

TEST(EvaluationOptions, LocalModelLowersC2COnASparsePlane) {
  std::vector<Vector3d> reference;
  for (int j = 0; j <= 10; ++j) {
    for (int i = 0; i <= 10; ++i) reference.emplace_back(i, j, 0);
  }
  EvaluationOptions o;
  o.c2m = o.hausdorff = o.thesis_octree = false;
  o.c2c_model.model = LocalModel::LeastSquares;
  const EvaluationResult r =
      evaluate(cloud_geometry(reference), cloud_geometry({{4.5, 4.5, 0.2}, {2.3, 7.6, -0.1}}), o);
  EXPECT_NEAR(r.find_stats("c2c")->mean, 0.15, 1e-12);
}

}  // namespace
}  // namespace tactile::eval
