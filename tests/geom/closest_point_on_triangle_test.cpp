#include "tactile/geom/closest_point_on_triangle.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

constexpr double kTol = 1e-12;

// Reference triangle in the plane z = 0 with dyadic coordinates, so that the expected
// closest points below are exact in double.
const Vector3d kA(0, 0, 0), kB(2, 0, 0), kC(0, 2, 0);

struct RegionCase {
  Vector3d p;
  Vector3d closest;
  Vector3d barycentric;
  TriangleFeature feature;
};

TEST(ClosestPointOnTriangle, EachVoronoiRegionGivesItsFeatureExactly) {
  const RegionCase cases[] = {
      {{0.5, 0.5, 3}, {0.5, 0.5, 0}, {0.5, 0.25, 0.25}, TriangleFeature::Face},
      {{-1, -1, 1}, kA, {1, 0, 0}, TriangleFeature::Vertex0},
      {{3, -1, 0}, kB, {0, 1, 0}, TriangleFeature::Vertex1},
      {{-1, 3, 0}, kC, {0, 0, 1}, TriangleFeature::Vertex2},
      {{1, -1, 2}, {1, 0, 0}, {0.5, 0.5, 0}, TriangleFeature::Edge0},
      {{2, 2, 0}, {1, 1, 0}, {0, 0.5, 0.5}, TriangleFeature::Edge1},
      {{-1, 1, -2}, {0, 1, 0}, {0.5, 0, 0.5}, TriangleFeature::Edge2},
  };
  for (const RegionCase& c : cases) {
    const TrianglePoint r = closest_point_on_triangle(c.p, kA, kB, kC);
    EXPECT_EQ(r.feature, c.feature) << to_string(c.feature);
    EXPECT_EQ(r.point, c.closest) << to_string(c.feature);
    EXPECT_EQ(r.barycentric, c.barycentric) << to_string(c.feature);
  }
}

TEST(ClosestPointOnTriangle, PointsOnVerticesReportTheVertex) {
  EXPECT_EQ(closest_point_on_triangle(kA, kA, kB, kC).feature, TriangleFeature::Vertex0);
  EXPECT_EQ(closest_point_on_triangle(kB, kA, kB, kC).feature, TriangleFeature::Vertex1);
  EXPECT_EQ(closest_point_on_triangle(kC, kA, kB, kC).feature, TriangleFeature::Vertex2);
  EXPECT_EQ(closest_point_on_triangle(kB, kA, kB, kC).point, kB);
}

TEST(ClosestPointOnTriangle, PointsOnEdgesReportTheEdge) {
  const TrianglePoint e0 = closest_point_on_triangle(Vector3d(0.5, 0, 0), kA, kB, kC);
  EXPECT_EQ(e0.feature, TriangleFeature::Edge0);
  EXPECT_EQ(e0.point, Vector3d(0.5, 0, 0));
  EXPECT_EQ(e0.barycentric, Vector3d(0.75, 0.25, 0));
  const TrianglePoint e1 = closest_point_on_triangle(Vector3d(1.5, 0.5, 0), kA, kB, kC);
  EXPECT_EQ(e1.feature, TriangleFeature::Edge1);
  EXPECT_EQ(e1.point, Vector3d(1.5, 0.5, 0));
  const TrianglePoint e2 = closest_point_on_triangle(Vector3d(0, 1.5, 0), kA, kB, kC);
  EXPECT_EQ(e2.feature, TriangleFeature::Edge2);
  EXPECT_EQ(e2.point, Vector3d(0, 1.5, 0));
  EXPECT_EQ(e2.barycentric, Vector3d(0.25, 0, 0.75));
}

// Independent oracle: project onto the plane; if the projection is inside (by signed
// areas), it is the answer; otherwise the answer lies on one of the three segments.
Vector3d closest_point_on_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return a + s * (b - a);
}

