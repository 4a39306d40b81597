// Gaussian-process regression with value and gradient observations (gp_regression.hpp).
#include "tactile/geom/gp_regression.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kFirstJitter = 1e-10;  // relative to mean(diag K)
constexpr double kLastJitter = 1e-4;

void check_observations(const GpObservations& o, const GpHyperparameters& h) {
  if (o.value_points.size() != o.values.size()) {
    throw InputError("GP", "value points and values differ in number");
  }
  if (o.gradient_points.size() != o.gradients.size()) {
    throw InputError("GP", "gradient points and gradients differ in number");
  }
  if (o.size() == 0) throw InputError("GP", "no observations");
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    if (!o.value_points[i].allFinite() || !std::isfinite(o.values[i])) {
      throw InputError("GP", "value observation " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t i = 0; i < o.gradients.size(); ++i) {
    if (!o.gradient_points[i].allFinite() || !o.gradients[i].allFinite()) {
      throw InputError("GP", "gradient observation " + std::to_string(i) + " is not finite");
    }
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(h.length_scale) || !positive(h.signal_std)) {
    throw InputError("GP", "length scale and signal std must be finite and > 0");
  }
  if (!(h.value_noise >= 0.0) || !(h.gradient_noise >= 0.0) || !std::isfinite(h.value_noise) ||
      !std::isfinite(h.gradient_noise)) {
    throw InputError("GP", "noise levels must be finite and >= 0");
  }
}

}  // namespace

double Matern52::value(double r) const {
  const double a = std::sqrt(5.0) / length_scale;
  const double ar = a * r;
  return signal_std * signal_std * (1.0 + ar + ar * ar / 3.0) * std::exp(-ar);
}

double Matern52::g(double r) const {
  const double a = std::sqrt(5.0) / length_scale;
  return signal_std * signal_std * (a * a / 3.0) * (1.0 + a * r) * std::exp(-a * r);
}

double Matern52::h(double r) const {
  const double a = std::sqrt(5.0) / length_scale;
  return signal_std * signal_std * (a * a * a * a / 3.0) * std::exp(-a * r);
}

GpRegression::GpRegression(GpObservations observations, const GpHyperparameters& hyper)
    : obs_(std::move(observations)), hyper_(hyper) {
  check_observations(obs_, hyper_);
  kernel_.length_scale = hyper_.length_scale;
  kernel_.signal_std = hyper_.signal_std;
  const int nv = static_cast<int>(obs_.value_points.size());
  const int ng = static_cast<int>(obs_.gradient_points.size());
  const int n = obs_.size();
  Eigen::MatrixXd K(n, n);
  Eigen::VectorXd y(n);
  for (int i = 0; i < nv; ++i) {
    y[i] = obs_.values[i];
    for (int j = 0; j <= i; ++j) {
      K(i, j) = kernel_.value((obs_.value_points[i] - obs_.value_points[j]).norm());
    }
    for (int j = 0; j < ng; ++j) {
      const Eigen::Vector3d d = obs_.value_points[i] - obs_.gradient_points[j];
      const double g = kernel_.g(d.norm());
      for (int c = 0; c < 3; ++c) K(nv + 3 * j + c, i) = g * d[c];
    }
  }
  for (int i = 0; i < ng; ++i) {
    for (int c = 0; c < 3; ++c) y[nv + 3 * i + c] = obs_.gradients[i][c];
    for (int j = 0; j <= i; ++j) {
      const Eigen::Vector3d d = obs_.gradient_points[i] - obs_.gradient_points[j];
      const double r = d.norm();
      const double g = kernel_.g(r);
      const double h = kernel_.h(r);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          const int row = nv + 3 * i + a;
          const int col = nv + 3 * j + b;
          if (col > row) continue;
          K(row, col) = (a == b ? g : 0.0) - h * d[a] * d[b];
        }
      }
    }
  }
  for (int i = 0; i < nv; ++i) K(i, i) += hyper_.value_noise * hyper_.value_noise;
  for (int i = nv; i < n; ++i) K(i, i) += hyper_.gradient_noise * hyper_.gradient_noise;
  const double mean_diagonal = K.diagonal().mean();

  Eigen::LLT<Eigen::MatrixXd> llt(K.selfadjointView<Eigen::Lower>());
  double jitter = kFirstJitter;
  while (llt.info() != Eigen::Success) {
    if (jitter > kLastJitter * 1.0000001) {
      throw Error("GP", "covariance matrix is not positive definite even with a jitter of " +
                            std::to_string(kLastJitter) + " x mean(diag K)");
    }
    jitter_ = jitter * mean_diagonal;
    Eigen::MatrixXd Kj = K.selfadjointView<Eigen::Lower>();
    Kj.diagonal().array() += jitter_;
    llt.compute(Kj);
    jitter *= 10.0;
  }
  chol_ = llt.matrixL();
  alpha_ = llt.solve(y);
  const double log_det_half = chol_.diagonal().array().log().sum();
  log_likelihood_ =
      -0.5 * y.dot(alpha_) - log_det_half - 0.5 * n * std::log(2.0 * 3.14159265358979323846);
}

