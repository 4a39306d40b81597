// NurbsCurve / NurbsSurface against SINTEF SISL, an independent NURBS implementation
// (static libsisl.a, AGPL, linked into this test executable only). Without SISL the
// suite skips with a message.
#include <gtest/gtest.h>

#ifndef TACTILE_HAVE_SISL

TEST(NurbsVsSisl, SislNotInstalled) {
  GTEST_SKIP() << "SISL (libsisl-dev) not installed: NURBS oracle test skipped";
}

#else

#include <sisl.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tactile/geom/nurbs_curve.hpp"
#include "tactile/geom/nurbs_surface.hpp"

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

// Agreement required with SISL: absolute for magnitudes up to 1, relative above (the
// derivatives of a 20 mm patch reach thousands of mm per unit parameter squared).
constexpr double kTolerance = 1e-9;

const std::string kOracleDir = std::string(TACTILE_SHARED_DIR) + "/oracles/nurbs/";

// The recorded oracle files live in ../shared beside the checkout, which users of the
// project do not have: the tests that read them skip with a message instead.
bool oracle_file_present(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }
constexpr const char* kNoOracle = "oracle file absent (../shared is not beside the checkout): ";

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

double deviation(const Vector3d& ours, const Vector3d& reference) {
  return (ours - reference).norm() / std::max(1.0, reference.norm());
}

// Largest deviation seen per kind of quantity, printed for doc/nurbs.md.
struct Deviations {
  double position = 0.0;
  double first = 0.0;   // Su, Sv (curve: C')
  double higher = 0.0;  // second and third order partials
  double normal = 0.0;  // unit normals
  int samples = 0;

  void print(const std::string& name, bool has_normal = true) const {
    std::cout << "[ SISL     ] " << name << ": " << samples << " samples, max relative deviation "
              << "S " << position << ", first " << first << ", higher " << higher;
    if (has_normal) std::cout << ", normal " << normal;
    std::cout << "\n";
  }
};

struct SislSurfDeleter {
  void operator()(SISLSurf* s) const { freeSurf(s); }
};
struct SislCurveDeleter {
  void operator()(SISLCurve* c) const { freeCurve(c); }
};

// SISL's rational surface (kind 2): order = degree + 1, the full knot vectors, and
// homogeneous coefficients (w x, w y, w z, w) with the u index running fastest, i.e. the
// transpose of our u-major storage.
std::unique_ptr<SISLSurf, SislSurfDeleter> to_sisl(const NurbsSurface& s) {
  std::vector<double> knots_u = s.knots_u();
  std::vector<double> knots_v = s.knots_v();
  std::vector<double> coef;
  for (int j = 0; j < s.count_v(); ++j) {
    for (int i = 0; i < s.count_u(); ++i) {
      const double w = s.weight_at(i, j);
      const Vector3d& p = s.point_at(i, j);
      coef.insert(coef.end(), {w * p.x(), w * p.y(), w * p.z(), w});
    }
  }
  // copy = 1: SISL copies the arrays, so the local vectors may go.
  SISLSurf* surf = newSurf(s.count_u(), s.count_v(), s.degree_u() + 1, s.degree_v() + 1,
                           knots_u.data(), knots_v.data(), coef.data(), 2, 3, 1);
  if (surf == nullptr) throw std::runtime_error("SISL newSurf failed");
  return std::unique_ptr<SISLSurf, SislSurfDeleter>(surf);
}

std::unique_ptr<SISLCurve, SislCurveDeleter> to_sisl(const NurbsCurve& c) {
  std::vector<double> knots = c.knots();
  std::vector<double> coef;
  for (std::size_t i = 0; i < c.points().size(); ++i) {
    const double w = c.weights()[i];
    const Vector3d& p = c.points()[i];
    coef.insert(coef.end(), {w * p.x(), w * p.y(), w * p.z(), w});
  }
  SISLCurve* curve = newCurve(static_cast<int>(c.points().size()), c.degree() + 1, knots.data(),
                              coef.data(), 2, 3, 1);
  if (curve == nullptr) throw std::runtime_error("SISL newCurve failed");
  return std::unique_ptr<SISLCurve, SislCurveDeleter>(curve);
}

