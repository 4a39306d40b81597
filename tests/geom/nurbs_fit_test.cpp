// Least-squares B-spline surface fit: exactness on its own space, the O(k^4) error bound.
#include "tactile/geom/nurbs_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

std::vector<Eigen::Vector3d> samples(const std::function<double(double, double)>& z, int rows,
                                     int cols) {
  std::vector<Eigen::Vector3d> q;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double u = static_cast<double>(r) / (rows - 1);
      const double v = static_cast<double>(c) / (cols - 1);
      q.emplace_back(60.0 * u, 40.0 * v, z(u, v));
    }
  }
  return q;
}

// Max distance to the true graph over a grid 4x finer than the samples (between them).
double true_error(const SurfaceFit& fit, const std::function<double(double, double)>& z) {
  double worst = 0.0;
  for (int r = 0; r <= 200; ++r) {
    for (int c = 0; c <= 200; ++c) {
      const double u = r / 200.0;
      const double v = c / 200.0;
      const Eigen::Vector3d p = fit.surface.point(u, v);
      worst = std::max(worst, (p - Eigen::Vector3d(60.0 * u, 40.0 * v, z(u, v))).norm());
    }
  }
  return worst;
}

TEST(NurbsFit, BicubicPolynomialsAreFittedExactly) {
  const auto z = [](double u, double v) {
    return 3.0 + 2.0 * u * u * u - u * v + 4.0 * v * v * v * u - 0.5 * v * v;
  };
  SurfaceFitOptions o;
  o.count_u = 6;
  o.count_v = 5;
  const SurfaceFit fit = fit_bspline_surface(samples(z, 21, 17), 21, 17, o);
  EXPECT_LT(fit.max_error, 1e-10);
  EXPECT_LT(true_error(fit, z), 1e-10);
  EXPECT_EQ(fit.surface.degree_u(), 3);
  EXPECT_EQ(fit.surface.count_u(), 6);
  EXPECT_EQ(fit.surface.count_v(), 5);
}

TEST(NurbsFit, ErrorFallsAsTheFourthPowerOfTheKnotSpacing) {
  const auto z = [](double u, double v) { return 5.0 * std::sin(4.0 * u) * std::cos(3.0 * v); };
  std::vector<double> errors;
  for (int spans : {4, 8, 16}) {
    SurfaceFitOptions o;
    o.count_u = o.count_v = spans + 3;
    const SurfaceFit fit = fit_bspline_surface(samples(z, 81, 81), 81, 81, o);
    const double between = true_error(fit, z);
    // The error between samples is of the order of the error at them.
    EXPECT_LT(between, 2.0 * fit.max_error + 1e-12);
    EXPECT_LE(fit.rms_error, fit.max_error);
    errors.push_back(between);
  }
  EXPECT_GT(errors[0] / errors[1], 10.0);  // 16 for O(k^4)
  EXPECT_GT(errors[1] / errors[2], 10.0);
  // Bound: 5 |d^4 f| k^4 with |d^4 f| <= 5 * 4^4 in u and k = 1/16.
  EXPECT_LT(errors[2], 5.0 * 5.0 * std::pow(4.0, 4) * std::pow(1.0 / 16.0, 4));
}

TEST(NurbsFit, RejectsBadInput) {
  const auto q = samples([](double, double) { return 0.0; }, 5, 5);
  SurfaceFitOptions o;
  o.count_u = o.count_v = 4;
  EXPECT_THROW(fit_bspline_surface(q, 5, 4, o), InputError);
  o.count_u = 6;
  EXPECT_THROW(fit_bspline_surface(q, 5, 5, o), InputError);
  o.count_u = 3;
  EXPECT_THROW(fit_bspline_surface(q, 5, 5, o), InputError);
  auto bad = q;
  bad[3].x() = std::nan("");
  o.count_u = 4;
  EXPECT_THROW(fit_bspline_surface(bad, 5, 5, o), InputError);
}

}  // namespace
}  // namespace tactile::geom