Eigen::VectorXd GpRegression::cross_covariance(const Eigen::Vector3d& x) const {
  const int nv = static_cast<int>(obs_.value_points.size());
  const int ng = static_cast<int>(obs_.gradient_points.size());
  Eigen::VectorXd k(obs_.size());
  for (int i = 0; i < nv; ++i) k[i] = kernel_.value((x - obs_.value_points[i]).norm());
  for (int j = 0; j < ng; ++j) {
    const Eigen::Vector3d d = x - obs_.gradient_points[j];
    k.segment<3>(nv + 3 * j) = kernel_.g(d.norm()) * d;
  }
  return k;
}

double GpRegression::mean(const Eigen::Vector3d& x) const { return mean(x, nullptr); }

double GpRegression::mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  const int nv = static_cast<int>(obs_.value_points.size());
  const int ng = static_cast<int>(obs_.gradient_points.size());
  const double a = std::sqrt(5.0) / hyper_.length_scale;
  const double s2 = hyper_.signal_std * hyper_.signal_std;
  double f = 0.0;
  Eigen::Vector3d df = Eigen::Vector3d::Zero();
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d d = x - obs_.value_points[i];
    const double r = d.norm();
    const double e = std::exp(-a * r);
    const double g = s2 * (a * a / 3.0) * (1.0 + a * r) * e;
    f += s2 * (1.0 + a * r + a * a * r * r / 3.0) * e * alpha_[i];
    df -= g * alpha_[i] * d;
  }
  for (int j = 0; j < ng; ++j) {
    const Eigen::Vector3d d = x - obs_.gradient_points[j];
    const double r = d.norm();
    const double e = std::exp(-a * r);
    const double g = s2 * (a * a / 3.0) * (1.0 + a * r) * e;
    const double h = s2 * (a * a * a * a / 3.0) * e;
    const Eigen::Vector3d w = alpha_.segment<3>(nv + 3 * j);
    const double dw = d.dot(w);
    f += g * dw;
    df += g * w - h * dw * d;
  }
  if (gradient != nullptr) *gradient = df;
  return f;
}

double GpRegression::variance(const Eigen::Vector3d& x) const {
  Eigen::VectorXd v = cross_covariance(x);
  chol_.triangularView<Eigen::Lower>().solveInPlace(v);
  return std::max(0.0, kernel_.value(0.0) - v.squaredNorm());
}

std::vector<double> GpRegression::variances(const std::vector<Eigen::Vector3d>& points) const {
  constexpr std::size_t kBlock = 512;
  std::vector<double> out(points.size());
  const double prior = kernel_.value(0.0);
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::size_t end = std::min(points.size(), begin + kBlock);
    Eigen::MatrixXd k(obs_.size(), static_cast<Eigen::Index>(end - begin));
    for (std::size_t i = begin; i < end; ++i) {
      k.col(static_cast<Eigen::Index>(i - begin)) = cross_covariance(points[i]);
    }
    chol_.triangularView<Eigen::Lower>().solveInPlace(k);
    for (std::size_t i = begin; i < end; ++i) {
      out[i] = std::max(0.0, prior - k.col(static_cast<Eigen::Index>(i - begin)).squaredNorm());
    }
  }
  return out;
}

namespace {

// Maximises t -> f(t) on [lo, hi]: a 9-point scan, then golden sections in the best bracket.
template <class F>
double golden_section_maximum(double lo, double hi, int golden_steps, const F& f) {
  constexpr int kScan = 9;
  double best_t = lo;
  double best_f = -std::numeric_limits<double>::infinity();
  int best_i = 0;
  for (int i = 0; i < kScan; ++i) {
    const double t = lo + (hi - lo) * i / (kScan - 1);
    const double v = f(t);
    if (v > best_f) {
      best_f = v;
      best_t = t;
      best_i = i;
    }
  }
  const double step = (hi - lo) / (kScan - 1);
  double a = lo + step * std::max(0, best_i - 1);
  double b = lo + step * std::min(kScan - 1, best_i + 1);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - ratio * (b - a);
  double d = a + ratio * (b - a);
  double fc = f(c);
  double fd = f(d);
  for (int k = 0; k < golden_steps; ++k) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = f(d);
    }
  }
  const double t = fc > fd ? c : d;
  return std::max(fc, fd) >= best_f ? t : best_t;
}

