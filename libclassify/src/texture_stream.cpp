#include "tactile/classify/texture_stream.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

int column_of(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

// The checks of a model that can classify frames as they come.
const TextureModel& streamable(const TextureModel& model, const std::string& where) {
  const PreprocessOptions& p = model.preprocess();
  if (p.window.center)
    throw InputError(where,
                     "the model was trained on centred windows, which need the window's mean "
                     "before its first frame: classify a --recording instead of --stdin");
  if (p.window.normalization != Normalization::Global)
    throw InputError(where, std::string("the model was trained with ") +
                                to_string(p.window.normalization) +
                                " normalisation, which needs the whole window or recording: "
                                "classify a --recording instead of --stdin");
  if (model.kind() != ModelKind::Lstm)
    throw InputError(where, std::string("--stdin streams through an LSTM; this model is ") +
                                to_string(model.kind()) + ": classify a --recording instead");
  return model;
}

}  // namespace

std::string texture_window_header(const std::vector<std::string>& classes) {
  std::string h = "first_frame,last_frame,t_end,label";
  for (const std::string& c : classes) h += ",p_" + c;
  return h;
}

std::string texture_window_line(std::int64_t first_frame, std::int64_t last_frame, double t_end,
                                const Eigen::VectorXf& probabilities,
                                const std::vector<std::string>& classes) {
  Eigen::Index best = 0;
  probabilities.maxCoeff(&best);
  std::ostringstream line;
  line << first_frame << ',' << last_frame << ',' << t_end << ','
       << classes[static_cast<std::size_t>(best)];
  for (Eigen::Index k = 0; k < probabilities.size(); ++k) line << ',' << probabilities[k];
  return line.str();
}

TextureStream::TextureStream(const TextureModel& model, const std::vector<std::string>& columns,
                             const std::string& model_where, const std::string& frames_where,
                             int stride, Head head)
    : model_(streamable(model, model_where)),
      stream_(
          model_.network().streaming(stride > 0 ? stride : model.preprocess().window.stride, head)),
      size_(columns.size()) {
  for (const std::string& c : model_.network().channels()) {
    const int k = column_of(columns, c);
    if (k < 0) throw InputError(frames_where, "no column '" + c + "'");
    channel_columns_.push_back(k);
  }
  const FrameFilterOptions& filter = model_.preprocess().filter;
  if (filter.baro_range) baro_column_ = column_of(columns, filter.baro_channel);
  bool joints = true;
  for (int k = 0; k < 4; ++k) {
    joint_columns_[k] = column_of(columns, "j" + std::to_string(k + 1));
    joints = joints && joint_columns_[k] >= 0;
  }
  motion_filter_ = filter.motion_only && joints;
  block_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(channel_columns_.size()));
}

double TextureStream::speed(const Frame& a, const Frame& b) const {
  double fastest = 0.0;
  for (int k : joint_columns_) {
    fastest = std::max(fastest, std::abs((b.values[k] - a.values[k]) / (b.t - a.t)));
  }
  return fastest;
}

std::optional<TextureStreamResult> TextureStream::push(double t, const Eigen::VectorXd& values) {
  if (values.size() != static_cast<Eigen::Index>(size_)) {
    throw InputError("stream", "a frame of " + std::to_string(values.size()) +
                                   " values, expected " + std::to_string(size_));
  }
  if (!std::isfinite(t) || !values.allFinite()) throw InputError("stream", "a non-finite value");
  if (pending_ && !(t > pending_->t)) throw InputError("stream", "time stamps must increase");
  Frame frame{t, values};
  std::optional<TextureStreamResult> out;
  if (pending_) {
    // The pending frame's central difference (one-sided at the first frame).
    const double v = motion_filter_ ? speed(previous_ ? *previous_ : *pending_, frame) : 0.0;
    out = decide(*pending_, v);
  }
  previous_ = std::move(pending_);
  pending_ = std::move(frame);
  return out;
}

std::optional<TextureStreamResult> TextureStream::finish() {
  if (!pending_) return std::nullopt;
  std::optional<TextureStreamResult> out;
  // One-sided at the last frame; a single frame has no speed (the windowed path refuses it).
  if (!motion_filter_ || previous_) {
    out = decide(*pending_, motion_filter_ ? speed(*previous_, *pending_) : 0.0);
  }
  previous_.reset();
  pending_.reset();
  return out;
}

std::optional<TextureStreamResult> TextureStream::decide(const Frame& frame, double joint_speed) {
  const PreprocessOptions& p = model_.preprocess();
  if (motion_filter_ && joint_speed < p.filter.min_joint_speed) return std::nullopt;
  if (baro_column_ >= 0) {
    const double b = frame.values[baro_column_];
    if (b > p.filter.baro_max || b < p.filter.baro_min) return std::nullopt;
  }
  for (std::size_t k = 0; k < channel_columns_.size(); ++k)
    block_[static_cast<Eigen::Index>(k)] += frame.values[channel_columns_[k]];
  ++used_;
  if (used_ % p.decimation != 0) return std::nullopt;  // the block mean of `decimation` frames
  const Eigen::VectorXd mean = block_ / static_cast<double>(p.decimation);
  block_.setZero();
  const std::optional<StreamResult> r = stream_.push(mean);
  if (!r) return std::nullopt;
  TextureStreamResult out;
  out.first_frame = used_ - std::int64_t{model_.network().window_length()} * p.decimation;
  out.last_frame = used_ - 1;
  out.t_end = frame.t;
  out.probabilities = r->probabilities;
  out.label = r->label;
  return out;
}

}  // namespace tactile::classify
