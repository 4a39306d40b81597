// GP regression with value and gradient observations against closed forms and finite
// differences.
#include "tactile/geom/gp_regression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The 1-D Matern 5/2 kernel and its first two derivatives, written out for these tests.
struct Matern1d {
  double l;
  double s;
  double k(double x) const {
    const double a = std::sqrt(5.0) / l;
    const double r = std::abs(x);
    return s * s * (1.0 + a * r + a * a * r * r / 3.0) * std::exp(-a * r);
  }
  // dk/dx.
  double dk(double x) const {
    const double a = std::sqrt(5.0) / l;
    const double r = std::abs(x);
    return -s * s * a * a / 3.0 * x * (1.0 + a * r) * std::exp(-a * r);
  }
  double d2k0() const { return -s * s * 5.0 / (3.0 * l * l); }
};

GpHyperparameters hyper(double l, double s, double value_noise, double gradient_noise) {
  GpHyperparameters h;
  h.length_scale = l;
  h.signal_std = s;
  h.value_noise = value_noise;
  h.gradient_noise = gradient_noise;
  return h;
}

TEST(GpRegression, OneValueObservationMatchesClosedForm) {
  const Matern1d k{7.0, 2.0};
  const double noise = 0.3;
  const double y = 1.7;
  GpObservations o;
  o.value_points = {Eigen::Vector3d(0, 0, 0)};
  o.values = {y};
  const GpRegression gp(o, hyper(k.l, k.s, noise, 0.0));
  const double denom = k.k(0) + noise * noise;
  for (double x : {-9.0, -2.5, 0.0, 1.0, 4.0, 15.0}) {
    const Eigen::Vector3d p(x, 0, 0);
    EXPECT_NEAR(gp.mean(p), k.k(x) * y / denom, 1e-12) << x;
    EXPECT_NEAR(gp.variance(p), k.k(0) - k.k(x) * k.k(x) / denom, 1e-12) << x;
  }
  EXPECT_NEAR(gp.log_marginal_likelihood(),
              -0.5 * y * y / denom - 0.5 * std::log(2.0 * kPi * denom), 1e-12);
}

TEST(GpRegression, TwoValueObservationsMatchClosedForm) {
  const Matern1d k{5.0, 1.5};
  const double noise = 0.1;
  const double a = 3.0;
  const double y0 = 0.4;
  const double y1 = -1.2;
  GpObservations o;
  o.value_points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(a, 0, 0)};
  o.values = {y0, y1};
  const GpRegression gp(o, hyper(k.l, k.s, noise, 0.0));
  // K^-1 of [[p, q], [q, p]] by hand.
  const double p = k.k(0) + noise * noise;
  const double q = k.k(a);
  const double det = p * p - q * q;
  for (double x : {-4.0, 0.5, 1.5, 3.0, 8.0}) {
    const double k0 = k.k(x);
    const double k1 = k.k(x - a);
    const double w0 = (p * k0 - q * k1) / det;
    const double w1 = (p * k1 - q * k0) / det;
    EXPECT_NEAR(gp.mean(Eigen::Vector3d(x, 0, 0)), w0 * y0 + w1 * y1, 1e-12) << x;
    EXPECT_NEAR(gp.variance(Eigen::Vector3d(x, 0, 0)), k.k(0) - (w0 * k0 + w1 * k1), 1e-12) << x;
  }
}

TEST(GpRegression, OneGradientObservationMatchesClosedForm) {
  // f(0) = 0 and f'(0) = w along x: cov(f(x), f'(0)) = -k'(x), var f'(0) = -k''(0), and
  // the value and the slope at one point are uncorrelated.
  const Matern1d k{6.0, 3.0};
  const double vn = 0.05;
  const double gn = 0.02;
  const double w = 0.8;
  GpObservations o;
  o.value_points = {Eigen::Vector3d::Zero()};
  o.values = {0.0};
  o.gradient_points = {Eigen::Vector3d::Zero()};
  o.gradients = {Eigen::Vector3d(w, 0, 0)};
  const GpRegression gp(o, hyper(k.l, k.s, vn, gn));
  const double pv = k.k(0) + vn * vn;
  const double pg = -k.d2k0() + gn * gn;
  for (double x : {-7.0, -1.0, 0.0, 2.0, 5.0}) {
    const Eigen::Vector3d p(x, 0, 0);
    EXPECT_NEAR(gp.mean(p), -k.dk(x) * w / pg, 1e-12) << x;
    EXPECT_NEAR(gp.variance(p), k.k(0) - k.k(x) * k.k(x) / pv - k.dk(x) * k.dk(x) / pg, 1e-12) << x;
  }
}

