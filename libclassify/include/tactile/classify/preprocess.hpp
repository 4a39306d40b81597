#pragma once
// Preprocessing of Section 4.3.3: keep the frames recorded during the arm's motion and in
// the working range of the barometer, z-score each channel (Eq 4.27) with statistics fitted
// on the training split only, and cut the kept frames of each recording into windows.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tactile/classify/dataset.hpp"

namespace tactile::classify {

struct FrameFilterOptions {
  // Motion: a frame is kept when the fastest joint moves at least `min_joint_speed` (rad/s,
  // central differences of j1..j4). Applied only when the series has j1..j4.
  bool motion_only = true;
  double min_joint_speed = 0.01;
  // Barometer: keep frames with baro_min <= baro <= baro_max (counts). The thesis keeps
  // baro <= 350; baro_min = -inf keeps its condition literally. Applied only when the
  // series has a channel named `baro_channel`.
  bool baro_range = true;
  std::string baro_channel = "baro";
  double baro_max = 350.0;
  double baro_min = -std::numeric_limits<double>::infinity();
};

// One flag per frame: true = usable. Throws InputError(series.name, ...) for a series
// with fewer than 2 frames when the motion filter applies.
std::vector<bool> usable_frames(const Series& series, const FrameFilterOptions& options);

// Per-channel mean and standard deviation (Eq 4.27), fitted on training frames only.
struct ChannelStats {
  std::vector<std::string> channels;
  Eigen::VectorXd mean;
  Eigen::VectorXd stddev;  // population std; channels with std < 1e-12 get 1 (no scaling)
};

// How the values are scaled before the model's own z-score (doc/texture.md, "Model
// selection"): Global = the model's z-score alone (Eq 4.27, statistics of the training
// data); Recording = each recording (or split-within block) is z-scored with its own
// usable frames' per-channel mean and std first; Window = each window is z-scored with its
// own per-channel mean and std (level and amplitude gone, shape kept).
enum class Normalization { Global, Recording, Window };
const char* to_string(Normalization n);
// "global", "recording", "window"; throws InputError(where, ...) otherwise.
Normalization parse_normalization(const std::string& text, const std::string& where);

struct WindowOptions {
  int length = 200;  // frames per window (thesis: 200 at 120 Hz)
  int stride = 50;   // frames between window starts
  // A recording with fewer usable frames than `length` is an InputError, or is skipped
  // (and listed in WindowSet::skipped) when this is true.
  bool skip_short = false;
  // Subtract each window's own per-channel mean from its frames, so that a window keeps its
  // shape and amplitude but loses its level (for data whose level drifts with nuisance
  // conditions such as speed or force; fabricslide, doc/texture.md). Off in the thesis'
  // protocol. The z-score should then be fitted on centred windows (fit_channel_stats of a
  // WindowSet). TextureClassifier does not store this flag (`tactile texture train` keeps it
  // in the model's preprocess.json): windows given to a model must be made with the same
  // options (streaming inference does not centre).
  bool center = false;
  Normalization normalization = Normalization::Global;
};

struct PreprocessOptions {
  FrameFilterOptions filter;
  WindowOptions window;
  // Decimation of the usable frames before windowing: each output frame is the mean of
  // `decimation` consecutive usable frames (a boxcar low-pass, first null at rate /
  // decimation, against aliasing), a remainder of fewer frames at the end is dropped. The
  // window length and stride then count decimated frames. 1 = off (the thesis' protocol).
  int decimation = 1;
};

// MODEL_DIR/preprocess.json: what `tactile texture train` did to the recordings before the
// model (frame filters, decimation, window length and stride, centring, normalisation),
// so that whoever classifies with the model does the same. A folder without the file (a
// model saved by TextureClassifier::save alone) gives the defaults; a file written before
// decimation, centring, normalisation, window and stride were stored lacks those keys:
// decimation 1, not centred, global normalisation, and window length / stride 0 (= not
// stored: the caller uses the model's window length and stored_stride_or_default).
// Throws InputError(path, "malformed: ...") for a file that is not the expected JSON, and
// for a decimation below 1.
PreprocessOptions read_preprocess_file(const std::string& model_dir);
// The training stride stored in `p` (read_preprocess_file), or, for a folder written
// before strides were stored, a quarter of the window length (the thesis' 200 / 50), at
// least 1.
int stored_stride_or_default(const PreprocessOptions& p, int window_length);
// Writes MODEL_DIR/preprocess.json (atomically; the folder must exist). Throws
// tactile::Error when the file cannot be written.
void write_preprocess_file(const std::string& model_dir, const PreprocessOptions& options);

// Block means of `factor` consecutive rows (frames x channels): row i of the result is the
// mean of rows i*factor .. i*factor+factor-1; floor(rows / factor) rows. Throws
// InputError("decimation", ...) for factor < 1.
Eigen::MatrixXd decimate(const Eigen::MatrixXd& frames, int factor);

// Windows of raw (un-normalised) channel values, ready for a classifier: window i holds
// `length` consecutive usable frames of one recording (filtered frames are dropped and the
// kept ones joined, as the thesis filters the table before cutting samples).
struct WindowSet {
  int length = 0;
  std::vector<std::string> channels;
  std::vector<std::string> classes;
  std::vector<float> values;           // windows x length x channels, row-major
  std::vector<int> labels;             // class index per window; -1 = unlabelled
  std::vector<std::string> execution;  // execution id per window
  std::vector<int> recording;          // index into the data set per window
  std::vector<std::string> skipped;    // recordings too short (skip_short only)

