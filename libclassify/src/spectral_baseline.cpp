#include "tactile/classify/spectral_baseline.hpp"

#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPowerFloor = 1e-12;

// First bin of each band and one past the last: bins 1 .. n/2 split at equal log-frequency
// steps, each band at least one bin wide.
std::vector<int> band_edges(int length, int bands) {
  const int last = length / 2;  // highest bin (Nyquist for even lengths)
  if (bands < 1 || bands > last)
    throw InputError("spectral features", std::to_string(bands) + " bands for a window of " +
                                              std::to_string(length) + " frames (at most " +
                                              std::to_string(last) + ")");
  std::vector<int> edges(static_cast<std::size_t>(bands) + 1);
  edges[0] = 1;
  for (int b = 1; b <= bands; ++b) {
    const double edge = std::exp(std::log(last + 1.0) * b / bands);
    const int lower_bound = edges[static_cast<std::size_t>(b - 1)] + 1;
    edges[static_cast<std::size_t>(b)] = std::max(lower_bound, static_cast<int>(std::lround(edge)));
  }
  // Push the edges back below the end when the one-bin minimum overran it.
  edges.back() = last + 1;
  for (int b = bands - 1; b >= 1; --b)
    edges[static_cast<std::size_t>(b)] =
        std::min(edges[static_cast<std::size_t>(b)], edges[static_cast<std::size_t>(b) + 1] - 1);
  return edges;
}

// Softmax of each row of z (in place), shifted by the row maximum for stability.
void softmax_rows(Eigen::MatrixXd& z) {
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    z.row(i).array() -= z.row(i).maxCoeff();
    z.row(i) = z.row(i).array().exp().matrix();
    z.row(i) /= z.row(i).sum();
  }
}

}  // namespace

Eigen::MatrixXd spectral_features(const WindowSet& w, const SpectralFeatureOptions& o) {
  const int n = w.length;
  const std::vector<int> edges = band_edges(n, o.bands);
  const auto channels = static_cast<Eigen::Index>(w.channel_count());
  const Eigen::Index per_channel = o.bands + (o.add_mean_and_std ? 2 : 0);
  const int bins = n / 2 + 1;
  // Hann window and the DFT's cosine and sine tables (bins x frames).
  Eigen::VectorXd hann(n);
  for (int f = 0; f < n; ++f) hann[f] = 0.5 - 0.5 * std::cos(2.0 * kPi * f / n);
  Eigen::MatrixXd cos_table(bins, n);
  Eigen::MatrixXd sin_table(bins, n);
  for (int k = 0; k < bins; ++k)
    for (int f = 0; f < n; ++f) {
      cos_table(k, f) = std::cos(2.0 * kPi * k * f / n);
      sin_table(k, f) = std::sin(2.0 * kPi * k * f / n);
    }
  Eigen::MatrixXd features(static_cast<Eigen::Index>(w.size()), channels * per_channel);
  Eigen::MatrixXd x(n, channels);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const float* v = w.window(i);
    for (int f = 0; f < n; ++f)
      for (Eigen::Index c = 0; c < channels; ++c) x(f, c) = v[f * channels + c];
    const Eigen::RowVectorXd mean = x.colwise().mean();
    const Eigen::MatrixXd centred = x.rowwise() - mean;
    const Eigen::MatrixXd tapered = hann.asDiagonal() * centred;
    const Eigen::MatrixXd power =
        (cos_table * tapered).array().square() + (sin_table * tapered).array().square();
    for (Eigen::Index c = 0; c < channels; ++c) {
      const Eigen::Index base = c * per_channel;
      for (int b = 0; b < o.bands; ++b) {
        const int lo = edges[static_cast<std::size_t>(b)];
        const int hi = edges[static_cast<std::size_t>(b) + 1];
        const double band = power.col(c).segment(lo, hi - lo).mean();
        features(static_cast<Eigen::Index>(i), base + b) = std::log(kPowerFloor + band);
      }
      if (o.add_mean_and_std) {
        const double stddev = std::sqrt(centred.col(c).squaredNorm() / n);
        features(static_cast<Eigen::Index>(i), base + o.bands) = mean[c];
        features(static_cast<Eigen::Index>(i), base + o.bands + 1) = std::log(kPowerFloor + stddev);
      }
    }
  }
  return features;
}

