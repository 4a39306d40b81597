#include "tactile/geom/nurbs_curve.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

const double kHalfSqrt2 = std::sqrt(2.0) / 2.0;

// The exact rational quarter of the unit circle in the xy plane, (1,0,0) to (0,1,0).
NurbsCurve quarter_circle() {
  return NurbsCurve(2, {0, 0, 0, 1, 1, 1}, {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {1, kHalfSqrt2, 1});
}

// Degree 3, clamped, interior knots 1 and 2 (U = {0,0,0,0,1,2,3,3,3,3}), six points.
const std::vector<double> kCubicKnots = {0, 0, 0, 0, 1, 2, 3, 3, 3, 3};
const std::vector<Vector3d> kCubicPoints = {{0, 0, 0}, {1, 2, 0},  {3, 3, 1},
                                            {5, 1, 2}, {6, -1, 0}, {8, 0, 1}};
const std::vector<double> kCubicWeights = {1, 2, 1, 3, 1, 1};

void expect_input_error(const std::function<void()>& build, const std::string& fragment) {
  try {
    build();
    ADD_FAILURE() << "no InputError; expected a reason containing '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "NURBS curve");
    EXPECT_NE(e.reason().find(fragment), std::string::npos)
        << "reason '" << e.reason() << "' lacks '" << fragment << "'";
  }
}

TEST(NurbsCurve, QuarterCircleHasRadiusOneEverywhere) {
  const NurbsCurve arc = quarter_circle();
  for (int s = 0; s <= 1000; ++s) {
    const Vector3d c = arc.point(s / 1000.0);
    EXPECT_NEAR(c.norm(), 1.0, 1e-14) << "u = " << s / 1000.0;
    EXPECT_EQ(c.z(), 0.0);
  }
  EXPECT_NEAR((arc.point(0.5) - Vector3d(kHalfSqrt2, kHalfSqrt2, 0)).norm(), 0.0, 1e-15);
}

TEST(NurbsCurve, QuarterCircleFarFromTheOriginKeepsItsRadius) {
  // Evaluation relative to the span's first control point: the error scales with the
  // curve, plus one rounding of the final translation.
  const Vector3d centre(1e3, -2e3, 5e2);
  const NurbsCurve arc(
      2, {0, 0, 0, 1, 1, 1},
      {centre + Vector3d(1, 0, 0), centre + Vector3d(1, 1, 0), centre + Vector3d(0, 1, 0)},
      {1, kHalfSqrt2, 1});
  for (int s = 0; s <= 100; ++s) {
    EXPECT_NEAR((arc.point(s / 100.0) - centre).norm(), 1.0, 1e-12);
    const std::vector<Vector3d> d = arc.derivatives(s / 100.0, 1);
    EXPECT_NEAR((d[0] - centre).dot(d[1]), 0.0, 1e-12);
  }
}

TEST(NurbsCurve, QuarterCircleDerivativesAreTangentAndCurvatureIsOne) {
  // |C| = 1 implies C.C' = 0 and C.C'' = -|C'|^2; curvature |C' x C''| / |C'|^3 = 1.
  const NurbsCurve arc = quarter_circle();
  for (int s = 0; s <= 50; ++s) {
    const std::vector<Vector3d> d = arc.derivatives(s / 50.0, 2);
    ASSERT_EQ(d.size(), 3u);
    EXPECT_NEAR(d[0].dot(d[1]), 0.0, 1e-14);
    EXPECT_NEAR(d[0].dot(d[2]), -d[1].squaredNorm(), 1e-13);
    EXPECT_NEAR(d[1].cross(d[2]).norm() / std::pow(d[1].norm(), 3), 1.0, 1e-13);
  }
}

TEST(NurbsCurve, CubicWithInteriorKnotsReproducesHandComputedPoint) {
  // u = 3/2 lies in span 4 ([U4, U5) = [1, 2)). Cox-de Boor by hand,
  // N_{i,p} = (u-U_i)/(U_{i+p}-U_i) N_{i,p-1} + (U_{i+p+1}-u)/(U_{i+p+1}-U_{i+1}) N_{i+1,p-1}:
  //   p = 1: N31 = (2-1.5)/1 = 1/2,                N41 = (1.5-1)/1 = 1/2
  //   p = 2: N22 = (2-1.5)/(2-0) * 1/2 = 1/8,
  //          N32 = (1.5-0)/(2-0) * 1/2 + (3-1.5)/(3-1) * 1/2 = 3/4,
  //          N42 = (1.5-1)/(3-1) * 1/2 = 1/8
  //   p = 3: N13 = (2-1.5)/(2-0) * 1/8 = 1/32,
  //          N23 = (1.5-0)/(2-0) * 1/8 + (3-1.5)/(3-0) * 3/4 = 15/32,
  //          N33 = (1.5-0)/(3-0) * 3/4 + (3-1.5)/(3-1) * 1/8 = 15/32,
  //          N43 = (1.5-1)/(3-1) * 1/8 = 1/32                       (sum 32/32).
  // Non-rational: C = (P1 + P4)/32 + 15 (P2 + P3)/32 = (127, 61, 45) / 32.
  // Weights (w1..w4) = (2, 1, 3, 1): sum N w = (2 + 15 + 45 + 1)/32 = 63/32,
  //   sum N w P = (2 P1 + 15 P2 + 45 P3 + P4)/32 = (278, 93, 105)/32, C = (278, 93, 105)/63.
  const NurbsCurve polynomial(3, kCubicKnots, kCubicPoints);
  EXPECT_NEAR((polynomial.point(1.5) - Vector3d(127, 61, 45) / 32.0).norm(), 0.0, 1e-14);
  const NurbsCurve rational(3, kCubicKnots, kCubicPoints, kCubicWeights);
  EXPECT_NEAR((rational.point(1.5) - Vector3d(278, 93, 105) / 63.0).norm(), 0.0, 1e-14);
}

TEST(NurbsCurve, EndTangentsFollowTheFirstControlLeg) {
  // Clamped curve: C'(0) = p / (U_{p+1} - U_1) (w1 / w0) (P1 - P0) (Eq. 4.9 at u = 0).
  const NurbsCurve polynomial(3, kCubicKnots, kCubicPoints);
  const NurbsCurve rational(3, kCubicKnots, kCubicPoints, kCubicWeights);
  const Vector3d leg = kCubicPoints[1] - kCubicPoints[0];
  EXPECT_NEAR((polynomial.derivatives(0.0, 1)[1] - 3.0 * leg).norm(), 0.0, 1e-13);
  EXPECT_NEAR((rational.derivatives(0.0, 1)[1] - 6.0 * leg).norm(), 0.0, 1e-13);
  // Clamped ends interpolate the end points.
  EXPECT_EQ(rational.point(0.0), kCubicPoints.front());
  EXPECT_NEAR((rational.point(3.0) - kCubicPoints.back()).norm(), 0.0, 1e-15);
}

TEST(NurbsCurve, RationalDerivativesMatchCentralDifferences) {
  const NurbsCurve curve(3, kCubicKnots, kCubicPoints, kCubicWeights);
  constexpr double kStep = 1e-5;
  for (double u : {0.3, 0.77, 1.5, 2.2, 2.9}) {
    const std::vector<Vector3d> d = curve.derivatives(u, 3);
    const std::vector<Vector3d> plus = curve.derivatives(u + kStep, 2);
    const std::vector<Vector3d> minus = curve.derivatives(u - kStep, 2);
    EXPECT_NEAR((d[0] - curve.point(u)).norm(), 0.0, 1e-14);
    for (int k = 1; k <= 3; ++k) {
      const Vector3d numeric = (plus[k - 1] - minus[k - 1]) / (2 * kStep);
      EXPECT_NEAR((d[k] - numeric).norm(), 0.0, 1e-6 * (1.0 + d[k].norm()))
          << "u = " << u << ", k = " << k;
    }
  }
}

TEST(NurbsCurve, PolynomialDerivativesAboveDegreeVanish) {
  const NurbsCurve curve(3, kCubicKnots, kCubicPoints);
  const std::vector<Vector3d> d = curve.derivatives(1.3, 5);
  ASSERT_EQ(d.size(), 6u);
  // All weights 1: the quotient rule still runs, so "zero" is zero up to rounding of the
  // weight derivatives (which sum to 0 only up to rounding).
  EXPECT_GT(d[3].norm(), 1.0);
  EXPECT_NEAR(d[4].norm(), 0.0, 1e-12 * d[3].norm());
  EXPECT_NEAR(d[5].norm(), 0.0, 1e-12 * d[3].norm());
}

TEST(NurbsCurve, ParametersOutsideTheRangeAreClampedAndNanGivesNan) {
  const NurbsCurve curve(3, kCubicKnots, kCubicPoints, kCubicWeights);
  EXPECT_EQ(curve.u_min(), 0.0);
  EXPECT_EQ(curve.u_max(), 3.0);
  EXPECT_EQ(curve.point(-1.0), curve.point(0.0));
  EXPECT_EQ(curve.point(4.0), curve.point(3.0));
  EXPECT_EQ(curve.derivatives(7.0, 2)[1], curve.derivatives(3.0, 2)[1]);
  EXPECT_TRUE(curve.point(NAN).array().isNaN().all());
}

TEST(NurbsCurve, EmptyWeightsMeanAllOne) {
  const NurbsCurve curve(3, kCubicKnots, kCubicPoints);
  EXPECT_EQ(curve.weights(), std::vector<double>(kCubicPoints.size(), 1.0));
  EXPECT_EQ(curve.degree(), 3);
  EXPECT_EQ(curve.knots(), kCubicKnots);
  EXPECT_EQ(curve.points(), kCubicPoints);
}

TEST(NurbsCurve, HighDegreeUsesHeapFallbackAndStaysConsistent) {
  // Degree 9 > the inline limit: a Bezier curve whose points lie on a line at equal
  // spacing is the line itself, traversed linearly (linear precision).
  std::vector<Vector3d> points;
  for (int i = 0; i <= 9; ++i) points.emplace_back(i, 2.0 * i, -i);
  std::vector<double> knots(10, 0.0);
  knots.resize(20, 1.0);
  const NurbsCurve line(9, knots, points);
  for (double u : {0.0, 0.25, 0.6, 1.0}) {
    EXPECT_NEAR((line.point(u) - 9.0 * u * Vector3d(1, 2, -1)).norm(), 0.0, 1e-13);
    EXPECT_NEAR((line.derivatives(u, 1)[1] - 9.0 * Vector3d(1, 2, -1)).norm(), 0.0, 1e-11);
  }
}

TEST(NurbsCurve, InvalidInputThrowsInputErrorWithReason) {
  const auto& U = kCubicKnots;
  const auto& P = kCubicPoints;
  expect_input_error([&] { NurbsCurve(0, {0, 1, 2, 3, 4, 5, 6}, P); }, "degree is 0");
  expect_input_error(
      [&] {
        NurbsCurve(3, {0, 0, 0, 0, 1, 1, 1}, {P[0], P[1], P[2]});
      },
      "needs at least 4 control points, got 3");
  expect_input_error([&] { NurbsCurve(3, {0, 0, 0, 0, 1, 2, 3, 3, 3}, P); }, "expected 10 knots");
  expect_input_error(
      [&] {
        NurbsCurve(3, {0, 0, 0, 0, 2, 1, 3, 3, 3, 3}, P);
      },
      "knots decrease at index 5");
  expect_input_error([&] { NurbsCurve(3, {0, 0, 0, 0, NAN, 2, 3, 3, 3, 3}, P); }, "knot 4 is nan");
  expect_input_error(
      [&] {
        NurbsCurve(3, {0, 0, 0, 0, 1, 2, 3, 3, 3, INFINITY}, P);
      },
      "knot 9 is inf");
  expect_input_error([&] { NurbsCurve(1, {0, 1, 1, 1}, {P[0], P[1]}); }, "empty parameter range");
  expect_input_error([&] { NurbsCurve(3, std::vector<double>(10, 2.0), P); },
                     "empty parameter range");
  expect_input_error([&] { NurbsCurve(3, U, P, {1, 1, 1}); }, "expected 6 weights");
  expect_input_error(
      [&] {
        NurbsCurve(3, U, P, {1, 1, 0, 1, 1, 1});
      },
      "weight 2 is 0, must be finite and > 0");
  expect_input_error([&] { NurbsCurve(3, U, P, {1, 1, 1, -0.5, 1, 1}); }, "weight 3 is -0.5");
  expect_input_error([&] { NurbsCurve(3, U, P, {1, 1, 1, 1, NAN, 1}); }, "weight 4 is nan");
  expect_input_error([&] { NurbsCurve(3, U, P, {INFINITY, 1, 1, 1, 1, 1}); }, "weight 0 is inf");
  std::vector<Vector3d> bad = P;
  bad[5].y() = NAN;
  expect_input_error([&] { NurbsCurve(3, U, bad); }, "control point 5 is not finite");
  bad[5].y() = -INFINITY;
  expect_input_error([&] { NurbsCurve(3, U, bad); }, "control point 5 is not finite");
}

TEST(NurbsCurve, NegativeDerivativeOrderThrows) {
  EXPECT_THROW(quarter_circle().derivatives(0.5, -1), Error);
}

}  // namespace
}  // namespace tactile::geom
