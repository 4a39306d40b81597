#include "tactile/geom/nurbs_surface.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

const double kHalfSqrt2 = std::sqrt(2.0) / 2.0;

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// Exact quarter cylinder of radius 10 mm about the y axis, 20 mm long: u runs along the
// arc from (10, y, 0) to (0, y, 10), v along the axis (the data of
// shared/oracles/nurbs/cyl_patch.txt).
NurbsSurface quarter_cylinder() {
  std::vector<Vector3d> points;
  std::vector<double> weights;
  const Vector3d arc[3] = {{10, 0, 0}, {10, 0, 10}, {0, 0, 10}};
  const double arc_weights[3] = {1, kHalfSqrt2, 1};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      points.push_back(arc[i] + Vector3d(0, 10.0 * j, 0));
      weights.push_back(arc_weights[i]);
    }
  }
  return NurbsSurface::bezier(2, 2, points, weights);
}

// Degree 3 x 2, non-uniform knots in both directions (a double knot in v), 6 x 5 wavy
// control points and random weights in [0.5, 2].
NurbsSurface rational_non_uniform_surface() {
  std::mt19937 rng(2024);
  const std::vector<double> knots_u = {0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1};
  const std::vector<double> knots_v = {0, 0, 0, 0.4, 0.4, 1, 1, 1};
  std::vector<Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 5; ++j) {
      points.emplace_back(10.0 * i + uniform(rng, -2, 2), 8.0 * j + uniform(rng, -2, 2),
                          uniform(rng, -5, 5));
      weights.push_back(uniform(rng, 0.5, 2.0));
    }
  }
  return NurbsSurface(3, 2, knots_u, knots_v, 6, 5, points, weights);
}

void expect_input_error(const std::function<void()>& build, const std::string& fragment) {
  try {
    build();
    ADD_FAILURE() << "no InputError; expected a reason containing '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "NURBS surface");
    EXPECT_NE(e.reason().find(fragment), std::string::npos)
        << "reason '" << e.reason() << "' lacks '" << fragment << "'";
  }
}

TEST(NurbsSurface, QuarterCylinderIsAtRadiusTenWithRadialNormals) {
  const NurbsSurface cylinder = quarter_cylinder();
  for (int a = 0; a <= 40; ++a) {
    for (int b = 0; b <= 40; ++b) {
      const double u = a / 40.0;
      const double v = b / 40.0;
      const Vector3d s = cylinder.point(u, v);
      const Vector3d radial(s.x(), 0.0, s.z());
      EXPECT_NEAR(radial.norm(), 10.0, 1e-12) << u << ", " << v;
      EXPECT_NEAR(s.y(), 20.0 * v, 1e-12);
      // Su points along the arc (towards +z at u = 0), Sv along +y: Su x Sv points at the
      // axis.
      const Vector3d n = cylinder.normal(u, v);
      EXPECT_NEAR((n + radial / 10.0).norm(), 0.0, 1e-12) << u << ", " << v;
    }
  }
}