void LogisticRegression::fit(const Eigen::MatrixXd& x, const std::vector<int>& y, int classes,
                             const LogisticRegressionOptions& o) {
  const Eigen::Index n = x.rows();
  const Eigen::Index d = x.cols();
  if (n == 0) throw InputError("logistic regression", "no training sample");
  if (static_cast<Eigen::Index>(y.size()) != n)
    throw InputError("logistic regression", "features and labels differ in count");
  Eigen::MatrixXd target = Eigen::MatrixXd::Zero(n, classes);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int label = y[static_cast<std::size_t>(i)];
    if (label < 0 || label >= classes)
      throw InputError("logistic regression", "a label outside the classes");
    target(i, label) = 1.0;
  }
  mean_ = x.colwise().mean();
  scale_ = ((x.rowwise() - mean_).array().square().colwise().mean()).sqrt().matrix();
  for (Eigen::Index j = 0; j < d; ++j)
    if (!(scale_[j] > 1e-12)) scale_[j] = 1.0;
  const Eigen::MatrixXd z = (x.rowwise() - mean_).array().rowwise() / scale_.array();

  weights_ = Eigen::MatrixXd::Zero(d, classes);
  bias_ = Eigen::RowVectorXd::Zero(classes);
  // Mean cross-entropy plus l2/2 |W|^2, and its gradient.
  const auto objective = [&](const Eigen::MatrixXd& w, const Eigen::RowVectorXd& b,
                             Eigen::MatrixXd* p_out) {
    Eigen::MatrixXd p = (z * w).rowwise() + b;
    softmax_rows(p);
    const double ce = -(target.array() * (p.array() + 1e-300).log()).sum() / static_cast<double>(n);
    if (p_out) *p_out = std::move(p);
    return ce + 0.5 * o.l2 * w.squaredNorm();
  };
  Eigen::MatrixXd p;
  double value = objective(weights_, bias_, &p);
  double step = 1.0;
  for (int it = 0; it < o.max_iterations; ++it) {
    const Eigen::MatrixXd residual = (p - target) / static_cast<double>(n);
    const Eigen::MatrixXd grad_w = z.transpose() * residual + o.l2 * weights_;
    const Eigen::RowVectorXd grad_b = residual.colwise().sum();
    const double grad_sq = grad_w.squaredNorm() + grad_b.squaredNorm();
    // Backtracking line search (Armijo); the step grows again after a success.
    step *= 2.0;
    double candidate = 0.0;
    Eigen::MatrixXd w_new;
    Eigen::RowVectorXd b_new;
    for (int tries = 0; tries < 50; ++tries, step *= 0.5) {
      w_new = weights_ - step * grad_w;
      b_new = bias_ - step * grad_b;
      candidate = objective(w_new, b_new, nullptr);
      if (candidate <= value - 0.5 * step * grad_sq) break;
    }
    const double change = std::abs(value - candidate) / std::max(1.0, std::abs(value));
    weights_ = std::move(w_new);
    bias_ = std::move(b_new);
    value = objective(weights_, bias_, &p);
    if (change < o.tolerance) break;
  }
}

Eigen::MatrixXd LogisticRegression::probabilities(const Eigen::MatrixXd& x) const {
  if (x.cols() != weights_.rows())
    throw InputError("logistic regression", "feature count differs from the fit");
  const Eigen::MatrixXd z = (x.rowwise() - mean_).array().rowwise() / scale_.array();
  Eigen::MatrixXd p = (z * weights_).rowwise() + bias_;
  softmax_rows(p);
  return p;
}

void LogisticRegression::set_state(const State& s) {
  const Eigen::Index d = s.weights.rows();
  if (s.mean.size() != d || s.scale.size() != d || s.bias.size() != s.weights.cols() ||
      s.weights.cols() < 1)
    throw InputError("logistic regression", "state sizes do not fit together");
  mean_ = s.mean;
  scale_ = s.scale;
  weights_ = s.weights;
  bias_ = s.bias;
}

std::vector<int> LogisticRegression::predict(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd p = probabilities(x);
  std::vector<int> out(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    Eigen::Index best = 0;
    p.row(i).maxCoeff(&best);
    out[static_cast<std::size_t>(i)] = static_cast<int>(best);
  }
  return out;
}

}  // namespace tactile::classify