// Parameters in [lo, hi]: `count` evenly spaced (both ends included), the given knots
// (both libraries evaluate from the right at an interior knot, so they must agree there
// too) and a few seeded random values.
std::vector<double> parameter_grid(double lo, double hi, int count,
                                   const std::vector<double>& knots, std::mt19937& rng) {
  std::vector<double> t;
  for (int a = 0; a < count; ++a) t.push_back(lo + (hi - lo) * a / (count - 1));
  for (double k : knots) {
    if (k > lo && k < hi) t.push_back(k);
  }
  for (int a = 0; a < 4; ++a) t.push_back(uniform(rng, lo, hi));
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

// Evaluates with s1421 at every (u, v) of the grid and compares every partial up to total
// order `order` and the normal with NurbsSurface.
Deviations compare_surface_with_sisl(const NurbsSurface& surface, int order) {
  const auto sisl = to_sisl(surface);
  std::mt19937 rng(99);
  const auto us = parameter_grid(surface.u_min(), surface.u_max(), 9, surface.knots_u(), rng);
  const auto vs = parameter_grid(surface.v_min(), surface.v_max(), 9, surface.knots_v(), rng);
  Deviations dev;
  int left_u = 0;
  int left_v = 0;
  std::vector<double> eder(3 * (order + 1) * (order + 2) / 2);
  for (double u : us) {
    for (double v : vs) {
      double par[2] = {u, v};
      double enorm[3];
      int stat = 0;
      s1421(sisl.get(), order, par, &left_u, &left_v, eder.data(), enorm, &stat);
      EXPECT_GE(stat, 0) << "s1421 failed at " << u << ", " << v;
      const auto ours = surface.derivatives(u, v, order);
      // SISL's sequence: S, then per total order t the partials (t,0), (t-1,1) .. (0,t).
      int slot = 0;
      for (int t = 0; t <= order; ++t) {
        for (int l = 0; l <= t; ++l, ++slot) {
          const int k = t - l;
          const Vector3d reference(&eder[3 * slot]);
          const double e = deviation(ours[k][l], reference);
          EXPECT_LE(e, kTolerance) << "S_" << k << l << " at (" << u << ", " << v << ")";
          double& slot_max = t == 0 ? dev.position : (t == 1 ? dev.first : dev.higher);
          slot_max = std::max(slot_max, e);
        }
      }
      // s1421 returns the un-normalised Su x Sv.
      const SurfaceDerivatives first = surface.derivatives(u, v);
      const Vector3d sisl_cross(enorm);
      EXPECT_LE(deviation(first.Su.cross(first.Sv), sisl_cross), kTolerance);
      const double e = (surface.normal(u, v) - sisl_cross.normalized()).norm();
      EXPECT_LE(e, kTolerance) << "normal at (" << u << ", " << v << ")";
      dev.normal = std::max(dev.normal, e);
      ++dev.samples;
    }
  }
  return dev;
}

// The built-in example of shared/oracles/nurbs/sisl_oracle.c: a rational biquadratic
// 20 mm cell, weights off 1 on purpose.
NurbsSurface example_3x3_patch() {
  const double P[3][3][4] = {
      {{0.0, 0.0, 0.0, 1.0}, {0.0, 10.0, 3.0, 0.9}, {0.0, 20.0, 1.0, 1.0}},
      {{10.0, 0.0, 2.5, 1.2}, {10.0, 10.0, 3.625, 1.5}, {10.0, 20.0, 4.0, 0.8}},
      {{20.0, 0.0, 2.0, 1.0}, {20.0, 10.0, 5.0, 1.1}, {20.0, 20.0, 4.0, 1.0}},
  };
  std::vector<Vector3d> points;
  std::vector<double> weights;
  for (const auto& row : P) {
    for (const auto& cp : row) {
      points.emplace_back(cp[0], cp[1], cp[2]);
      weights.push_back(cp[3]);
    }
  }
  return NurbsSurface::bezier(2, 2, points, weights);
}

// shared/oracles/nurbs/cyl_patch.txt: 9 lines "x y z w", line k = 3 i + j (u-major).
NurbsSurface read_patch(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read oracle file " + path);
  std::vector<Vector3d> points;
  std::vector<double> weights;
  double x, y, z, w;
  while (in >> x >> y >> z >> w) {
    points.emplace_back(x, y, z);
    weights.push_back(w);
  }
  if (points.size() != 9) throw std::runtime_error(path + ": expected 9 lines 'x y z w'");
  return NurbsSurface::bezier(2, 2, points, weights);
}

// A surface of the given degrees and knots with a wavy seeded control net and seeded
// weights in [0.3, 3].
NurbsSurface random_surface(int degree_u, int degree_v, std::vector<double> knots_u,
                            std::vector<double> knots_v, unsigned seed) {
  std::mt19937 rng(seed);
  const int count_u = static_cast<int>(knots_u.size()) - degree_u - 1;
  const int count_v = static_cast<int>(knots_v.size()) - degree_v - 1;
  std::vector<Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < count_u; ++i) {
    for (int j = 0; j < count_v; ++j) {
      points.emplace_back(7.0 * i + uniform(rng, -2, 2), 6.0 * j + uniform(rng, -2, 2),
                          4.0 * std::sin(i + 0.7 * j) + uniform(rng, -1, 1));
      weights.push_back(uniform(rng, 0.3, 3.0));
    }
  }
  return NurbsSurface(degree_u, degree_v, std::move(knots_u), std::move(knots_v), count_u, count_v,
                      points, weights);
}

TEST(NurbsVsSisl, Example3x3PatchMatchesSisl) {
  const Deviations dev = compare_surface_with_sisl(example_3x3_patch(), 2);
  dev.print("example 3x3 patch");
}

