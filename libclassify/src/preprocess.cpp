#include "tactile/classify/preprocess.hpp"

#include <algorithm>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

constexpr double kMinStddev = 1e-12;

// Fastest joint speed (rad/s) at each frame, central differences (one-sided at the ends).
Eigen::VectorXd joint_speed(const Series& s, const int joint_columns[4]) {
  const Eigen::Index n = s.frames();
  Eigen::VectorXd speed(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index a = std::max<Eigen::Index>(i - 1, 0);
    const Eigen::Index b = std::min<Eigen::Index>(i + 1, n - 1);
    double fastest = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double dq = s.values(b, joint_columns[k]) - s.values(a, joint_columns[k]);
      fastest = std::max(fastest, std::abs(dq / (s.t[b] - s.t[a])));
    }
    speed[i] = fastest;
  }
  return speed;
}

std::vector<int> recordings_of(const Dataset& d, Split split) {
  std::vector<int> out;
  for (std::size_t i = 0; i < d.manifest.recordings.size(); ++i)
    if (d.manifest.recordings[i].split == split) out.push_back(static_cast<int>(i));
  return out;
}

int class_index(const std::vector<std::string>& classes, const std::string& label) {
  if (label.empty()) return -1;
  const auto it = std::find(classes.begin(), classes.end(), label);
  return it == classes.end() ? -1 : static_cast<int>(it - classes.begin());
}

void check_preprocess_options(const PreprocessOptions& o) {
  if (o.window.length < 1)
    throw InputError("windows", "the window length must be at least 1 frame");
  if (o.window.stride < 1) throw InputError("windows", "the stride must be at least 1 frame");
  if (o.decimation < 1) throw InputError("decimation", "the factor must be at least 1");
}

// The usable values of a series, decimated as the options ask (frames x channels).
Eigen::MatrixXd window_input(const Series& s, const std::vector<std::string>& channels,
                             const PreprocessOptions& o) {
  return decimate(usable_values(s, channels, o.filter), o.decimation);
}

// Appends the windows of one block of usable values (frames x channels); with `center`
// each window's own channel means are subtracted.
void append_windows(WindowSet& out, const Eigen::MatrixXd& values, int label,
                    const std::string& execution, int recording, int stride, bool center) {
  const std::size_t count =
      window_count(static_cast<std::size_t>(values.rows()), out.length, stride);
  for (std::size_t w = 0; w < count; ++w) {
    const auto first = static_cast<Eigen::Index>(w * static_cast<std::size_t>(stride));
    const auto frames = values.middleRows(first, out.length);
    const Eigen::RowVectorXd level = center ? Eigen::RowVectorXd(frames.colwise().mean())
                                            : Eigen::RowVectorXd::Zero(values.cols());
    for (Eigen::Index f = 0; f < out.length; ++f)
      for (Eigen::Index c = 0; c < values.cols(); ++c)
        out.values.push_back(static_cast<float>(frames(f, c) - level[c]));
    out.labels.push_back(label);
    out.execution.push_back(execution);
    out.recording.push_back(recording);
  }
}

}  // namespace

Eigen::MatrixXd decimate(const Eigen::MatrixXd& frames, int factor) {
  if (factor < 1) throw InputError("decimation", "the factor must be at least 1");
  if (factor == 1) return frames;
  const Eigen::Index rows = frames.rows() / factor;
  Eigen::MatrixXd out(rows, frames.cols());
  for (Eigen::Index i = 0; i < rows; ++i)
    out.row(i) = frames.middleRows(i * factor, factor).colwise().mean();
  return out;
}

std::size_t window_count(std::size_t frames, int length, int stride) {
  if (length < 1 || stride < 1 || frames < static_cast<std::size_t>(length)) return 0;
  return (frames - static_cast<std::size_t>(length)) / static_cast<std::size_t>(stride) + 1;
}

std::vector<bool> usable_frames(const Series& s, const FrameFilterOptions& o) {
  const Eigen::Index n = s.frames();
  std::vector<bool> keep(static_cast<std::size_t>(n), true);
  const int joints[4] = {s.find("j1"), s.find("j2"), s.find("j3"), s.find("j4")};
  const bool has_joints = std::all_of(joints, joints + 4, [](int j) { return j >= 0; });
  if (o.motion_only && has_joints) {
    if (n < 2) throw InputError(s.name, "the motion filter needs at least 2 frames");
    const Eigen::VectorXd speed = joint_speed(s, joints);
    for (Eigen::Index i = 0; i < n; ++i)
      if (speed[i] < o.min_joint_speed) keep[static_cast<std::size_t>(i)] = false;
  }
  const int baro = s.find(o.baro_channel);
  if (o.baro_range && baro >= 0) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double b = s.values(i, baro);
      if (b > o.baro_max || b < o.baro_min) keep[static_cast<std::size_t>(i)] = false;
    }
  }
  return keep;
}

