#include "tactile/eval/distribution_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/fit_table.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

TEST(DistributionFit, GaussianParametersAreThePopulationMoments) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(1.5, 0.25);
  std::vector<double> v(20000);
  for (double& x : v) x = g(rng);
  const DistributionFits f = fit_distributions(v);
  const DistanceStats s = compute_stats(v);
  EXPECT_NEAR(f.gaussian.mean, s.mean, 1e-12);
  EXPECT_NEAR(f.gaussian.std, s.std, 1e-12);
  EXPECT_EQ(f.count, v.size());
  // Normal data: chi2 near its degrees of freedom (mean dof, sd sqrt(2 dof)).
  const double dof = f.gaussian.chi2.degrees_of_freedom;
  ASSERT_GT(dof, 20);
  EXPECT_LT(std::abs(f.gaussian.chi2.value - dof), 5 * std::sqrt(2 * dof));
  // And a much worse fit for the Weibull of shifted normal data? Not necessarily; only the
  // Gaussian is checked against its closed form here.
}

TEST(DistributionFit, WeibullRecoversShapeAndScaleFromExactQuantiles) {
  // x_i = lambda (-ln(1 - u_i))^(1/k), u_i = (i + 0.5) / n: the sample IS the distribution.
  for (const double k : {0.8, 1.5, 2.0, 3.5}) {
    const double lambda = 0.3;
    const int n = 200000;
    std::vector<double> v(n);
    for (int i = 0; i < n; ++i) {
      v[i] = lambda * std::pow(-std::log1p(-(i + 0.5) / n), 1.0 / k);
    }
    const DistributionFits f = fit_distributions(v);
    EXPECT_NEAR(f.weibull.shape, k, 2e-2 * k) << k;
    EXPECT_NEAR(f.weibull.scale, lambda, 2e-3) << k;
    EXPECT_EQ(f.weibull.shift, 0.0);
    EXPECT_LT(f.weibull.chi2.value, f.weibull.chi2.degrees_of_freedom) << k;
  }
}

TEST(DistributionFit, ShapeForCoefficientOfVariationInvertsTheClosedForm) {
  // k = 1 (exponential): cv = 1; k = 2 (Rayleigh): cv = sqrt(4 / pi - 1).
  EXPECT_NEAR(weibull_shape_for_cv(1.0), 1.0, 1e-9);
  EXPECT_NEAR(weibull_shape_for_cv(std::sqrt(4.0 / M_PI - 1.0)), 2.0, 1e-9);
}

TEST(DistributionFit, NegativeValuesShiftTheWeibull) {
  std::vector<double> v{-2.0, -1.0, 0.0, 1.0, 2.0, 3.0};
  const DistributionFits f = fit_distributions(v);
  EXPECT_EQ(f.weibull.shift, -2.0);
  EXPECT_EQ(f.weibull.cdf(-2.0), 0.0);
  EXPECT_GT(f.weibull.cdf(0.0), 0.0);
}

TEST(DistributionFit, ChiSquaredOfASmallCaseByHand) {
  // Eight values, two classes over [0, 1] by request, each class expects >= 5? No: n = 8,
  // so the classes merge into one and chi2 = 0 with one class.
  std::vector<double> v{0, 0.1, 0.2, 0.3, 0.6, 0.7, 0.8, 1.0};
  const DistributionFits f = fit_distributions(v, {}, 2);
  EXPECT_EQ(f.gaussian.chi2.classes, 1);
  EXPECT_NEAR(f.gaussian.chi2.value, 0.0, 1e-12);
  // 40 values, 2 classes: 20 below 0.5 and 20 above; the Gaussian fit is symmetric about
  // 0.5, so each class expects 20 and chi2 = 0.
  std::vector<double> w;
  for (int i = 0; i < 20; ++i) {
    w.push_back(0.01 * i);
    w.push_back(1.0 - 0.01 * i);
  }
  const DistributionFits g = fit_distributions(w, {}, 2);
  EXPECT_NEAR(g.gaussian.mean, 0.5, 1e-12);
  EXPECT_EQ(g.gaussian.chi2.classes, 2);
  EXPECT_NEAR(g.gaussian.chi2.value, 0.0, 1e-9);
}

TEST(DistributionFit, SkipsInvalidAndRejectsBadInput) {
  EXPECT_THROW(fit_distributions({1.0}), InputError);
  EXPECT_THROW(fit_distributions({1.0, NAN}), InputError);
  EXPECT_THROW(fit_distributions({1.0, 2.0}, {1}), InputError);
  const DistributionFits f = fit_distributions({1.0, 2.0, 100.0}, {1, 1, 0});
  EXPECT_EQ(f.count, 2u);
  EXPECT_NEAR(f.gaussian.mean, 1.5, 1e-15);
}

TEST(DistributionFit, TableHasOneRowPerMetric) {
  const DistributionFits f = fit_distributions({1.0, 2.0, 3.0, 4.0});
  const std::string t = fit_table_markdown({{"a", "c2m", f}, {"a", "c2c", f}});
  EXPECT_NE(t.find("| a | c2m | 4 | 2.5000 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| a | c2c |"), std::string::npos);
}

}  // namespace
}  // namespace tactile::eval