double oracle_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - n * n.dot(p - a);
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return (p - q).norm();
  return std::min({(p - closest_point_on_segment(p, a, b)).norm(),
                   (p - closest_point_on_segment(p, b, c)).norm(),
                   (p - closest_point_on_segment(p, c, a)).norm()});
}

TEST(ClosestPointOnTriangle, RandomTrianglesAgreeWithProjectionOracle) {
  std::mt19937 rng(20240517);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  auto random_point = [&] { return Vector3d(coord(rng), coord(rng), coord(rng)); };
  for (int i = 0; i < 2000; ++i) {
    const Vector3d a = random_point(), b = random_point(), c = random_point();
    const Vector3d p = random_point();
    const TrianglePoint r = closest_point_on_triangle(p, a, b, c);
    EXPECT_NEAR((p - r.point).norm(), oracle_distance(p, a, b, c), kTol);
    // The barycentric weights are a convex combination that reproduces the point.
    EXPECT_NEAR(r.barycentric.sum(), 1.0, kTol);
    EXPECT_GE(r.barycentric.minCoeff(), -kTol);
    const Vector3d from_weights =
        r.barycentric[0] * a + r.barycentric[1] * b + r.barycentric[2] * c;
    EXPECT_NEAR((from_weights - r.point).norm(), 0.0, 1e-11);
    // The weights that are zero match the reported feature.
    switch (r.feature) {
      case TriangleFeature::Face:
        EXPECT_GT(r.barycentric.minCoeff(), 0.0);
        break;
      case TriangleFeature::Edge0:
        EXPECT_EQ(r.barycentric[2], 0.0);
        break;
      case TriangleFeature::Edge1:
        EXPECT_EQ(r.barycentric[0], 0.0);
        break;
      case TriangleFeature::Edge2:
        EXPECT_EQ(r.barycentric[1], 0.0);
        break;
      case TriangleFeature::Vertex0:
        EXPECT_EQ(r.barycentric[0], 1.0);
        break;
      case TriangleFeature::Vertex1:
        EXPECT_EQ(r.barycentric[1], 1.0);
        break;
      case TriangleFeature::Vertex2:
        EXPECT_EQ(r.barycentric[2], 1.0);
        break;
    }
  }
}

TEST(ClosestPointOnTriangle, CollinearTriangleIsTreatedAsItsSegments) {
  const Vector3d a(0, 0, 0), b(1, 1, 1), c(2, 2, 2);
  const TrianglePoint beyond = closest_point_on_triangle(Vector3d(3, 3, 3), a, b, c);
  EXPECT_EQ(beyond.feature, TriangleFeature::Vertex2);
  EXPECT_EQ(beyond.point, c);
  const Vector3d foot(0.5, 0.5, 0.5);
  const Vector3d off = foot + Vector3d(1, -1, 0);
  const TrianglePoint side = closest_point_on_triangle(off, a, b, c);
  EXPECT_NEAR((side.point - foot).norm(), 0.0, kTol);
  EXPECT_NEAR((off - side.point).norm(), std::sqrt(2.0), kTol);
}

TEST(ClosestPointOnTriangle, RepeatedVerticesGiveThatPoint) {
  const Vector3d a(1, 2, 3);
  const TrianglePoint r = closest_point_on_triangle(Vector3d(4, 6, 3), a, a, a);
  EXPECT_EQ(r.point, a);
  EXPECT_EQ(r.feature, TriangleFeature::Vertex0);
  EXPECT_EQ(r.barycentric, Vector3d(1, 0, 0));
}

TEST(ClosestPointOnTriangle, SliverTriangleStaysFiniteAndCorrect) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0.5, 1e-20, 0);
  const Vector3d p(0.25, 0.5, 0.5);
  const TrianglePoint r = closest_point_on_triangle(p, a, b, c);
  ASSERT_TRUE(r.point.allFinite());
  EXPECT_NEAR((p - r.point).norm(), std::sqrt(0.5), kTol);
}

}  // namespace
}  // namespace tactile::geom