  std::size_t size() const { return labels.size(); }
  std::size_t channel_count() const { return channels.size(); }
  const float* window(std::size_t i) const {
    return values.data() + i * static_cast<std::size_t>(length) * channels.size();
  }
};

// The usable frames of a series, restricted to `channels` in that order (frames x
// channels). Throws InputError(series.name, "no channel 'X'") for a missing channel.
Eigen::MatrixXd usable_values(const Series& series, const std::vector<std::string>& channels,
                              const FrameFilterOptions& options);

// Fits the statistics on the usable frames of the recordings of `split` only. Throws
// InputError("data set", ...) when that split has no usable frames.
ChannelStats fit_channel_stats(const Dataset& dataset, Split split,
                               const FrameFilterOptions& options);

// Same on a subset of recordings (indices into dataset.recordings).
ChannelStats fit_channel_stats(const Dataset& dataset, const std::vector<int>& recordings,
                               const FrameFilterOptions& options);

// Same on the frames of a window set (every frame of every window, so overlapping windows
// weight the frames they share; for centred or decimated windows, whose values are not the
// recordings'). Throws InputError("windows", ...) for an empty set.
ChannelStats fit_channel_stats(const WindowSet& windows);

// Eq 4.27 in place on raw windows (values -> (values - mean) / std). Throws InputError when
// the channels differ from the statistics'.
void zscore(WindowSet& windows, const ChannelStats& stats);

// Windows of the recordings of one split. Throws InputError for: a window length < 1, a
// stride < 1, a decimation < 1, a recording (named) with fewer usable (decimated) frames
// than the window length (unless skip_short) or without a manifest channel.
WindowSet make_windows(const Dataset& dataset, Split split, const PreprocessOptions& options);

// Windows of the given recordings (indices into dataset.recordings), any split.
WindowSet make_windows(const Dataset& dataset, const std::vector<int>& recordings,
                       const PreprocessOptions& options);

// Windows of one series (labels -1); `channels` picks its inputs.
WindowSet make_windows(const Series& series, const std::vector<std::string>& channels,
                       const PreprocessOptions& options);

// Training-window augmentation (doc/texture.md, "Augmentation"): each copy of a window is
// read from a random crop of it (a share in [1 - crop, 1] of its length at a random
// offset), through a smooth time-warp u -> u + a sin(pi u) / pi with |a| <= warp, resampled
// to the window length by linear interpolation, and scaled per channel by exp(g), g
// normal with std `gain` (around the window's channel mean, so the level is kept).
struct AugmentOptions {
  int copies = 0;     // augmented copies per window added to the set (0: off)
  double crop = 0.2;  // largest share of the window cut away
  double warp = 0.2;  // largest warp amplitude a (< 1 keeps the warp monotone)
  double gain = 0.1;  // std of the log gain per channel
  std::uint64_t seed = 1;
};

// `windows` followed by `copies` augmented copies of each of its windows (labels,
// executions and recordings copied). Throws InputError("augmentation", ...) for negative
// copies or shares outside [0, 1).
WindowSet augment_windows(const WindowSet& windows, const AugmentOptions& options);

// Number of windows a run of `frames` usable frames gives: 0 when frames < length, else
// (frames - length) / stride + 1.
std::size_t window_count(std::size_t frames, int length, int stride);

}  // namespace tactile::classify
