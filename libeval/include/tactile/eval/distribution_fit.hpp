#pragma once
// Gaussian and Weibull fits of a distance distribution, with a chi-squared goodness of fit:
// what CloudCompare's "Compute stat. params" reports for a scalar field. See
// doc/metrics.md, "Fitted distributions".
//
// Gaussian: mu = mean, sigma = population standard deviation (maximum likelihood).
// Weibull (shape k, scale lambda, shift s): fitted by the method of moments to x = v - s,
//   s = min(0, min v) (no shift for non-negative distances): k solves
//   Gamma(1 + 2/k) / Gamma(1 + 1/k)^2 - 1 = (sigma_x / mu_x)^2 (bisection in log k),
//   lambda = mu_x / Gamma(1 + 1/k). The moments, unlike maximum likelihood, accept x = 0.
// Chi-squared: `classes` equal-width classes over [min, max] (default ceil(sqrt(n)), at
//   most 1000); the expected count of a class is n (F(hi) - F(lo)) with the first class
//   open to -inf and the last to +inf; adjacent classes are merged left to right until
//   each expects at least 5 values; chi2 = sum (observed - expected)^2 / expected, with
//   degrees of freedom = classes kept - 1 - 2 (two fitted parameters).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tactile::eval {

struct ChiSquared {
  double value = 0.0;
  int classes = 0;  // after merging
  int degrees_of_freedom = 0;
};

struct GaussianFit {
  double mean = 0.0;  // mm
  double std = 0.0;   // mm
  ChiSquared chi2;
  double pdf(double x) const;
  double cdf(double x) const;
};

struct WeibullFit {
  double shape = 0.0;  // k
  double scale = 0.0;  // lambda, mm
  double shift = 0.0;  // s, mm: the distribution is that of v - s
  ChiSquared chi2;
  double pdf(double x) const;
  double cdf(double x) const;
};

struct DistributionFits {
  std::size_t count = 0;
  GaussianFit gaussian;
  WeibullFit weibull;
};

// Fits both distributions to the values where valid[i] != 0 (valid empty: all). classes 0:
// ceil(sqrt(n)) capped at 1000. Throws InputError("distribution fit", ...) for fewer than
// two valid values, a non-finite value, valid of another size, or classes < 0. All values
// equal: sigma = 0, shape = +inf, chi2 = 0 with one class.
DistributionFits fit_distributions(const std::vector<double>& values,
                                   const std::vector<std::uint8_t>& valid = {}, int classes = 0);

// The Weibull shape k whose coefficient of variation is `cv` (> 0).
double weibull_shape_for_cv(double cv);

}  // namespace tactile::eval
