#include "tactile/classify/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

constexpr double kMinStddev = 1e-12;
constexpr double kPi = 3.14159265358979323846;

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

// Per-column z-score of a block in place (std < kMinStddev: no scaling).
void zscore_columns(Eigen::MatrixXd& values) {
  if (values.rows() == 0) return;
  const Eigen::RowVectorXd mean = values.colwise().mean();
  values.rowwise() -= mean;
  for (Eigen::Index c = 0; c < values.cols(); ++c) {
    const double sd = std::sqrt(values.col(c).squaredNorm() / static_cast<double>(values.rows()));
    if (sd >= kMinStddev) values.col(c) /= sd;
  }
}

// The usable values of a series, decimated (and z-scored per recording) as the options ask
// (frames x channels).
Eigen::MatrixXd window_input(const Series& s, const std::vector<std::string>& channels,
                             const PreprocessOptions& o) {
  Eigen::MatrixXd values = decimate(usable_values(s, channels, o.filter), o.decimation);
  if (o.window.normalization == Normalization::Recording) zscore_columns(values);
  return values;
}

// Appends the windows of one block of usable values (frames x channels); with `center`
// each window's own channel means are subtracted.
void append_windows(WindowSet& out, const Eigen::MatrixXd& values, int label,
                    const std::string& execution, int recording, int stride, bool center,
                    bool per_window) {
  const std::size_t count =
      window_count(static_cast<std::size_t>(values.rows()), out.length, stride);
  for (std::size_t w = 0; w < count; ++w) {
    const auto first = static_cast<Eigen::Index>(w * static_cast<std::size_t>(stride));
    Eigen::MatrixXd frames = values.middleRows(first, out.length);
    if (per_window) {
      zscore_columns(frames);
    } else if (center) {
      frames.rowwise() -= Eigen::RowVectorXd(frames.colwise().mean());
    }
    for (Eigen::Index f = 0; f < out.length; ++f)
      for (Eigen::Index c = 0; c < values.cols(); ++c)
        out.values.push_back(static_cast<float>(frames(f, c)));
    out.labels.push_back(label);
    out.execution.push_back(execution);
    out.recording.push_back(recording);
  }
}

}  // namespace

const char* to_string(Normalization n) {
  switch (n) {
    case Normalization::Global:
      return "global";
    case Normalization::Recording:
      return "recording";
    case Normalization::Window:
      return "window";
  }
  return "global";
}

Normalization parse_normalization(const std::string& text, const std::string& where) {
  for (const Normalization n :
       {Normalization::Global, Normalization::Recording, Normalization::Window})
    if (text == to_string(n)) return n;
  throw InputError(where,
                   "unknown normalisation '" + text + "' (valid: global, recording, window)");
}

int stored_stride_or_default(const PreprocessOptions& p, int window_length) {
  if (p.window.stride > 0 && p.window.length > 0) return p.window.stride;
  return std::max(1, window_length / 4);
}

WindowSet augment_windows(const WindowSet& w, const AugmentOptions& o) {
  if (o.copies < 0) throw InputError("augmentation", "copies must be >= 0");
  if (!(o.crop >= 0.0 && o.crop < 1.0) || !(o.warp >= 0.0 && o.warp < 1.0) || !(o.gain >= 0.0))
    throw InputError("augmentation", "crop and warp must lie in [0, 1), gain must be >= 0");
  WindowSet out = w;
  if (o.copies == 0 || w.size() == 0) return out;
  const int n = w.length;
  const auto k = static_cast<int>(w.channel_count());
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> source(static_cast<std::size_t>(n));
  std::vector<double> mean(static_cast<std::size_t>(k));
  std::vector<double> gain(static_cast<std::size_t>(k));
  for (int copy = 0; copy < o.copies; ++copy) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const float* v = w.window(i);
      const double share = 1.0 - o.crop * unit(rng);
      const double span = share * (n - 1);
      const double offset = (n - 1 - span) * unit(rng);
      const double a = o.warp * (2.0 * unit(rng) - 1.0);
      for (int f = 0; f < n; ++f) {
        const double u = n > 1 ? static_cast<double>(f) / (n - 1) : 0.0;
        const double warped = u + a * std::sin(kPi * u) / kPi;
        source[static_cast<std::size_t>(f)] = std::clamp(offset + span * warped, 0.0, n - 1.0);
      }
      for (int c = 0; c < k; ++c) {
        double m = 0.0;
        for (int f = 0; f < n; ++f) m += v[f * k + c];
        mean[static_cast<std::size_t>(c)] = m / n;
        gain[static_cast<std::size_t>(c)] = std::exp(o.gain * normal(rng));
      }
      for (int f = 0; f < n; ++f) {
        const double x = source[static_cast<std::size_t>(f)];
        const int lo = std::min(static_cast<int>(x), n - 1);
        const int hi = std::min(lo + 1, n - 1);
        const double t = x - lo;
        for (int c = 0; c < k; ++c) {
          const double value = (1.0 - t) * v[lo * k + c] + t * v[hi * k + c];
          const double m = mean[static_cast<std::size_t>(c)];
          out.values.push_back(
              static_cast<float>(m + gain[static_cast<std::size_t>(c)] * (value - m)));
        }
      }
      out.labels.push_back(w.labels[i]);
      out.execution.push_back(w.execution[i]);
      out.recording.push_back(w.recording[i]);
    }
  }
  return out;
}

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
                   o.window.stride, o.window.center,
                   o.window.normalization == Normalization::Window);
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
  append_windows(out, values, -1, s.name, 0, o.window.stride, o.window.center,
                 o.window.normalization == Normalization::Window);
  return out;
}

}  // namespace tactile::classify
