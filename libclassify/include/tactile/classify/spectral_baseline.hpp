#pragma once
// A non-neural baseline for window classification: log band powers of each channel's
// spectrum (Hann-windowed DFT) fed to an L2-regularised multinomial logistic regression.
// Written here with Eigen (a few dozen lines; no ML library needed for it).
#include <Eigen/Core>
#include <vector>

#include "tactile/classify/preprocess.hpp"

namespace tactile::classify {

struct SpectralFeatureOptions {
  // Bands split the bins 1 .. length/2 (DC left out) into this many bands of equal
  // log-frequency width; each feature is log(1e-12 + mean power in the band).
  int bands = 8;
  // Also append each channel's window mean and log standard deviation.
  bool add_mean_and_std = true;
};

// windows x (channels * (bands [+ 2])) features of the raw windows. Throws InputError for
// bands < 1 or more bands than the window has bins.
Eigen::MatrixXd spectral_features(const WindowSet& windows, const SpectralFeatureOptions& options);

struct LogisticRegressionOptions {
  double l2 = 1e-2;          // penalty on the weights (not the biases), per sample
  int max_iterations = 500;  // full-batch gradient steps (with backtracking)
  double tolerance = 1e-8;   // relative change of the objective that ends the fit
};

// Softmax regression on standardised features (the scaling is fitted on the training
// features and kept).
class LogisticRegression {
 public:
  // Fits on features x (samples x d) with labels y in [0, classes). Throws InputError for
  // no sample, a label outside the range, or a size mismatch.
  void fit(const Eigen::MatrixXd& x, const std::vector<int>& y, int classes,
           const LogisticRegressionOptions& options = {});
  Eigen::MatrixXd probabilities(const Eigen::MatrixXd& x) const;  // samples x classes
  std::vector<int> predict(const Eigen::MatrixXd& x) const;

  // The fitted state (for saving); set_state restores it. Throws InputError for sizes that
  // do not fit together.
  struct State {
    Eigen::RowVectorXd mean, scale;  // feature standardisation
    Eigen::MatrixXd weights;         // d x classes
    Eigen::RowVectorXd bias;         // classes
  };
  State state() const { return {mean_, scale_, weights_, bias_}; }
  void set_state(const State& state);

 private:
  Eigen::RowVectorXd mean_;
  Eigen::RowVectorXd scale_;
  Eigen::MatrixXd weights_;  // d x classes
  Eigen::RowVectorXd bias_;  // classes
};

}  // namespace tactile::classify
