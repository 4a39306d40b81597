#pragma once
// The LSTM texture classifier of Section 4.3.5 and the VAE feature encoder of Sections
// 3.4.1 and 4.3.4 (Figure 4.24), on LibTorch (kept out of this header).
//
// Plain head:   windows -> LSTM(200, sequences) -> LSTM(200) -> dropout 0.2 -> dense ->
//               softmax (the thesis' classifier; trained with cross-entropy and Adam,
//               early stopping on the validation loss).
// Encoder head: the same LSTM layers, frozen, -> the encoder of a VAE trained on their
//               features (its mean, deterministic at inference) -> dropout -> a new dense
//               layer -> softmax; only that layer is trained, then.
// Inputs are raw channel values: the model z-scores them (Eq 4.27) with the statistics it
// was built with (fitted on the training split) and stores them when saved.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactile/classify/preprocess.hpp"

namespace tactile::classify {

// The feature extractor: the thesis' LSTM, or a small 1-D CNN (dilated convolutions and
// a mean over time; doc/texture.md "Models"). Both feed the same dropout + dense head.
enum class NetworkType { Lstm, Cnn };
const char* to_string(NetworkType type);
// "lstm" or "cnn"; throws InputError(where, ...) otherwise.
NetworkType parse_network_type(const std::string& name, const std::string& where);

struct ClassifierArchitecture {
  NetworkType type = NetworkType::Lstm;
  int hidden = 200;      // units per LSTM layer
  int layers = 2;        // stacked LSTM layers; all but the last return sequences
  double dropout = 0.2;  // before the output layer
  // Not in the thesis' text; a bidirectional model gives its 1.3 M parameters
  // (doc/texture.md). Streaming needs a unidirectional model.
  bool bidirectional = false;
  // CNN only: filters per convolution, convolutions (dilations 1, 2, 4, ...), odd width.
  int cnn_channels = 64;
  int cnn_layers = 3;
  int kernel = 5;
};

struct EpochRecord {
  int epoch = 0;  // 1-based
  double train_loss = 0.0;
  double train_accuracy = 0.0;
  double val_loss = 0.0;      // NaN without validation windows
  double val_accuracy = 0.0;  // NaN without validation windows
  double seconds = 0.0;       // wall time of the epoch
};

struct TrainingHistory {
  std::vector<EpochRecord> epochs;
  int best_epoch = 0;  // epoch whose weights were kept
  bool stopped_early = false;
  double seconds = 0.0;
};

struct TrainOptions {
  int max_epochs = 200;
  int batch_size = 32;
  double learning_rate = 1e-3;  // Adam (Keras' default)
  // Early stopping: stop after `patience` epochs without a validation loss below the best
  // minus `min_delta`, and restore the best weights. Without validation windows the
  // training loss is monitored instead.
  int patience = 10;
  double min_delta = 0.0;
  // Rescale each step's gradient to at most this L2 norm over all parameters (0: off, as in
  // Keras' defaults and the thesis). LSTMs trained with Adam at 1e-3 see occasional
  // gradient bursts that throw the loss back to chance level (measured on section-5.5);
  // clipping at 1 is the usual remedy.
  double max_grad_norm = 0.0;
  std::uint64_t seed = 1;  // initialisation, shuffling and dropout
  int threads = 1;         // LibTorch intra-op threads (one is fastest for this size)
  std::function<void(const EpochRecord&)> on_epoch;  // progress, optional
};

struct VaeEpochRecord {
  int epoch = 0;
  double train_loss = 0.0;            // reconstruction + kl_weight * KL, per window
  double train_reconstruction = 0.0;  // squared error summed over features
  double train_kl = 0.0;
  double val_loss = 0.0;  // NaN without validation windows
};

struct EncoderOptions {
  int hidden = 128;        // VAE encoder/decoder hidden units
  int latent = 32;         // latent size = input of the new output layer
  double kl_weight = 1.0;  // weight of the KL term
  int max_epochs = 200;    // VAE epochs (early stopping on the validation VAE loss)
  int patience = 10;
  int batch_size = 32;
  double learning_rate = 1e-3;
  TrainOptions head;  // training of the new output layer (extractor and encoder frozen)
  std::uint64_t seed = 1;
  std::function<void(const VaeEpochRecord&)> on_vae_epoch;
};

struct EncoderHistory {
  std::vector<VaeEpochRecord> vae;
  int vae_best_epoch = 0;
  TrainingHistory head;
};

enum class Head { Plain, Encoder };
const char* to_string(Head head);
// "plain", "encoder" -> Head; throws InputError(where, "unknown head 'X' (valid: plain,
// encoder)").
Head parse_head(const std::string& name, const std::string& where = "--head");
std::vector<std::string> head_names();

struct StreamResult {
  std::int64_t end_frame = 0;     // index of the window's last frame (0-based)
  Eigen::VectorXf probabilities;  // one per class
  int label = 0;                  // argmax
};

class StreamingClassifier;

class TextureClassifier {
 public:
  // A new, untrained model. Throws InputError("model", ...) for no channels, fewer than
  // two classes, statistics for other channels, or a non-positive size.
  TextureClassifier(std::vector<std::string> channels, std::vector<std::string> classes,
                    ChannelStats stats, int window_length, const ClassifierArchitecture& arch = {},
                    std::uint64_t seed = 1);
  TextureClassifier(TextureClassifier&&) noexcept;
  TextureClassifier& operator=(TextureClassifier&&) noexcept;
  ~TextureClassifier();

