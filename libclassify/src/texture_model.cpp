// The three texture models behind one interface, their folders, and model selection on
// validation (doc/texture.md, "Models and their selection"). No LibTorch here: the networks
// are TextureClassifier's.
#include "tactile/classify/texture_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "tactile/classify/metrics.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/json_integer.hpp"

namespace tactile::classify {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSpectralKind = "tactile-texture-spectral";
constexpr int kSpectralFormatVersion = 1;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json row_to_json(const Eigen::RowVectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::RowVectorXd row_from_json(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

const char* to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::Lstm:
      return "lstm";
    case ModelKind::Cnn:
      return "cnn";
    case ModelKind::Spectral:
      return "spectral";
  }
  return "spectral";
}

ModelKind parse_model_kind(const std::string& name, const std::string& where) {
  for (const ModelKind k : {ModelKind::Lstm, ModelKind::Cnn, ModelKind::Spectral})
    if (name == to_string(k)) return k;
  throw InputError(where, "unknown model '" + name + "' (valid: lstm, cnn, spectral)");
}

std::string describe(const Recipe& r) {
  std::ostringstream s;
  s << to_string(r.kind) << " decimation " << r.preprocess.decimation << ", window "
    << r.preprocess.window.length << ", stride " << r.preprocess.window.stride << ", "
    << (r.preprocess.window.center ? "centred" : "not centred") << ", "
    << to_string(r.preprocess.window.normalization) << " normalisation";
  if (r.kind == ModelKind::Lstm)
    s << ", LSTM " << r.architecture.hidden << " x " << r.architecture.layers;
  if (r.kind == ModelKind::Cnn)
    s << ", CNN " << r.architecture.cnn_layers << " x " << r.architecture.cnn_channels
      << " (kernel " << r.architecture.kernel << ")";
  if (r.kind != ModelKind::Spectral && r.augment.copies > 0)
    s << ", " << r.augment.copies << " augmented copies";
  return s.str();
}

struct TextureModel::Impl {
  ModelKind kind = ModelKind::Spectral;
  PreprocessOptions preprocess;
  std::vector<std::string> channels, classes;
  std::optional<TextureClassifier> network;  // LSTM or CNN
  SpectralFeatureOptions features;           // spectral
  LogisticRegression logistic;

