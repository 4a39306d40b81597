#pragma once
// One interface for the three texture models of `tactile texture train --model` (doc/texture.md,
// "Models and their selection"): the thesis' LSTM and the 1-D CNN (TextureClassifier), and
// band powers + logistic regression (spectral_baseline.hpp). Each model carries the
// preprocessing it was trained with (frame filters, decimation, window length and stride,
// centring, normalisation), so that eval and classify window as training did; and model
// selection on the validation split only (`--model auto`).
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tactile/classify/classifier.hpp"
#include "tactile/classify/preprocess.hpp"
#include "tactile/classify/spectral_baseline.hpp"

namespace tactile::classify {

enum class ModelKind { Lstm, Cnn, Spectral };
const char* to_string(ModelKind kind);
// "lstm", "cnn", "spectral"; throws InputError(where, ...) otherwise.
ModelKind parse_model_kind(const std::string& name, const std::string& where);

// Everything that decides a trained model: the model kind and its sizes, the
// preprocessing (window length and stride count decimated frames) and, for the networks,
// augmentation and training.
struct Recipe {
  ModelKind kind = ModelKind::Spectral;
  PreprocessOptions preprocess;
  // Networks only.
  ClassifierArchitecture architecture;  // type follows `kind`
  TrainOptions train;
  AugmentOptions augment;
  // Spectral only.
  SpectralFeatureOptions features;
  LogisticRegressionOptions logistic;
};
// One line: kind, decimation, window, stride, centring, normalisation (and sizes).
std::string describe(const Recipe& recipe);

class TextureModel {
 public:
  ModelKind kind() const;
  const std::vector<std::string>& channels() const;
  const std::vector<std::string>& classes() const;
  // The training preprocessing; window.length / window.stride are the model's.
  const PreprocessOptions& preprocess() const;
  // The network (LSTM or CNN); throws InputError("model", ...) for a spectral model.
  const TextureClassifier& network() const;
  TextureClassifier& network();

  // Windows x classes, for windows cut with preprocess() (or another stride). Throws
  // InputError for other channels or another window length.
  Eigen::MatrixXf probabilities(const WindowSet& windows, Head head = Head::Plain) const;
  std::vector<int> predict(const WindowSet& windows, Head head = Head::Plain) const;
  double loss(const WindowSet& windows, Head head = Head::Plain) const;  // NaN: no label
  // Trainable parameters of the plain head: the network's, or the logistic regression's
  // weights and biases (the feature z-score is fitted, not trained).
  std::int64_t parameter_count() const;
  void require_compatible(const std::vector<std::string>& channels,
                          const std::vector<std::string>& classes, const std::string& where) const;

  // DIR/model.json (+ weights.pt for a network) and DIR/preprocess.json.
  void save(const std::string& dir) const;
  // Reads either kind; a folder written before the spectral model and the stored windows
  // (no window / stride in preprocess.json) gets the network's window length and a stride
  // of a quarter of it. Throws InputError naming the file at fault.
  static TextureModel load(const std::string& dir);

  struct Impl;
  explicit TextureModel(std::shared_ptr<Impl> impl);

 private:
  std::shared_ptr<Impl> impl_;
};

struct TrainedModel {
  TextureModel model;
  Recipe recipe;
  std::size_t train_windows = 0;  // before augmentation
  std::size_t val_windows = 0;
  double val_accuracy = 0.0;  // NaN without validation windows
  double val_loss = 0.0;
  std::int64_t parameters = 0;  // TextureModel::parameter_count()
  TrainingHistory history;      // networks only
  double seconds = 0.0;
};

// Trains one recipe on the `train` recordings (indices into the data set), early stopping
// and scoring on `val` (may be empty). The z-score is fitted on the training windows.
// Recordings shorter than a window are skipped (skip_short); a class without training
// windows is fine, no training window at all is an InputError.
TrainedModel train_texture_model(const Dataset& dataset, const std::vector<int>& train,
                                 const std::vector<int>& val, const Recipe& recipe);

// The candidate grid of `--model auto` (doc/texture.md): window spans (raw frames),
// decimations, centring and normalisations per model kind. Candidates whose window span
// exceeds the shortest usable recording among `recordings` are left out (lengths only,
// no labels or scores).
struct AutoGrid {
  std::vector<ModelKind> kinds = {ModelKind::Spectral, ModelKind::Cnn, ModelKind::Lstm};
  std::vector<int> spans = {64, 128};  // raw frames per window
  std::vector<int> decimations = {1, 4};
  std::vector<bool> centring = {false, true};
  std::vector<Normalization> spectral_normalizations = {
      Normalization::Global, Normalization::Recording, Normalization::Window};
  std::vector<Normalization> network_normalizations = {Normalization::Global,
                                                       Normalization::Window};
  std::vector<int> lstm_decimations = {4};  // the LSTM's steps cost most: decimated only
  int strides_per_window = 8;               // stride = max(1, window / this)
  // Pinned by the caller (0: part of the grid): a window length in decimated frames
  // (replaces `spans`), a stride.
  int window = 0;
  int stride = 0;
  // Networks: at most this many epochs and at least this early-stopping min delta (a
  // validation loss near 0 creeps down by 1e-6 per epoch and patience never ends).
  int max_epochs = 60;
  double min_delta = 1e-4;
};
std::vector<Recipe> auto_candidates(const Dataset& dataset, const std::vector<int>& recordings,
                                    const AutoGrid& grid, const Recipe& base);

// How `--model auto` chooses among the trained candidates (doc/texture.md, "The selection rule").
enum class SelectionRule {
  // Breiman's one-standard-error rule with parsimony (Breiman et al. 1984, CART, 3.4.3;
  // Hastie et al., ESL 2nd ed., 7.10): of the candidates whose validation top-1 is no
  // more than one standard error below the best, the one with the fewest trainable
  // parameters; then the lower validation loss; then the earlier candidate.
  OneStandardErrorParsimony,
  // The highest validation top-1; ties: the lower validation loss, then the earlier one
  // (the rule of issue 16's first round, kept for comparison).
  BestThenLoss,
};
const char* to_string(SelectionRule rule);
// "one-se" or "loss"; throws InputError(where, ...) otherwise.
SelectionRule parse_selection_rule(const std::string& name, const std::string& where);

// The standard error of a candidate's validation top-1. Overlapping windows are not
// independent: the count is that of non-overlapping windows (windows x stride / length,
// at least 1), and the accuracy is smoothed by Laplace's rule of succession, so that a
// perfect score on a few windows still has a non-zero error. NaN without validation.
double validation_standard_error(const TrainedModel& candidate);

// The index of the candidate `rule` keeps; -1 for an empty list. Candidates without a
// validation score rank below every scored one.
int kept_by_rule(const std::vector<TrainedModel>& candidates, SelectionRule rule);

struct Selection {
  TrainedModel kept;
  std::vector<TrainedModel> candidates;  // every candidate, trained, in order
  int kept_index = 0;
  SelectionRule rule = SelectionRule::OneStandardErrorParsimony;
};
// Trains every candidate and keeps the one `rule` chooses. Needs validation recordings
// (InputError("model selection", ...) otherwise). `progress` is called after each.
Selection select_texture_model(const Dataset& dataset, const std::vector<int>& train,
                               const std::vector<int>& val, const std::vector<Recipe>& candidates,
                               const std::function<void(const TrainedModel&)>& progress = {},
                               SelectionRule rule = SelectionRule::OneStandardErrorParsimony);

// The recordings of a split (indices into the data set).
std::vector<int> recordings_in(const Dataset& dataset, Split split);

}  // namespace tactile::classify