TEST(GpRegression, DerivativeKernelMatchesFiniteDifferencesOfTheKernel) {
  const Matern52 kernel{4.0, 1.3};
  const auto phi = [&](const Eigen::Vector3d& d) { return kernel.value(d.norm()); };
  const double h = 1e-4;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1.0, -0.5, 2.0), Eigen::Vector3d(0.1, 0.2, 0.05),
                                   Eigen::Vector3d(-3.0, 4.0, 1.0)}) {
    // cov(df(x), f(y)) = grad_x phi(x - y) = -g d.
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(c) * h;
      const double fd = (phi(d + e) - phi(d - e)) / (2 * h);
      EXPECT_NEAR(fd, -kernel.g(d.norm()) * d[c], 1e-7);
    }
    // cov(df(x), df(y)) = -Hessian_x phi(x - y) = g I - h d d^T.
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const Eigen::Vector3d ea = Eigen::Vector3d::Unit(a) * h;
        const Eigen::Vector3d eb = Eigen::Vector3d::Unit(b) * h;
        const double hess =
            (phi(d + ea + eb) - phi(d + ea - eb) - phi(d - ea + eb) + phi(d - ea - eb)) /
            (4 * h * h);
        const double expected =
            (a == b ? kernel.g(d.norm()) : 0.0) - kernel.h(d.norm()) * d[a] * d[b];
        EXPECT_NEAR(-hess, expected, 1e-5) << a << b;
      }
    }
  }
}

GpObservations random_observations(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  GpObservations o;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.2 * u(rng));
    o.value_points.push_back(p);
    o.values.push_back(0.1 * u(rng));
    o.gradient_points.push_back(p);
    o.gradients.push_back(Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 1.0));
  }
  return o;
}

TEST(GpRegression, MeanGradientMatchesFiniteDifferences) {
  const GpRegression gp(random_observations(3), hyper(6.0, 2.0, 0.05, 0.02));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  const double h = 1e-5;
  for (int t = 0; t < 20; ++t) {
    const Eigen::Vector3d x(u(rng), u(rng), 0.3 * u(rng));
    Eigen::Vector3d gradient;
    const double f = gp.mean(x, &gradient);
    EXPECT_DOUBLE_EQ(f, gp.mean(x));
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(c) * h;
      EXPECT_NEAR(gradient[c], (gp.mean(x + e) - gp.mean(x - e)) / (2 * h), 1e-7);
    }
  }
}

TEST(GpRegression, BatchedVariancesEqualPointwiseOnes) {
  const GpRegression gp(random_observations(4), hyper(6.0, 2.0, 0.05, 0.02));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1100; ++i) points.emplace_back(0.02 * i - 11.0, 0.01 * i, 0.5);
  const std::vector<double> batched = gp.variances(points);
  ASSERT_EQ(batched.size(), points.size());
  for (std::size_t i = 0; i < points.size(); i += 37) {
    EXPECT_NEAR(batched[i], gp.variance(points[i]), 1e-12);
  }
}

TEST(GpRegression, NearlyNoiseFreeObservationsAreReproduced) {
  const GpObservations o = random_observations(5);
  const GpRegression gp(o, hyper(5.0, 2.0, 1e-4, 1e-4));
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    Eigen::Vector3d gradient;
    EXPECT_NEAR(gp.mean(o.value_points[i], &gradient), o.values[i], 1e-5);
    EXPECT_LT((gradient - o.gradients[i]).norm(), 1e-4);
    EXPECT_LT(gp.variance(o.value_points[i]), 1e-6);
  }
  // Far from the data the posterior returns to the prior.
  EXPECT_NEAR(gp.variance(Eigen::Vector3d(500, 0, 0)), 4.0, 1e-9);
}

TEST(GpRegression, DuplicateObservationsNeedJitterOnly) {
  GpObservations o;
  o.value_points = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  o.values = {1.0, 1.0};
  const GpRegression gp(o, hyper(5.0, 1.0, 0.0, 0.0));
  EXPECT_GT(gp.jitter(), 0.0);
  EXPECT_NEAR(gp.mean(Eigen::Vector3d::Zero()), 1.0, 1e-4);
}

