#include "tactile/geom/quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kTol = 1e-14;

TEST(Quaternion, AxisAngleMatchesEq41ByHand) {
  // 90 degrees about z: (cos 45, 0, 0, sin 45).
  const Eigen::Quaterniond q = quaternion_from_axis_angle({0, 0, 2}, M_PI / 2);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), kTol);
  EXPECT_NEAR(q.z(), std::sqrt(0.5), kTol);
  EXPECT_NEAR(q.x(), 0.0, kTol);
  EXPECT_TRUE(rotate(q, {1, 0, 0}).isApprox(Eigen::Vector3d(0, 1, 0), kTol));
}

TEST(Quaternion, RotationBetweenTakesFromOntoTo) {
  std::mt19937 rng(42);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d b(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Quaterniond q = rotation_between(a, b);
    EXPECT_NEAR(q.norm(), 1.0, kTol);
    EXPECT_LT((rotate(q, a.normalized()) - b.normalized()).norm(), 1e-13);
    // Shortest rotation: its axis is perpendicular to both.
    EXPECT_NEAR(q.vec().dot(a), 0.0, 1e-12);
  }
}

TEST(Quaternion, RotationBetweenAntiparallelIsAHalfTurnAboutAPerpendicularAxis) {
  for (const Eigen::Vector3d& a :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.4, 0.5)}) {
    const Eigen::Quaterniond q = rotation_between(a, -a);
    EXPECT_NEAR(q.w(), 0.0, kTol);
    EXPECT_NEAR(q.vec().dot(a), 0.0, kTol);
    EXPECT_LT((rotate(q, a.normalized()) + a.normalized()).norm(), 1e-14);
  }
}

TEST(Quaternion, RotationBetweenParallelIsIdentity) {
  const Eigen::Quaterniond q = rotation_between({1, 2, 3}, {2, 4, 6});
  EXPECT_NEAR(q.w(), 1.0, kTol);
  EXPECT_NEAR(q.vec().norm(), 0.0, kTol);
}

TEST(Quaternion, AccelerometerQuaternionOfLevelSensorIsIdentity) {
  const Eigen::Quaterniond q = accelerometer_quaternion({0, 0, 9.81});
  EXPECT_NEAR(q.w(), 1.0, kTol);
}

TEST(Quaternion, AccelerometerQuaternionByHand) {
  // Sensor tilted so that gravity reads along +y: rotation of -90 degrees about x takes
  // [0,0,1] to [0,1,0]; half-way quaternion [g x a, 1 + g.a] = [(-1,0,0), 1] / sqrt 2.
  const Eigen::Quaterniond q = accelerometer_quaternion({0, 9.81, 0});
  EXPECT_NEAR(q.w(), std::sqrt(0.5), kTol);
  EXPECT_NEAR(q.x(), -std::sqrt(0.5), kTol);
}

TEST(Quaternion, YawCompositionEq46RotatesAboutBaseZAfterTilt) {
  const double yaw = 0.7;
  const Eigen::Quaterniond tilt = accelerometer_quaternion({0.2, -0.1, 1.0});
  const Eigen::Quaterniond q = compose_with_yaw(yaw, tilt);
  const Eigen::Vector3d v(0.3, 0.5, -0.2);
  const Eigen::Vector3d expected = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * (tilt * v);
  EXPECT_LT((rotate(q, v) - expected).norm(), 1e-14);
  const Eigen::Quaterniond y = yaw_quaternion(yaw);
  EXPECT_NEAR(y.z(), std::sin(yaw / 2), kTol);
  EXPECT_NEAR(y.w(), std::cos(yaw / 2), kTol);
}

TEST(Quaternion, InverseUndoesRotation) {
  const Eigen::Quaterniond q = quaternion_from_axis_angle({1, -2, 0.5}, 2.1);
  const Eigen::Vector3d v(4, 5, 6);
  EXPECT_LT((rotate(q.conjugate(), rotate(q, v)) - v).norm(), 1e-13);
}

TEST(Quaternion, ZeroOrNonFiniteInputThrows) {
  EXPECT_THROW(quaternion_from_axis_angle({0, 0, 0}, 1.0), InputError);
  EXPECT_THROW(quaternion_from_axis_angle({1, 0, 0}, NAN), InputError);
  EXPECT_THROW(rotation_between({0, 0, 0}, {1, 0, 0}), InputError);
  EXPECT_THROW(accelerometer_quaternion({NAN, 0, 1}), InputError);
}

}  // namespace
}  // namespace tactile::geom