TEST(NurbsVsSisl, Example3x3PatchMatchesRecordedOracleOutput) {
  // example_out_3x3.txt: "u v x y z nx ny nz |SuxSv|", printed with 10 decimals (6 for the
  // length): agreement to half a unit in the last printed place.
  const std::string path = kOracleDir + "example_out_3x3.txt";
  if (!oracle_file_present(path)) GTEST_SKIP() << kNoOracle << path;
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot read oracle file " << path;
  const NurbsSurface patch = example_3x3_patch();
  int rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("self-check", 0) == 0) continue;
    std::istringstream fields(line);
    double u, v, length;
    Vector3d s, n;
    ASSERT_TRUE(fields >> u >> v >> s.x() >> s.y() >> s.z() >> n.x() >> n.y() >> n.z() >> length)
        << line;
    const SurfaceDerivatives d = patch.derivatives(u, v);
    EXPECT_LE((patch.point(u, v) - s).cwiseAbs().maxCoeff(), 0.5e-10 + 1e-13) << line;
    EXPECT_LE((patch.normal(u, v) - n).cwiseAbs().maxCoeff(), 0.5e-10 + 1e-13) << line;
    EXPECT_NEAR(d.Su.cross(d.Sv).norm(), length, 0.5e-6 + 1e-12) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 9);  // the 3 x 3 grid u, v in {0, 0.5, 1}
}

TEST(NurbsVsSisl, QuarterCylinderMatchesSisl) {
  const std::string path = kOracleDir + "cyl_patch.txt";
  if (!oracle_file_present(path)) GTEST_SKIP() << kNoOracle << path;
  const NurbsSurface cylinder = read_patch(path);
  const Deviations dev = compare_surface_with_sisl(cylinder, 2);
  dev.print("quarter cylinder");
  // And the oracle data is the exact cylinder: radius 10 about the y axis.
  for (double u : {0.0, 0.3, 0.5, 1.0}) {
    const Vector3d s = cylinder.point(u, 0.4);
    EXPECT_NEAR(std::hypot(s.x(), s.z()), 10.0, 1e-12);
  }
}

TEST(NurbsVsSisl, BicubicNonUniformRationalSurfaceMatchesSisl) {
  // 5 x 6 control points; v runs over [2, 7] to exercise a range other than [0, 1].
  const NurbsSurface surface =
      random_surface(3, 3, {0, 0, 0, 0, 0.35, 1, 1, 1, 1}, {2, 2, 2, 2, 3, 5.5, 7, 7, 7, 7}, 17);
  ASSERT_EQ(surface.count_u(), 5);
  ASSERT_EQ(surface.count_v(), 6);
  const Deviations dev = compare_surface_with_sisl(surface, 3);
  dev.print("bicubic 5x6 non-uniform rational");
}

TEST(NurbsVsSisl, MixedDegreeTwoByThreeSurfaceMatchesSisl) {
  // The double knot 0.4 in u makes the surface only C0 there: the evaluation side matters.
  const NurbsSurface surface =
      random_surface(2, 3, {0, 0, 0, 0.4, 0.4, 1, 1, 1}, {0, 0, 0, 0, 0.5, 1, 1, 1, 1}, 23);
  ASSERT_EQ(surface.count_u(), 5);
  ASSERT_EQ(surface.count_v(), 5);
  // Su really jumps at the knot, so agreeing there checks that both evaluate from the right.
  const Vector3d right = surface.derivatives(0.4, 0.3).Su;
  const Vector3d left = surface.derivatives(0.4 - 1e-9, 0.3).Su;
  ASSERT_GT((right - left).norm(), 1.0);
  const Deviations dev = compare_surface_with_sisl(surface, 2);
  dev.print("degree 2x3 mixed");
}

TEST(NurbsVsSisl, RationalCubicCurveWithInteriorKnotsMatchesSisl) {
  std::mt19937 rng(31);
  const std::vector<double> knots = {0, 0, 0, 0, 0.2, 0.5, 0.5, 1, 1, 1, 1};
  std::vector<Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 7; ++i) {
    points.emplace_back(5.0 * i, uniform(rng, -5, 5), uniform(rng, -5, 5));
    weights.push_back(uniform(rng, 0.3, 3.0));
  }
  const NurbsCurve curve(3, knots, points, weights);
  const auto sisl = to_sisl(curve);
  constexpr int kOrder = 3;
  Deviations dev;
  int left = 0;
  for (double u : parameter_grid(0.0, 1.0, 21, knots, rng)) {
    double derive[3 * (kOrder + 1)];
    int stat = 0;
    s1221(sisl.get(), kOrder, u, &left, derive, &stat);  // from the right at knots
    ASSERT_GE(stat, 0) << "s1221 failed at " << u;
    const std::vector<Vector3d> ours = curve.derivatives(u, kOrder);
    for (int k = 0; k <= kOrder; ++k) {
      const double e = deviation(ours[k], Vector3d(&derive[3 * k]));
      EXPECT_LE(e, kTolerance) << "C^(" << k << ") at " << u;
      double& slot_max = k == 0 ? dev.position : (k == 1 ? dev.first : dev.higher);
      slot_max = std::max(slot_max, e);
    }
    EXPECT_LE(deviation(curve.point(u), Vector3d(derive)), kTolerance);
    ++dev.samples;
  }
  dev.print("rational cubic curve", false);
}

}  // namespace
}  // namespace tactile::geom

#endif  // TACTILE_HAVE_SISL