TEST(GpRegression, RejectsBadInput) {
  GpObservations o;
  EXPECT_THROW(GpRegression(o, {}), InputError);
  o.value_points = {Eigen::Vector3d::Zero()};
  EXPECT_THROW(GpRegression(o, {}), InputError);  // sizes differ
  o.values = {std::nan("")};
  EXPECT_THROW(GpRegression(o, {}), InputError);
  o.values = {1.0};
  EXPECT_THROW(GpRegression(o, hyper(-1.0, 1.0, 0.1, 0.1)), InputError);
}

TEST(GpRegression, FittedHyperparametersMaximiseTheMarginalLikelihood) {
  // Values and gradients of a smooth field, so that the optimum lies inside the ranges.
  GpObservations o;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int i = 0; i < 25; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.1 * u(rng));
    o.value_points.push_back(p);
    o.values.push_back(3.0 * std::sin(p.x() / 7.0) * std::cos(p.y() / 9.0));
    o.gradient_points.push_back(p);
    o.gradients.emplace_back(3.0 / 7.0 * std::cos(p.x() / 7.0) * std::cos(p.y() / 9.0),
                             -3.0 / 9.0 * std::sin(p.x() / 7.0) * std::sin(p.y() / 9.0), 0.0);
  }
  const GpHyperparameters fit = fit_hyperparameters(o, hyper(20.0, 1.0, 0.05, 0.02));
  EXPECT_GT(fit.length_scale, 3.0);
  EXPECT_LT(fit.length_scale, 100.0);
  const double best = GpRegression(o, fit).log_marginal_likelihood();
  for (double f : {0.9, 1.1}) {
    GpHyperparameters h = fit;
    h.length_scale *= f;
    EXPECT_LE(GpRegression(o, h).log_marginal_likelihood(), best + 1e-9);
    h = fit;
    h.signal_std *= f;
    EXPECT_LE(GpRegression(o, h).log_marginal_likelihood(), best + 1e-9);
  }
}

// Observations of a smooth field with known noise (value std 0.2, gradient std 0.05 per
// component): the fitted noise levels come back near the truth, and the fit is a local
// maximum of log p(y) in all four parameters.
TEST(GpRegression, FittedNoiseLevelsRecoverTheTrueNoise) {
  GpObservations o;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  std::normal_distribution<double> value_noise(0.0, 0.2), gradient_noise(0.0, 0.05);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.0);
    o.value_points.push_back(p);
    o.values.push_back(3.0 * std::sin(p.x() / 11.0) * std::cos(p.y() / 13.0) + value_noise(rng));
    o.gradient_points.push_back(p);
    o.gradients.emplace_back(
        3.0 / 11.0 * std::cos(p.x() / 11.0) * std::cos(p.y() / 13.0) + gradient_noise(rng),
        -3.0 / 13.0 * std::sin(p.x() / 11.0) * std::sin(p.y() / 13.0) + gradient_noise(rng),
        gradient_noise(rng));
  }
  GpFitOptions options;
  options.fit_noise = true;
  const GpHyperparameters fit = fit_hyperparameters(o, hyper(20.0, 1.0, 0.05, 0.02), options);
  EXPECT_NEAR(fit.value_noise, 0.2, 0.07);
  EXPECT_NEAR(fit.gradient_noise, 0.05, 0.01);
  const double best = GpRegression(o, fit).log_marginal_likelihood();
  for (double f : {0.9, 1.1}) {
    for (int k = 0; k < 4; ++k) {
      GpHyperparameters h = fit;
      double* x[] = {&h.length_scale, &h.signal_std, &h.value_noise, &h.gradient_noise};
      *x[k] *= f;
      EXPECT_LE(GpRegression(o, h).log_marginal_likelihood(), best + 1e-6) << "parameter " << k;
    }
  }
  // Without fit_noise the noise stays as given.
  const GpHyperparameters fixed = fit_hyperparameters(o, hyper(20.0, 1.0, 0.05, 0.02));
  EXPECT_EQ(fixed.value_noise, 0.05);
  EXPECT_EQ(fixed.gradient_noise, 0.02);
}

}  // namespace
}  // namespace tactile::geom