  const std::vector<std::string>& channels() const;
  const std::vector<std::string>& classes() const;
  const ChannelStats& stats() const;
  int window_length() const;
  const ClassifierArchitecture& architecture() const;
  bool has_encoder() const;

  // Trainable parameters on the path of `head` (LibTorch's count: two bias vectors per
  // LSTM gate set; see keras_parameter_count for the thesis' tool).
  std::int64_t parameter_count(Head head = Head::Plain) const;

  // Trains the plain head and the LSTM layers (Section 4.3.5). Throws InputError for
  // windows whose channels differ from the model's, an unlabelled training window, a label
  // outside the class list, or no training windows.
  TrainingHistory train(const WindowSet& train, const WindowSet& val, const TrainOptions& options);

  // Figure 4.24: freezes the LSTM layers, trains a VAE on their features, then a new output
  // layer on the VAE encoder's mean. Needs a trained plain head first (InputError if the
  // model was never trained). Same input errors as train().
  EncoderHistory train_encoder(const WindowSet& train, const WindowSet& val,
                               const EncoderOptions& options);

  // Class probabilities, windows x classes. Throws InputError for other channels, or for
  // Head::Encoder without a trained encoder.
  Eigen::MatrixXf probabilities(const WindowSet& windows, Head head = Head::Plain) const;
  std::vector<int> predict(const WindowSet& windows, Head head = Head::Plain) const;
  // Mean cross-entropy over the labelled windows (NaN when none is labelled).
  double loss(const WindowSet& windows, Head head = Head::Plain) const;

  // Streaming inference over frames (see StreamingClassifier); `stride` frames between
  // window ends. Throws InputError for a CNN or a bidirectional model, a stride < 1, a stride
  // longer than the window or one that does not divide it, or Head::Encoder untrained.
  StreamingClassifier streaming(int stride, Head head = Head::Plain) const;

  // DIR/model.json (channels, classes, z-score statistics, architecture, window length)
  // and DIR/weights.pt (torch::save of the modules). Creates DIR; atomic per file.
  void save(const std::string& dir) const;
  // Throws InputError(DIR/model.json, ...) for a missing or malformed file and
  // InputError(DIR/weights.pt, ...) for weights that do not fit the description.
  static TextureClassifier load(const std::string& dir);

  // Throws InputError(where, ...) when this model was trained for other channels (count or
  // names) or another class list.
  void require_compatible(const std::vector<std::string>& channels,
                          const std::vector<std::string>& classes, const std::string& where) const;

  struct Impl;

 private:
  explicit TextureClassifier(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

// Real-time inference at the sensor's rate: keeps the LSTM states and advances them by one
// frame per push. It runs length/stride staggered states so that a window of `length`
// frames ends every `stride` frames, each from a zero state, exactly as windowed inference
// over windows starting at 0, stride, 2·stride, ... (cost per frame: length/stride LSTM
// steps, batched). Frames are raw channel values in the model's channel order.
class StreamingClassifier {
 public:
  StreamingClassifier(StreamingClassifier&&) noexcept;
  StreamingClassifier& operator=(StreamingClassifier&&) noexcept;
  ~StreamingClassifier();

  // One frame; returns the window's result when a window ends at this frame. Throws
  // InputError("stream", ...) for a frame of the wrong size or with a non-finite value.
  std::optional<StreamResult> push(const Eigen::VectorXd& frame);
  void reset();
  std::int64_t frames() const;

  struct Impl;

 private:
  friend class TextureClassifier;
  explicit StreamingClassifier(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Parameter counts of the architecture, by formula, for a given input and class count.
// keras = true counts one bias vector per LSTM gate set (Keras), false two (LibTorch/cuDNN).
std::int64_t lstm_classifier_parameter_count(int inputs, int classes,
                                             const ClassifierArchitecture& arch, bool keras);

}  // namespace tactile::classify