TEST(NurbsSurface, BezierHelperBuildsClampedKnotsAndUMajorStorage) {
  // 2 x 3 points of a degree 1 x 2 patch: P(i, j) = points[i * 3 + j].
  std::vector<Vector3d> points;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) points.emplace_back(10.0 * i, 5.0 * j, i * j);
  }
  const NurbsSurface patch = NurbsSurface::bezier(1, 2, points);
  EXPECT_EQ(patch.knots_u(), (std::vector<double>{0, 0, 1, 1}));
  EXPECT_EQ(patch.knots_v(), (std::vector<double>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(patch.count_u(), 2);
  EXPECT_EQ(patch.count_v(), 3);
  EXPECT_EQ(patch.point_at(1, 2), points[5]);
  EXPECT_EQ(patch.weight_at(1, 2), 1.0);
  EXPECT_EQ(patch.point(0, 1), points[2]);  // (u_min, v_max) is P(0, count_v - 1)
  EXPECT_EQ(patch.point(1, 0), points[3]);  // (u_max, v_min) is P(count_u - 1, 0)
  EXPECT_EQ(patch.point(1, 1), points[5]);
}

TEST(NurbsSurface, FirstDerivativesMatchCentralDifferences) {
  const NurbsSurface surface = rational_non_uniform_surface();
  constexpr double kStep = 1e-6;
  for (double u : {0.05, 0.31, 0.5, 0.93}) {
    for (double v : {0.1, 0.39, 0.41, 0.8}) {
      const SurfaceDerivatives d = surface.derivatives(u, v);
      EXPECT_NEAR((d.S - surface.point(u, v)).norm(), 0.0, 1e-12);
      const Vector3d su = (surface.point(u + kStep, v) - surface.point(u - kStep, v)) / (2 * kStep);
      const Vector3d sv = (surface.point(u, v + kStep) - surface.point(u, v - kStep)) / (2 * kStep);
      EXPECT_NEAR((d.Su - su).norm(), 0.0, 1e-6 * (1 + d.Su.norm())) << u << ", " << v;
      EXPECT_NEAR((d.Sv - sv).norm(), 0.0, 1e-6 * (1 + d.Sv.norm())) << u << ", " << v;
    }
  }
}

TEST(NurbsSurface, MixedPartialsUpToThirdOrderMatchCentralDifferences) {
  const NurbsSurface surface = rational_non_uniform_surface();
  constexpr double kStep = 1e-5;
  for (double u : {0.05, 0.31, 0.5, 0.93}) {
    for (double v : {0.1, 0.39, 0.41, 0.8}) {
      const auto d = surface.derivatives(u, v, 3);
      ASSERT_EQ(d.size(), 4u);
      for (int k = 0; k <= 3; ++k) ASSERT_EQ(d[k].size(), static_cast<std::size_t>(4 - k));
      const auto du_plus = surface.derivatives(u + kStep, v, 2);
      const auto du_minus = surface.derivatives(u - kStep, v, 2);
      const auto dv_plus = surface.derivatives(u, v + kStep, 2);
      const auto dv_minus = surface.derivatives(u, v - kStep, 2);
      // The first-order path and the general path agree.
      const SurfaceDerivatives first = surface.derivatives(u, v);
      EXPECT_NEAR((d[0][0] - first.S).norm(), 0.0, 1e-12);
      EXPECT_NEAR((d[1][0] - first.Su).norm(), 0.0, 1e-10);
      EXPECT_NEAR((d[0][1] - first.Sv).norm(), 0.0, 1e-10);
      // S_kl = d/du S_{k-1,l} for k >= 1, and = d/dv S_{k,l-1} for l >= 1.
      for (int k = 0; k <= 3; ++k) {
        for (int l = 0; l <= 3 - k; ++l) {
          if (k + l == 0) continue;
          const double tolerance = 1e-6 * (1 + d[k][l].norm());
          if (k >= 1) {
            const Vector3d numeric = (du_plus[k - 1][l] - du_minus[k - 1][l]) / (2 * kStep);
            EXPECT_NEAR((d[k][l] - numeric).norm(), 0.0, tolerance)
                << "S_" << k << l << " by u at " << u << ", " << v;
          }
          if (l >= 1) {
            const Vector3d numeric = (dv_plus[k][l - 1] - dv_minus[k][l - 1]) / (2 * kStep);
            EXPECT_NEAR((d[k][l] - numeric).norm(), 0.0, tolerance)
                << "S_" << k << l << " by v at " << u << ", " << v;
          }
        }
      }
    }
  }
}

TEST(NurbsSurface, HigherOrderRequestKeepsLowerPartials) {
  // d = 5 goes past the inline scratch table; its lower partials equal those of d = 2.
  const NurbsSurface surface = rational_non_uniform_surface();
  const auto low = surface.derivatives(0.42, 0.77, 2);
  const auto high = surface.derivatives(0.42, 0.77, 5);
  ASSERT_EQ(high.size(), 6u);
  for (int k = 0; k <= 2; ++k) {
    for (int l = 0; l <= 2 - k; ++l) {
      EXPECT_NEAR((low[k][l] - high[k][l]).norm(), 0.0, 1e-9 * (1 + low[k][l].norm()));
    }
  }
}

TEST(NurbsSurface, BilinearPatchHasConstantTwistAndNoPureSecondPartials) {
  const std::vector<Vector3d> points = {{0, 0, 0}, {0, 10, 1}, {10, 0, 2}, {10, 10, 7}};
  const NurbsSurface patch = NurbsSurface::bezier(1, 1, points);
  const Vector3d twist = points[0] - points[1] - points[2] + points[3];
  for (double u : {0.0, 0.3, 1.0}) {
    const auto d = patch.derivatives(u, 0.6, 3);
    EXPECT_EQ(d[2][0], Vector3d::Zero());
    EXPECT_EQ(d[0][2], Vector3d::Zero());
    EXPECT_NEAR((d[1][1] - twist).norm(), 0.0, 1e-13);
    EXPECT_EQ(d[2][1], Vector3d::Zero());
    EXPECT_EQ(d[3][0], Vector3d::Zero());
  }
}

TEST(NurbsSurface, PlaneNormalIsSuCrossSv) {
  const NurbsSurface plane =
      NurbsSurface::bezier(1, 1, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(plane.normal(0.3, 0.8), Vector3d(0, 0, 1));
  const NurbsSurface flipped =
      NurbsSurface::bezier(1, 1, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  EXPECT_EQ(flipped.normal(0.3, 0.8), Vector3d(0, 0, -1));
}

TEST(NurbsSurface, DegenerateNormalIsZeroAtACollapsedEdgeEvenFarFromTheOrigin) {
  // The whole u = 0 row is one point, so Sv = 0 there. Evaluated with world coordinates,
  // rounding noise of order eps |P| in Sv gave random normals 1 m away from the origin.
  for (const Vector3d& offset :
       {Vector3d(0, 0, 0), Vector3d(1e3, -7e2, 3e2), Vector3d(0, 0, 1e5)}) {
    std::vector<Vector3d> points;
    std::vector<double> weights;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        points.push_back(offset +
                         (i == 0 ? Vector3d(3, 4, 5) : Vector3d(10.0 * i, 10.0 * j, i * j)));
        weights.push_back(1.0 + 0.3 * j - 0.1 * i + 0.07 * i * j);
      }
    }
    const NurbsSurface pole = NurbsSurface::bezier(2, 2, points, weights);
    for (int b = 0; b <= 20; ++b) {
      EXPECT_EQ(pole.normal(0.0, b / 20.0), Vector3d::Zero())
          << offset.transpose() << ", v " << b / 20.0;
    }
    EXPECT_NEAR(pole.normal(0.5, 0.37).norm(), 1.0, 1e-15);
  }
}

TEST(NurbsSurface, DegenerateNormalIsZeroWhereSuIsParallelToSv) {
  // Collinear control points.
  const NurbsSurface line =
      NurbsSurface::bezier(1, 1, {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {3, 0, 0}});
  EXPECT_EQ(line.normal(0.5, 0.5), Vector3d::Zero());
}

TEST(NurbsSurface, ParametersOutsideTheRangeAreClamped) {
  const NurbsSurface surface = rational_non_uniform_surface();
  EXPECT_EQ(surface.point(-1.0, 2.0), surface.point(0.0, 1.0));
  EXPECT_EQ(surface.point(1.5, -0.2), surface.point(1.0, 0.0));
  EXPECT_EQ(surface.derivatives(1.5, 0.5).Su, surface.derivatives(1.0, 0.5).Su);
  EXPECT_EQ(surface.derivatives(0.5, -3.0, 2)[0][2], surface.derivatives(0.5, 0.0, 2)[0][2]);
  EXPECT_EQ(surface.normal(2.0, 2.0), surface.normal(1.0, 1.0));
  EXPECT_TRUE(surface.point(NAN, 0.5).array().isNaN().all());
}

TEST(NurbsSurface, HighDegreeUsesHeapFallbackAndStaysConsistent) {
  // Degree 8 x 1 > the inline limit: equally spaced collinear rows give a bilinear map.
  std::vector<Vector3d> points;
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 1; ++j) points.emplace_back(i, 3.0 * j, 0.5 * i * j);
  }
  const NurbsSurface patch = NurbsSurface::bezier(8, 1, points);
  const double u = 0.35;
  const double v = 0.6;
  const Vector3d expected(8 * u, 3 * v, 0.5 * 8 * u * v);
  EXPECT_NEAR((patch.point(u, v) - expected).norm(), 0.0, 1e-13);
  const auto d = patch.derivatives(u, v, 2);
  EXPECT_NEAR((d[1][0] - Vector3d(8, 0, 4 * v)).norm(), 0.0, 1e-11);
  EXPECT_NEAR((d[1][1] - Vector3d(0, 0, 4)).norm(), 0.0, 1e-11);
  EXPECT_NEAR((patch.derivatives(u, v).Sv - Vector3d(0, 3, 4 * u)).norm(), 0.0, 1e-12);
}