  void check(const WindowSet& w) const {
    if (w.channels != channels)
      throw InputError("windows", "the windows' channels differ from the model's");
    if (w.length != preprocess.window.length)
      throw InputError("windows", "windows of " + std::to_string(w.length) +
                                      " frames, the model reads " +
                                      std::to_string(preprocess.window.length));
  }
};

TextureModel::TextureModel(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
ModelKind TextureModel::kind() const { return impl_->kind; }
const std::vector<std::string>& TextureModel::channels() const { return impl_->channels; }
const std::vector<std::string>& TextureModel::classes() const { return impl_->classes; }
const PreprocessOptions& TextureModel::preprocess() const { return impl_->preprocess; }

const TextureClassifier& TextureModel::network() const {
  if (!impl_->network) throw InputError("model", "a spectral model has no network");
  return *impl_->network;
}
TextureClassifier& TextureModel::network() {
  if (!impl_->network) throw InputError("model", "a spectral model has no network");
  return *impl_->network;
}

Eigen::MatrixXf TextureModel::probabilities(const WindowSet& w, Head head) const {
  const Impl& m = *impl_;
  m.check(w);
  if (m.network) return m.network->probabilities(w, head);
  if (head != Head::Plain) throw InputError("--head", "a spectral model has only the plain head");
  if (w.size() == 0) return Eigen::MatrixXf(0, static_cast<Eigen::Index>(m.classes.size()));
  return m.logistic.probabilities(spectral_features(w, m.features)).cast<float>();
}

std::vector<int> TextureModel::predict(const WindowSet& w, Head head) const {
  const Eigen::MatrixXf p = probabilities(w, head);
  std::vector<int> labels(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    Eigen::Index best = 0;
    p.row(i).maxCoeff(&best);
    labels[static_cast<std::size_t>(i)] = static_cast<int>(best);
  }
  return labels;
}

double TextureModel::loss(const WindowSet& w, Head head) const {
  const Eigen::MatrixXf p = probabilities(w, head);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const int l = w.labels[i];
    if (l < 0 || l >= p.cols()) continue;
    sum -= std::log(std::max(1e-30, static_cast<double>(p(static_cast<Eigen::Index>(i), l))));
    ++n;
  }
  return n == 0 ? kNaN : sum / n;
}

std::int64_t TextureModel::parameter_count() const {
  const Impl& m = *impl_;
  if (m.network) return m.network->parameter_count();
  const LogisticRegression::State s = m.logistic.state();
  return static_cast<std::int64_t>(s.weights.size() + s.bias.size());
}

void TextureModel::require_compatible(const std::vector<std::string>& channels,
                                      const std::vector<std::string>& classes,
                                      const std::string& where) const {
  const Impl& m = *impl_;
  if (m.network) return m.network->require_compatible(channels, classes, where);
  if (channels.size() != m.channels.size())
    throw InputError(where, "the model was trained for " + std::to_string(m.channels.size()) +
                                " channels, the data have " + std::to_string(channels.size()));
  if (channels != m.channels) throw InputError(where, "the model was trained for other channels");
  if (classes != m.classes) throw InputError(where, "the model was trained for another class list");
}

void TextureModel::save(const std::string& dir) const {
  const Impl& m = *impl_;
  if (m.network) {
    m.network->save(dir);
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(dir, "cannot create folder: " + ec.message());
    const LogisticRegression::State s = m.logistic.state();
    json weights = json::array();
    for (Eigen::Index r = 0; r < s.weights.rows(); ++r)
      weights.push_back(row_to_json(s.weights.row(r)));
    const json j = {
        {"kind", kSpectralKind},
        {"format_version", kSpectralFormatVersion},
        {"channels", m.channels},
        {"classes", m.classes},
        {"window_length", m.preprocess.window.length},
        {"features",
         {{"bands", m.features.bands}, {"add_mean_and_std", m.features.add_mean_and_std}}},
        {"logistic",
         {{"mean", row_to_json(s.mean)},
          {"scale", row_to_json(s.scale)},
          {"weights", weights},
          {"bias", row_to_json(s.bias)}}}};
    geom::write_file_atomically((fs::path(dir) / "model.json").string(),
                                [&](std::ostream& out) { out << j.dump(2) << '\n'; });
  }
  write_preprocess_file(dir, m.preprocess);
}

TextureModel TextureModel::load(const std::string& dir) {
  const std::string path = (fs::path(dir) / "model.json").string();
  json j;
  {
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot open file");
    try {
      j = json::parse(in);
    } catch (const json::exception& e) {
      throw InputError(path, std::string("not valid JSON: ") + e.what());
    }
  }
  auto impl = std::make_shared<Impl>();
  impl->preprocess = read_preprocess_file(dir);
  if (j.is_object() && j.value("kind", std::string()) == kSpectralKind) {
    impl->kind = ModelKind::Spectral;
    try {
      if (json_integer_at<int>(j, "format_version", path) != kSpectralFormatVersion)
        throw InputError(path, "unsupported format_version");
      impl->channels = j.at("channels").get<std::vector<std::string>>();
      impl->classes = j.at("classes").get<std::vector<std::string>>();
      impl->preprocess.window.length = json_integer_at<int>(j, "window_length", path);
      impl->features.bands = json_integer_at<int>(j.at("features"), "bands", path);
      impl->features.add_mean_and_std = j.at("features").at("add_mean_and_std").get<bool>();
      const json& l = j.at("logistic");
      LogisticRegression::State s;
      s.mean = row_from_json(l.at("mean"));
      s.scale = row_from_json(l.at("scale"));
      s.bias = row_from_json(l.at("bias"));
      const json& w = l.at("weights");
      s.weights.resize(static_cast<Eigen::Index>(w.size()), s.bias.size());
      for (std::size_t r = 0; r < w.size(); ++r) {
        const Eigen::RowVectorXd row = row_from_json(w[r]);
        if (row.size() != s.bias.size()) throw InputError(path, "ragged logistic weights");
        s.weights.row(static_cast<Eigen::Index>(r)) = row;
      }
      impl->logistic.set_state(s);
    } catch (const json::exception& e) {
      throw InputError(path, std::string("malformed spectral model: ") + e.what());
    }
    const Eigen::Index per_channel =
        impl->features.bands + (impl->features.add_mean_and_std ? 2 : 0);
    if (impl->channels.empty() || impl->classes.size() < 2 ||
        impl->logistic.state().weights.rows() !=
            per_channel * static_cast<Eigen::Index>(impl->channels.size()) ||
        impl->logistic.state().weights.cols() != static_cast<Eigen::Index>(impl->classes.size()) ||
        impl->preprocess.window.length < 1)
      throw InputError(path, "inconsistent spectral model (channels, classes or sizes)");
  } else {
    TextureClassifier network = TextureClassifier::load(dir);
    impl->kind = network.architecture().type == NetworkType::Cnn ? ModelKind::Cnn : ModelKind::Lstm;
    impl->channels = network.channels();
    impl->classes = network.classes();
    impl->preprocess.window.length = network.window_length();
    impl->network = std::move(network);
  }
  impl->preprocess.window.stride =
      stored_stride_or_default(impl->preprocess, impl->preprocess.window.length);
  return TextureModel(std::move(impl));
}

std::vector<int> recordings_in(const Dataset& d, Split split) {
  std::vector<int> out;
  for (std::size_t i = 0; i < d.manifest.recordings.size(); ++i)
    if (d.manifest.recordings[i].split == split) out.push_back(static_cast<int>(i));
  return out;
}

TrainedModel train_texture_model(const Dataset& d, const std::vector<int>& train,
                                 const std::vector<int>& val, const Recipe& recipe) {
  const auto start = std::chrono::steady_clock::now();
  PreprocessOptions p = recipe.preprocess;
  p.window.skip_short = true;
  const WindowSet train_w = make_windows(d, train, p);
  const WindowSet val_w = make_windows(d, val, p);
  if (train_w.size() == 0)
    throw InputError("training", "no training windows of " + std::to_string(p.window.length) +
                                     " frames (decimation " + std::to_string(p.decimation) + ")");
  auto impl = std::make_shared<TextureModel::Impl>();
  impl->kind = recipe.kind;
  impl->preprocess = recipe.preprocess;
  impl->preprocess.window.skip_short = false;
  impl->channels = d.manifest.channels;
  impl->classes = d.manifest.classes;
  TrainingHistory history;
  if (recipe.kind == ModelKind::Spectral) {
    impl->features = recipe.features;
    for (int l : train_w.labels)
      if (l < 0) throw InputError("training windows", "unlabelled windows cannot train a model");
    impl->logistic.fit(spectral_features(train_w, recipe.features), train_w.labels,
                       static_cast<int>(impl->classes.size()), recipe.logistic);
  } else {
    ClassifierArchitecture arch = recipe.architecture;
    arch.type = recipe.kind == ModelKind::Cnn ? NetworkType::Cnn : NetworkType::Lstm;
    AugmentOptions augment = recipe.augment;
    augment.seed = recipe.train.seed;
    const WindowSet fit_w = augment_windows(train_w, augment);
    TextureClassifier network(impl->channels, impl->classes, fit_channel_stats(train_w),
                              p.window.length, arch, recipe.train.seed);
    history = network.train(fit_w, val_w, recipe.train);
    impl->network = std::move(network);
  }
  TextureModel model(impl);
  TrainedModel out{model, recipe, train_w.size(), val_w.size(), kNaN, kNaN, model.parameter_count(),
                   {},    0.0};
  if (val_w.size() > 0) {
    out.val_accuracy =
        confusion_matrix(val_w.labels, model.predict(val_w), val_w.classes).accuracy();
    out.val_loss = model.loss(val_w);
  }
  out.history = history;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<Recipe> auto_candidates(const Dataset& d, const std::vector<int>& recordings,
                                    const AutoGrid& g, const Recipe& base) {
  // The shortest usable recording bounds the window span.
  Eigen::Index shortest = std::numeric_limits<Eigen::Index>::max();
  for (int r : recordings) {
    const std::vector<bool> keep =
        usable_frames(d.recordings.at(static_cast<std::size_t>(r)), base.preprocess.filter);
    shortest = std::min<Eigen::Index>(
        shortest, static_cast<Eigen::Index>(std::count(keep.begin(), keep.end(), true)));
  }
  std::vector<Recipe> out;
  for (const ModelKind kind : g.kinds) {
    const std::vector<int>& decimations =
        kind == ModelKind::Lstm ? g.lstm_decimations : g.decimations;
    const std::vector<Normalization>& norms =
        kind == ModelKind::Spectral ? g.spectral_normalizations : g.network_normalizations;
    for (const int decimation : decimations)
      for (const int grid_span : g.window > 0 ? std::vector<int>{g.window * decimation} : g.spans) {
        const int span = grid_span;
        const int window = span / decimation;
        if (span > shortest || window < 2) continue;
        if (kind == ModelKind::Spectral && window / 2 < base.features.bands) continue;
        for (const bool center : g.centring)
          for (const Normalization n : norms) {
            // Per-window z-scoring already centres each window.
            if (n == Normalization::Window && center) continue;
            Recipe r = base;
            r.kind = kind;
            r.preprocess.decimation = decimation;
            r.preprocess.window.length = window;
            r.preprocess.window.stride =
                g.stride > 0 ? g.stride : std::max(1, window / g.strides_per_window);
            r.preprocess.window.center = center;
            r.train.max_epochs = std::min(r.train.max_epochs, g.max_epochs);
            r.train.min_delta = std::max(r.train.min_delta, g.min_delta);
            r.preprocess.window.normalization = n;
            out.push_back(r);
          }
      }
  }
  return out;
}

const char* to_string(SelectionRule rule) {
  return rule == SelectionRule::BestThenLoss ? "loss" : "one-se";
}

SelectionRule parse_selection_rule(const std::string& name, const std::string& where) {
  for (const SelectionRule r :
       {SelectionRule::OneStandardErrorParsimony, SelectionRule::BestThenLoss})
    if (name == to_string(r)) return r;
  throw InputError(where, "unknown selection rule '" + name + "' (valid: one-se, loss)");
}

double validation_standard_error(const TrainedModel& t) {
  if (std::isnan(t.val_accuracy) || t.val_windows == 0) return kNaN;
  const PreprocessOptions& p = t.recipe.preprocess;
  const double overlap =
      std::min(1.0, static_cast<double>(p.window.stride) / std::max(1, p.window.length));
  const double n = std::max(1.0, static_cast<double>(t.val_windows) * overlap);
  const double smoothed = (t.val_accuracy * n + 1.0) / (n + 2.0);
  return std::sqrt(smoothed * (1.0 - smoothed) / n);
}

namespace {

double score_of(const TrainedModel& t) {
  return std::isnan(t.val_accuracy) ? -1.0 : t.val_accuracy;
}
double loss_of(const TrainedModel& t) {
  return std::isnan(t.val_loss) ? std::numeric_limits<double>::infinity() : t.val_loss;
}

// The highest score; ties within 1e-12 go to the lower loss, then the earlier candidate.
int best_then_loss(const std::vector<TrainedModel>& c) {
  int best = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    const TrainedModel& t = c[i];
    const TrainedModel& b = c[static_cast<std::size_t>(best)];
    if (score_of(t) > score_of(b) + 1e-12 ||
        (std::abs(score_of(t) - score_of(b)) <= 1e-12 && loss_of(t) < loss_of(b)))
      best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

int kept_by_rule(const std::vector<TrainedModel>& c, SelectionRule rule) {
  if (c.empty()) return -1;
  const int best = best_then_loss(c);
  if (rule == SelectionRule::BestThenLoss) return best;
  const TrainedModel& b = c[static_cast<std::size_t>(best)];
  const double se = validation_standard_error(b);
  if (std::isnan(se)) return best;
  // Among the candidates within one standard error of the best (the best among them): the
  // fewest parameters, then the lower loss; equal keys keep the earlier candidate.
  int kept = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const TrainedModel& t = c[i];
    if (score_of(t) < score_of(b) - se - 1e-12) continue;
    if (kept < 0 || std::make_pair(t.parameters, loss_of(t)) <
                        std::make_pair(c[static_cast<std::size_t>(kept)].parameters,
                                       loss_of(c[static_cast<std::size_t>(kept)])))
      kept = static_cast<int>(i);
  }
  return kept;
}

Selection select_texture_model(const Dataset& d, const std::vector<int>& train,
                               const std::vector<int>& val, const std::vector<Recipe>& candidates,
                               const std::function<void(const TrainedModel&)>& progress,
                               SelectionRule rule) {
  if (val.empty()) throw InputError("model selection", "needs validation recordings (split 'val')");
  if (candidates.empty()) throw InputError("model selection", "no candidate fits the recordings");
  std::vector<TrainedModel> trained;
  for (const Recipe& r : candidates) {
    trained.push_back(train_texture_model(d, train, val, r));
    if (progress) progress(trained.back());
  }
  const int kept = kept_by_rule(trained, rule);
  return {trained[static_cast<std::size_t>(kept)], trained, kept, rule};
}

}  // namespace tactile::classify
