#include "tactile/geom/control_point.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Contact on a circle of radius R about the origin in the x-z plane, at angle phi from +z.
struct Circle {
  double radius;
  Eigen::Vector3d point(double phi) const {
    return radius * Eigen::Vector3d(std::sin(phi), 0, std::cos(phi));
  }
  Eigen::Vector3d normal(double phi) const { return {std::sin(phi), 0, std::cos(phi)}; }
};

TEST(ControlPoint, OnAPlaneTheControlPointIsTheMidpoint) {
  const Eigen::Vector3d n(0.1, -0.2, 1.0);
  const Eigen::Vector3d p1(0, 0, 5);
  Eigen::Vector3d p2(20, 3, 0);
  p2.z() = 5 - (n.x() * p2.x() + n.y() * p2.y()) / n.z();  // on the plane through p1
  const ControlPointResult cp = control_point(p1, n, p2, n);
  EXPECT_EQ(cp.kind, ControlPointCase::ParallelPlanes);
  EXPECT_LT((cp.point - 0.5 * (p1 + p2)).norm(), 1e-12);
}

TEST(ControlPoint, OnACircleItIsTheTangentIntersection) {
  // Symmetric contacts at +-phi: both tangent lines meet at R / cos(phi) on the z axis, and
  // that point lies in the vertical plane already (the x-z plane).
  const Circle circle{60.0};
  const double phi = 0.2;
  const ControlPointResult cp =
      control_point(circle.point(-phi), circle.normal(-phi), circle.point(phi), circle.normal(phi));
  EXPECT_EQ(cp.kind, ControlPointCase::Regular);
  EXPECT_FALSE(cp.corrected);
  EXPECT_LT((cp.point - Eigen::Vector3d(0, 0, 60.0 / std::cos(phi))).norm(), 1e-10);
}

TEST(ControlPoint, SkewLinesClosestPointsByHand) {
  // p1 = 0 with normal z, p2 = (10, 0, 0) with normal (-1, 0, 1)/sqrt2 (a concave corner).
  // plane1: z = 0, so p2' = p2 and l1 = (10, 0, 0). plane2: z = x - 10,
  // p1' = (5, 0, -5), l2 = p1' - p2 = (-5, 0, -5). L1 and L2 meet at (10, 0, 0) = p2 (t1 = 1, t2 =
  // 0); the vertical plane is y = 0, so cp = p2 before Algorithm 1; |cp - p1| = 10 >= |p1p2|
  // triggers it: move along p1 - cp to the bisector x = 5, i.e. cp = (5, 0, 0).
  const ControlPointResult cp = control_point({0, 0, 0}, {0, 0, 1}, {10, 0, 0}, {-1, 0, 1});
  EXPECT_EQ(cp.kind, ControlPointCase::Regular);
  EXPECT_TRUE(cp.corrected);
  EXPECT_LT((cp.point - Eigen::Vector3d(5, 0, 0)).norm(), 1e-12);
}

TEST(ControlPoint, AlgorithmOneResultIsEquidistantAndOnTheLineToTheFarContact) {
  // Nearly parallel planes push the skew-line point far away; the correction brings it
  // back to the bisector plane of p1p2.
  const Eigen::Vector3d p1(0, 0, 0), p2(20, 0, 1);
  const Eigen::Vector3d n1(0, 0, 1), n2(-1e-4, 0, 1);
  const ControlPointResult cp = control_point(p1, n1, p2, n2);
  ASSERT_TRUE(cp.corrected);
  EXPECT_NEAR((cp.point - p1).norm(), (cp.point - p2).norm(), 1e-9);
  EXPECT_LT((cp.point - p1).norm(), (p2 - p1).norm());
}

TEST(ControlPoint, ProjectsOntoTheVerticalPlaneThroughTheContacts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> tilt(-0.3, 0.3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p1(0, 0, 0), p2(15, 12, 3);
    const Eigen::Vector3d n1(tilt(rng), tilt(rng), 1), n2(tilt(rng), tilt(rng), 1);
    const ControlPointResult cp = control_point(p1, n1, p2, n2);
    if (cp.kind != ControlPointCase::Regular) continue;
    const Eigen::Vector3d plane_normal = (p2 - p1).cross(Eigen::Vector3d::UnitZ()).normalized();
    EXPECT_NEAR((cp.point - p1).dot(plane_normal), 0.0, 1e-9);
  }
}

TEST(ControlPoint, VerticalSegmentSkipsTheProjection) {
  const ControlPointResult cp = control_point({0, 0, 0}, {1, 0, 0.2}, {0, 0, 20}, {1, 0, -0.2});
  EXPECT_EQ(cp.kind, ControlPointCase::Regular);
  EXPECT_FALSE(cp.projected);
  EXPECT_TRUE(cp.point.allFinite());
}

TEST(ControlPoint, CoincidentContactsGiveTheContact) {
  const ControlPointResult cp = control_point({1, 2, 3}, {0, 0, 1}, {1, 2, 3}, {0, 1, 1});
  EXPECT_EQ(cp.kind, ControlPointCase::CoincidentContacts);
  EXPECT_EQ(cp.point, Eigen::Vector3d(1, 2, 3));
}

TEST(ControlPoint, OpposingNormalsFallBackToTheMidpoint) {
  const ControlPointResult cp = control_point({0, 0, 0}, {0, 0, 1}, {10, 0, 0}, {0.1, 0, -1});
  EXPECT_EQ(cp.kind, ControlPointCase::OpposingNormals);
  EXPECT_EQ(cp.point, Eigen::Vector3d(5, 0, 0));
}

TEST(ControlPoint, NormalsOfAnyLengthGiveTheSameResult) {
  const ControlPointResult a = control_point({0, 0, 0}, {0.1, 0, 1}, {20, 0, 0}, {-0.2, 0, 1});
  const ControlPointResult b = control_point({0, 0, 0}, {1, 0, 10}, {20, 0, 0}, {-0.02, 0, 0.1});
  EXPECT_LT((a.point - b.point).norm(), 1e-12);
}

TEST(ControlPoint, NonFiniteOrZeroNormalThrows) {
  EXPECT_THROW(control_point({NAN, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}), InputError);
  EXPECT_THROW(control_point({0, 0, 0}, {0, 0, INFINITY}, {1, 0, 0}, {0, 0, 1}), InputError);
  EXPECT_THROW(control_point({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}), InputError);
}

}  // namespace
}  // namespace tactile::geom