TEST(NurbsSurface, InvalidInputThrowsInputErrorWithReason) {
  const std::vector<double> k2 = {0, 0, 0, 1, 1, 1};
  const std::vector<double> k3 = {0, 0, 0, 0.5, 1, 1, 1};  // degree 2, 4 points
  std::vector<Vector3d> grid;                              // 3 x 4
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) grid.emplace_back(i, j, 0);
  }
  expect_input_error([&] { NurbsSurface(0, 2, {0, 0, 1, 1}, k3, 3, 4, grid); }, "u degree is 0");
  expect_input_error([&] { NurbsSurface(2, -1, k2, k3, 3, 4, grid); }, "v degree is -1");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, k2, {0, 0, 0, 1, 1}, 3, 2, grid);
      },
      "v degree 2 needs at least 3 control points, got 2");
  expect_input_error([&] { NurbsSurface(2, 2, k2, k2, 3, 4, grid); }, "expected 7 v knots");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, {0, 0, 0, 1, 1, 0.5}, k3, 3, 4, grid);
      },
      "u knots decrease at index 5");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, k2, {0, 0, 0, NAN, 1, 1, 1}, 3, 4, grid);
      },
      "v knot 3 is nan");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, k2, {1, 1, 1, 1, 1, 1, 1}, 3, 4, grid);
      },
      "empty v parameter range");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, k2, k3, 3, 4, {grid.begin(), grid.end() - 1});
      },
      "expected 12 control points (3 x 4, u-major), got 11");
  expect_input_error(
      [&] {
        NurbsSurface(2, 2, k2, k3, 3, 4, grid, {1, 1});
      },
      "expected 12 weights");
  std::vector<double> weights(12, 1.0);
  weights[6] = 0.0;
  expect_input_error([&] { NurbsSurface(2, 2, k2, k3, 3, 4, grid, weights); },
                     "weight 6 (i = 1, j = 2) is 0, must be finite and > 0");
  weights[6] = NAN;
  expect_input_error([&] { NurbsSurface(2, 2, k2, k3, 3, 4, grid, weights); }, "is nan");
  weights[6] = -2.0;
  expect_input_error([&] { NurbsSurface(2, 2, k2, k3, 3, 4, grid, weights); }, "is -2");
  std::vector<Vector3d> bad = grid;
  bad[4].x() = INFINITY;
  expect_input_error([&] { NurbsSurface(2, 2, k2, k3, 3, 4, bad); },
                     "control point 4 (i = 1, j = 0) is not finite");
  expect_input_error([&] { NurbsSurface::bezier(2, 2, grid); }, "expected 9 control points");
  expect_input_error([&] { NurbsSurface::bezier(0, 2, grid); }, "u degree is 0");
}

TEST(NurbsSurface, NegativeDerivativeOrderThrows) {
  EXPECT_THROW(quarter_cylinder().derivatives(0.5, 0.5, -1), Error);
}

}  // namespace
}  // namespace tactile::geom
