#pragma once
// Texture classification one frame at a time: what `tactile texture classify --stdin` and
// the live sliding node (tactile_sliding_node, doc/ros.md) run. Each frame passes the
// model's frame filters exactly as its windowed path does (usable_frames: the joint-speed
// filter on central differences, which needs the next frame, so a frame is decided one
// frame late; and the barometer range), usable frames are block-averaged by the model's
// decimation and advance its LSTM, and every completed window gives the class
// probabilities. So a recording streamed through it gives the windows of `tactile texture
// classify --recording` with the same stride.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tactile/classify/classifier.hpp"
#include "tactile/classify/texture_model.hpp"

namespace tactile::classify {

struct TextureStreamResult {
  std::int64_t first_frame = 0;  // the window's first and last usable (undecimated) frame
  std::int64_t last_frame = 0;
  double t_end = 0.0;             // time of the last one
  Eigen::VectorXf probabilities;  // one per class
  int label = 0;                  // argmax
};

// The window lines of `tactile texture classify` (doc/texture.md): the header
// `first_frame,last_frame,t_end,label,p_<class>...` and one line per window, the label
// being the class of highest probability.
std::string texture_window_header(const std::vector<std::string>& classes);
std::string texture_window_line(std::int64_t first_frame, std::int64_t last_frame, double t_end,
                                const Eigen::VectorXf& probabilities,
                                const std::vector<std::string>& classes);

class TextureStream {
 public:
  // `columns`: the names of a frame's values in order (e.g. a series CSV's header without
  // t); they must hold the model's channels. stride <= 0: the model's. Throws
  // InputError(model_where, ...) for a model that cannot stream (not an LSTM, centred
  // windows, a normalisation that needs the whole window) and InputError(frames_where, "no
  // column 'X'") for a channel missing from `columns`.
  TextureStream(const TextureModel& model, const std::vector<std::string>& columns,
                const std::string& model_where, const std::string& frames_where, int stride = 0,
                Head head = Head::Plain);

  // One frame at time t (s, increasing): returns the window that the frame decided one
  // frame ago completes, if any. Throws InputError("stream", ...) for a frame of the wrong
  // size, a non-finite value or a time that does not increase.
  std::optional<TextureStreamResult> push(double t, const Eigen::VectorXd& values);
  // The end of the recording: decides the last frame (one-sided speed).
  std::optional<TextureStreamResult> finish();

  const std::vector<std::string>& classes() const { return model_.classes(); }
  std::int64_t usable_frames() const { return used_; }

 private:
  struct Frame {
    double t = 0.0;
    Eigen::VectorXd values;
  };
  std::optional<TextureStreamResult> decide(const Frame& frame, double joint_speed);
  double speed(const Frame& a, const Frame& b) const;

  TextureModel model_;
  StreamingClassifier stream_;
  std::vector<int> channel_columns_;
  int baro_column_ = -1;
  int joint_columns_[4] = {-1, -1, -1, -1};
  bool motion_filter_ = false;
  std::size_t size_ = 0;
  std::optional<Frame> previous_, pending_;
  Eigen::VectorXd block_;
  std::int64_t used_ = 0;
};

}  // namespace tactile::classify
