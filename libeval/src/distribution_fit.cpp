#include "tactile/eval/distribution_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "compensated_sum.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxClasses = 1000;
constexpr double kMinExpected = 5.0;

// Squared coefficient of variation of a Weibull distribution of shape k.
double weibull_cv2(double k) {
  return std::exp(std::lgamma(1.0 + 2.0 / k) - 2.0 * std::lgamma(1.0 + 1.0 / k)) - 1.0;
}

ChiSquared chi_squared(const std::vector<double>& v, double lo, double hi, int classes,
                       const std::function<double(double)>& cdf) {
  ChiSquared out;
  const double n = static_cast<double>(v.size());
  if (!(hi > lo)) {
    out.classes = 1;
    return out;
  }
  std::vector<double> observed(static_cast<std::size_t>(classes), 0.0);
  const double width = (hi - lo) / classes;
  for (double x : v) {
    const auto c = static_cast<std::size_t>(std::min<double>((x - lo) / width, classes - 1));
    observed[c] += 1.0;
  }
  std::vector<double> expected(observed.size());
  double previous = 0.0;  // F(-inf)
  for (int c = 0; c < classes; ++c) {
    const double upper = c + 1 == classes ? 1.0 : cdf(lo + (c + 1) * width);
    expected[static_cast<std::size_t>(c)] = n * (upper - previous);
    previous = upper;
  }
  // Merge left to right until each class expects kMinExpected; a short tail joins the last.
  std::vector<double> merged_o, merged_e;
  double o = 0.0, e = 0.0;
  for (std::size_t c = 0; c < observed.size(); ++c) {
    o += observed[c];
    e += expected[c];
    if (e >= kMinExpected) {
      merged_o.push_back(o);
      merged_e.push_back(e);
      o = e = 0.0;
    }
  }
  if (e > 0.0 || o > 0.0) {
    if (merged_e.empty()) {
      merged_o.push_back(o);
      merged_e.push_back(e);
    } else {
      merged_o.back() += o;
      merged_e.back() += e;
    }
  }
  detail::CompensatedSum sum;
  for (std::size_t c = 0; c < merged_o.size(); ++c) {
    if (merged_e[c] > 0) {
      sum.add((merged_o[c] - merged_e[c]) * (merged_o[c] - merged_e[c]) / merged_e[c]);
    } else if (merged_o[c] > 0) {
      sum.add(std::numeric_limits<double>::infinity());
    }
  }
  out.value = sum.value();
  out.classes = static_cast<int>(merged_o.size());
  out.degrees_of_freedom = std::max(0, out.classes - 3);
  return out;
}

}  // namespace

double GaussianFit::pdf(double x) const {
  if (!(std > 0)) return x == mean ? std::numeric_limits<double>::infinity() : 0.0;
  const double z = (x - mean) / std;
  return std::exp(-0.5 * z * z) / (std * std::sqrt(2.0 * kPi));
}

double GaussianFit::cdf(double x) const {
  if (!(std > 0)) return x < mean ? 0.0 : 1.0;
  return 0.5 * std::erfc(-(x - mean) / (std * std::sqrt(2.0)));
}

double WeibullFit::pdf(double v) const {
  const double x = v - shift;
  if (x < 0 || !(scale > 0) || !std::isfinite(shape)) return 0.0;
  const double t = x / scale;
  if (x == 0)
    return shape < 1 ? std::numeric_limits<double>::infinity() : (shape == 1 ? 1.0 / scale : 0.0);
  return shape / scale * std::pow(t, shape - 1) * std::exp(-std::pow(t, shape));
}

double WeibullFit::cdf(double v) const {
  const double x = v - shift;
  if (x <= 0 || !(scale > 0)) return 0.0;
  if (!std::isfinite(shape)) return x < scale ? 0.0 : 1.0;
  return -std::expm1(-std::pow(x / scale, shape));
}

double weibull_shape_for_cv(double cv) {
  if (!(cv > 0)) throw InputError("distribution fit", "coefficient of variation must be > 0");
  const double target = cv * cv;
  double lo = std::log(0.02), hi = std::log(1000.0);  // cv2 decreases as k grows
  if (weibull_cv2(std::exp(lo)) < target) return std::exp(lo);
  if (weibull_cv2(std::exp(hi)) > target) return std::exp(hi);
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (weibull_cv2(std::exp(mid)) > target ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

DistributionFits fit_distributions(const std::vector<double>& values,
                                   const std::vector<std::uint8_t>& valid, int classes) {
  if (!valid.empty() && valid.size() != values.size()) {
    throw InputError("distribution fit", "valid flags and values differ in number");
  }
  if (classes < 0) throw InputError("distribution fit", "negative number of classes");
  std::vector<double> v;
  v.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!valid.empty() && !valid[i]) continue;
    if (!std::isfinite(values[i])) {
      throw InputError("distribution fit", "value " + std::to_string(i) + " is not finite");
    }
    v.push_back(values[i]);
  }
  if (v.size() < 2) throw InputError("distribution fit", "fewer than two valid values");
  DistributionFits fits;
  fits.count = v.size();
  const double n = static_cast<double>(v.size());
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  const double lo = *lo_it, hi = *hi_it;

  detail::CompensatedSum sum;
  for (double x : v) sum.add(x);
  const double mean = sum.value() / n;
  detail::CompensatedSum deviations;
  for (double x : v) deviations.add((x - mean) * (x - mean));
  const double std = std::sqrt(deviations.value() / n);
  fits.gaussian.mean = mean;
  fits.gaussian.std = std;

  WeibullFit& w = fits.weibull;
  w.shift = std::min(0.0, lo);
  const double mean_x = mean - w.shift;
  if (std > 0 && mean_x > 0) {
    w.shape = weibull_shape_for_cv(std / mean_x);
    w.scale = mean_x / std::exp(std::lgamma(1.0 + 1.0 / w.shape));
  } else {
    w.shape = std::numeric_limits<double>::infinity();
    w.scale = mean_x;
  }

  const int k =
      classes > 0 ? classes : std::min(kMaxClasses, static_cast<int>(std::ceil(std::sqrt(n))));
  const GaussianFit& g = fits.gaussian;
  fits.gaussian.chi2 = chi_squared(v, lo, hi, k, [&g](double x) { return g.cdf(x); });
  fits.weibull.chi2 = chi_squared(v, lo, hi, k, [&w](double x) { return w.cdf(x); });
  return fits;
}

}  // namespace tactile::eval