// Nelder-Mead minimisation of cost from x (simplex steps of 0.2), each coordinate clamped
// to [lo, hi]; returns the best vertex.
template <class F>
Eigen::VectorXd nelder_mead_minimum(const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                                    const Eigen::VectorXd& hi, int steps, double tolerance,
                                    const F& cost) {
  const int n = static_cast<int>(x.size());
  const auto clamped = [&](Eigen::VectorXd y) { return y.cwiseMax(lo).cwiseMin(hi).eval(); };
  std::vector<Eigen::VectorXd> simplex(n + 1, x);
  for (int i = 0; i < n; ++i) {
    simplex[i + 1][i] += 0.2;
    simplex[i + 1] = clamped(simplex[i + 1]);
  }
  std::vector<double> value(n + 1);
  for (int i = 0; i <= n; ++i) value[i] = cost(simplex[i]);
  std::vector<int> order(n + 1);
  for (int iteration = 0; iteration < steps; ++iteration) {
    for (int i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
    const int best_i = order[0];
    const int next_worst_i = order[n - 1];
    const int worst_i = order[n];
    if ((simplex[worst_i] - simplex[best_i]).norm() < tolerance &&
        std::abs(value[worst_i] - value[best_i]) < tolerance) {
      break;
    }
    Eigen::VectorXd centre = simplex[order[0]];
    for (int k = 1; k < n; ++k) centre += simplex[order[k]];
    centre /= static_cast<double>(n);
    const Eigen::VectorXd reflected = clamped(centre + (centre - simplex[worst_i]));
    const double fr = cost(reflected);
    if (fr < value[best_i]) {
      const Eigen::VectorXd expanded = clamped(centre + 2.0 * (centre - simplex[worst_i]));
      const double fe = cost(expanded);
      simplex[worst_i] = fe < fr ? expanded : reflected;
      value[worst_i] = std::min(fe, fr);
    } else if (fr < value[next_worst_i]) {
      simplex[worst_i] = reflected;
      value[worst_i] = fr;
    } else {
      const Eigen::VectorXd contracted = (centre + simplex[worst_i]) / 2.0;
      const double fc = cost(contracted);
      if (fc < value[worst_i]) {
        simplex[worst_i] = contracted;
        value[worst_i] = fc;
      } else {
        for (int k = 1; k <= n; ++k) {
          const int i = order[k];
          simplex[i] = (simplex[i] + simplex[best_i]) / 2.0;
          value[i] = cost(simplex[i]);
        }
      }
    }
  }
  return simplex[static_cast<std::size_t>(std::min_element(value.begin(), value.end()) -
                                          value.begin())];
}

// The hyperparameters as the log-vector the searches move in: (l, s) and, when the noise is
// fitted too, (value noise, gradient noise).
Eigen::VectorXd to_log(const GpHyperparameters& h, bool with_noise) {
  Eigen::VectorXd x(with_noise ? 4 : 2);
  x[0] = std::log(h.length_scale);
  x[1] = std::log(h.signal_std);
  if (with_noise) {
    x[2] = std::log(h.value_noise);
    x[3] = std::log(h.gradient_noise);
  }
  return x;
}

GpHyperparameters from_log(const Eigen::VectorXd& x, GpHyperparameters h) {
  h.length_scale = std::exp(x[0]);
  h.signal_std = std::exp(x[1]);
  if (x.size() == 4) {
    h.value_noise = std::exp(x[2]);
    h.gradient_noise = std::exp(x[3]);
  }
  return h;
}

}  // namespace

GpHyperparameters fit_hyperparameters(const GpObservations& observations,
                                      const GpHyperparameters& initial,
                                      const GpFitOptions& options) {
  const bool with_noise = options.fit_noise;
  if (with_noise && (!(initial.value_noise > 0.0) || !(initial.gradient_noise > 0.0))) {
    throw InputError("GP", "fitting the noise needs positive initial noise levels");
  }
  GpHyperparameters range_lo, range_hi;
  range_lo.length_scale = options.min_length_scale;
  range_hi.length_scale = options.max_length_scale;
  range_lo.signal_std = options.min_signal_std;
  range_hi.signal_std = options.max_signal_std;
  range_lo.value_noise = options.min_value_noise;
  range_hi.value_noise = options.max_value_noise;
  range_lo.gradient_noise = options.min_gradient_noise;
  range_hi.gradient_noise = options.max_gradient_noise;
  const Eigen::VectorXd lo = to_log(range_lo, with_noise);
  const Eigen::VectorXd hi = to_log(range_hi, with_noise);
  const auto lml = [&](const Eigen::VectorXd& x) {
    try {
      return GpRegression(observations, from_log(x, initial)).log_marginal_likelihood();
    } catch (const InputError&) {
      throw;
    } catch (const Error&) {
      return -std::numeric_limits<double>::infinity();
    }
  };
  Eigen::VectorXd x = to_log(initial, with_noise);
  if (with_noise) x = x.cwiseMax(lo).cwiseMin(hi);  // a given noise outside the range
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    for (Eigen::Index d = 0; d < x.size(); ++d) {
      x[d] = golden_section_maximum(lo[d], hi[d], options.golden_steps, [&](double t) {
        Eigen::VectorXd y = x;
        y[d] = t;
        return lml(y);
      });
    }
  }
  // Then Nelder-Mead, which follows the valleys along which the parameters trade off (l
  // against s above all; the coordinate searches alone zig-zag in them).
  if ((hi - lo).minCoeff() > 0.0) {
    const int steps = with_noise ? 2 * options.nelder_mead_steps : options.nelder_mead_steps;
    x = nelder_mead_minimum(x, lo, hi, steps, options.tolerance,
                            [&](const Eigen::VectorXd& y) { return -lml(y); });
  }
  return from_log(x, initial);
}

}  // namespace tactile::geom