Eigen::MatrixXd usable_values(const Series& s, const std::vector<std::string>& channels,
                              const FrameFilterOptions& o) {
  std::vector<int> columns;
  for (const std::string& c : channels) columns.push_back(s.index(c));
  const std::vector<bool> keep = usable_frames(s, o);
  const auto kept = static_cast<Eigen::Index>(std::count(keep.begin(), keep.end(), true));
  Eigen::MatrixXd out(kept, static_cast<Eigen::Index>(columns.size()));
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < s.frames(); ++i) {
    if (!keep[static_cast<std::size_t>(i)]) continue;
    for (std::size_t c = 0; c < columns.size(); ++c)
      out(row, static_cast<Eigen::Index>(c)) = s.values(i, columns[c]);
    ++row;
  }
  return out;
}

ChannelStats fit_channel_stats(const Dataset& d, const std::vector<int>& recordings,
                               const FrameFilterOptions& o) {
  const std::vector<std::string>& channels = d.manifest.channels;
  const auto k = static_cast<Eigen::Index>(channels.size());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(k);
  double count = 0.0;
  // Two passes (mean, then squared deviations) for accuracy on large offsets, e.g.
  // fabricslide's proximity channel near 52000.
  std::vector<Eigen::MatrixXd> blocks;
  for (int r : recordings)
    blocks.push_back(usable_values(d.recordings.at(static_cast<std::size_t>(r)), channels, o));
  for (const Eigen::MatrixXd& b : blocks) {
    sum += b.colwise().sum().transpose();
    count += static_cast<double>(b.rows());
  }
  if (count == 0.0) throw InputError("data set", "no usable training frames to fit the z-score on");
  const Eigen::VectorXd mean = sum / count;
  for (const Eigen::MatrixXd& b : blocks)
    sum_sq +=
        (b.rowwise() - mean.transpose()).array().square().colwise().sum().matrix().transpose();
  ChannelStats stats;
  stats.channels = channels;
  stats.mean = mean;
  stats.stddev = (sum_sq / count).cwiseSqrt();
  for (Eigen::Index c = 0; c < k; ++c)
    if (!(stats.stddev[c] >= kMinStddev)) stats.stddev[c] = 1.0;
  return stats;
}

ChannelStats fit_channel_stats(const WindowSet& w) {
  const std::size_t k = w.channel_count();
  if (w.values.empty() || k == 0) throw InputError("windows", "no windows to fit the z-score on");
  const auto n = static_cast<Eigen::Index>(w.values.size() / k);
  // Frames x channels view of all windows' frames, in double for the two-pass fit.
  const Eigen::MatrixXd frames =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          w.values.data(), n, static_cast<Eigen::Index>(k))
          .cast<double>();
  ChannelStats stats;
  stats.channels = w.channels;
  stats.mean = frames.colwise().mean().transpose();
  stats.stddev = ((frames.rowwise() - stats.mean.transpose()).array().square().colwise().sum() /
                  static_cast<double>(n))
                     .sqrt()
                     .matrix()
                     .transpose();
  for (std::size_t c = 0; c < k; ++c) {
    const auto i = static_cast<Eigen::Index>(c);
    if (!(stats.stddev[i] >= kMinStddev)) stats.stddev[i] = 1.0;
  }
  return stats;
}

ChannelStats fit_channel_stats(const Dataset& d, Split split, const FrameFilterOptions& o) {
  return fit_channel_stats(d, recordings_of(d, split), o);
}

void zscore(WindowSet& w, const ChannelStats& stats) {
  if (w.channels != stats.channels)
    throw InputError("z-score", "the windows' channels differ from the statistics' channels");
  const std::size_t k = w.channels.size();
  for (std::size_t i = 0; i < w.values.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i % k);
    w.values[i] = static_cast<float>((w.values[i] - stats.mean[c]) / stats.stddev[c]);
  }
}

WindowSet make_windows(const Dataset& d, const std::vector<int>& recordings,
                       const PreprocessOptions& o) {
  check_preprocess_options(o);
  WindowSet out;
  out.length = o.window.length;
  out.channels = d.manifest.channels;
  out.classes = d.manifest.classes;
  for (int r : recordings) {
    const DatasetEntry& entry = d.manifest.recordings.at(static_cast<std::size_t>(r));
    const Series& s = d.recordings.at(static_cast<std::size_t>(r));
    const Eigen::MatrixXd values = window_input(s, out.channels, o);
    if (values.rows() < o.window.length) {
      if (o.window.skip_short) {
        out.skipped.push_back(entry.file);
        continue;
      }
      throw InputError(s.name, std::to_string(values.rows()) + " usable frames, fewer than the " +
                                   std::to_string(o.window.length) + " of a window");
    }
    append_windows(out, values, class_index(out.classes, entry.label), execution_of(entry), r,
                   o.window.stride, o.window.center);
  }
  return out;
}

WindowSet make_windows(const Dataset& d, Split split, const PreprocessOptions& o) {
  return make_windows(d, recordings_of(d, split), o);
}

WindowSet make_windows(const Series& s, const std::vector<std::string>& channels,
                       const PreprocessOptions& o) {
  check_preprocess_options(o);
  WindowSet out;
  out.length = o.window.length;
  out.channels = channels;
  const Eigen::MatrixXd values = window_input(s, channels, o);
  if (values.rows() < o.window.length) {
    throw InputError(s.name, std::to_string(values.rows()) + " usable frames, fewer than the " +
                                 std::to_string(o.window.length) + " of a window");
  }
  append_windows(out, values, -1, s.name, 0, o.window.stride, o.window.center);
  return out;
}

}  // namespace tactile::classify
