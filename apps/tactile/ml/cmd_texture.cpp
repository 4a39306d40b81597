// tactile texture import|train|eval|classify: texture data sets and the LSTM classifier
// (doc/texture.md), and `collect`: simulated data sets from the sliding simulator.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "report_util.hpp"
#include "tactile/classify/classifier.hpp"
#include "tactile/classify/import.hpp"
#include "tactile/classify/metrics.hpp"
#include "tactile/classify/plots.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/number_list.hpp"
#include "texture_collect.hpp"

namespace tactile::cli {
namespace {

namespace fs = std::filesystem;
using namespace tactile::classify;

// Frame filters travel with the model (DIR/preprocess.json) so that eval and classify
// cut windows exactly as training did.
struct FilterFlags {
  bool no_motion_filter = false;
  bool no_baro_filter = false;
  double baro_max = 350.0;
  double baro_min = -std::numeric_limits<double>::infinity();
  double min_joint_speed = 0.01;

  FrameFilterOptions options() const {
    FrameFilterOptions f;
    f.motion_only = !no_motion_filter;
    f.baro_range = !no_baro_filter;
    f.baro_max = baro_max;
    f.baro_min = baro_min;
    f.min_joint_speed = min_joint_speed;
    return f;
  }
};

void add_filter_flags(CLI::App* app, FilterFlags& f) {
  app->add_flag("--no-motion-filter", f.no_motion_filter, "keep frames while the arm stands still");
  app->add_flag("--no-baro-filter", f.no_baro_filter, "keep frames outside the barometer range");
  app->add_option("--baro-max", f.baro_max, "keep frames with baro <= this (counts; thesis: 350)");
  app->add_option("--baro-min", f.baro_min,
                  "keep frames with baro >= this (counts; default: no bound)");
  app->add_option("--min-joint-speed", f.min_joint_speed, "motion filter threshold (rad/s)");
}

// ---- import ---------------------------------------------------------------------------

struct ImportFlags {
  std::vector<std::string> files;
  std::string output;
  std::string columns;
  std::string label_from;
  std::vector<std::string> tags;  // NAME=REGEX
  std::string delimiter = ",";
  double val_fraction = 0.0;
  double test_fraction = 0.0;
  std::uint64_t seed = 1;
};

int run_import(const ImportFlags& f) {
  ImportOptions o;
  o.columns = parse_column_mapping(f.columns);
  o.label_regex = f.label_from;
  if (f.delimiter.size() != 1) throw InputError("--delimiter", "must be one character");
  o.delimiter = f.delimiter[0];
  for (const std::string& t : f.tags) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--tag", "'" + t + "' is not NAME=REGEX");
    o.tag_regexes.emplace_back(t.substr(0, eq), t.substr(eq + 1));
  }
  o.source = "tactile texture import --columns " + f.columns;
  Dataset d = import_recordings(f.files, o);
  if (f.val_fraction > 0.0 || f.test_fraction > 0.0)
    d.manifest = assign_splits(d.manifest, f.val_fraction, f.test_fraction, f.seed);
  write_dataset(f.output, d);
  std::printf("imported %zu recordings, %zu channels, %zu classes -> %s\n", d.recordings.size(),
              d.manifest.channels.size(), d.manifest.classes.size(), f.output.c_str());
  return 0;
}

Command add_import(CLI::App& texture) {
  auto f = std::make_shared<ImportFlags>();
  CLI::App* app =
      texture.add_subcommand("import", "Other people's CSV recordings -> texture data set");
  app->add_option("files", f->files, "CSV files (a header line, numeric fields)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("-o,--output", f->output, "data-set folder to write")->required();
  app->add_option("--columns", f->columns,
                  "mapping: t=SOURCE[*SCALE] or t@HZ, then NAME=SOURCE, SOURCE or * (all others)")
      ->required();
  app->add_option("--label-from", f->label_from,
                  "regex on the file name; group 1 is the class label");
  app->add_option("--tag", f->tags, "NAME=REGEX: a tag from the file name (repeatable)");
  app->add_option("--delimiter", f->delimiter, "field separator");
  app->add_option("--val-fraction", f->val_fraction, "share of executions per class for val")
      ->check(CLI::Range(0.0, 0.9));
  app->add_option("--test-fraction", f->test_fraction, "share of executions per class for test")
      ->check(CLI::Range(0.0, 0.9));
  app->add_option("--seed", f->seed, "seed of the split assignment");
  return {app, [f] { return run_import(*f); }};
}

// ---- collect ---------------------------------------------------------------------------

struct CollectFlags {
  std::string adjust = "on";
  std::string output;
  CollectOptions options;
};

int run_collect(const CollectFlags& f) {
  CollectOptions o = f.options;
  o.adjust = f.adjust == "on";
  const DatasetManifest m = collect_texture_dataset(f.output, o);
  std::printf(
      "collected %zu recordings (%zu textures x %d trajectories x %d + %d runs), "
      "adjustment %s -> %s\n",
      m.recordings.size(), o.textures.size(), o.trajectories, o.runs, o.val_runs, f.adjust.c_str(),
      f.output.c_str());
  return 0;
}

Command add_collect(CLI::App& texture) {
  auto f = std::make_shared<CollectFlags>();
  CLI::App* app = texture.add_subcommand(
      "collect", "Simulated sliding over textures 3a-3d -> texture data set (Section 5.4)");
  app->add_option("--adjust", f->adjust, "pressure adjustment: on (barometer in 150-250) or off")
      ->check(CLI::IsMember({"on", "off"}));
  app->add_option("--runs", f->options.runs, "training executions per trajectory")
      ->check(CLI::PositiveNumber);
  app->add_option("--val-runs", f->options.val_runs, "validation executions per trajectory")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--trajectories", f->options.trajectories, "trajectories per texture")
      ->check(CLI::PositiveNumber);
  app->add_option("--speed", f->options.simulation.motion.slide_speed_mm_per_s,
                  "sliding speed (mm/s)")
      ->check(CLI::PositiveNumber);
  app->add_option("--seed", f->options.seed, "seed of the whole data set");
  add_waypoint_options(*app, f->options);
  app->add_option("-o,--output", f->output, "data-set folder to write")->required();
  return {app, [f] { return run_collect(*f); }};
}

// ---- train ----------------------------------------------------------------------------

struct TrainFlags {
  std::string data;
  std::string output;
  FilterFlags filter;
  int window = 200;
  int stride = 50;
  int decimation = 1;
  bool center = false;
  int hidden = 200;
  int layers = 2;
  double dropout = 0.2;
  int epochs = 200;
  int patience = 10;
  int batch = 32;
  double learning_rate = 1e-3;
  double clip = 0.0;
  int threads = 1;
  bool encoder = false;
  std::uint64_t seed = 1;
  bool quiet = false;
};

nlohmann::json history_to_json(const TrainingHistory& h) {
  nlohmann::json epochs = nlohmann::json::array();
  for (const EpochRecord& e : h.epochs)
    epochs.push_back({{"epoch", e.epoch},
                      {"train_loss", e.train_loss},
                      {"train_accuracy", e.train_accuracy},
                      {"val_loss", e.val_loss},
                      {"val_accuracy", e.val_accuracy},
                      {"seconds", e.seconds}});
  return {{"epochs", epochs},
          {"best_epoch", h.best_epoch},
          {"stopped_early", h.stopped_early},
          {"seconds", h.seconds}};
}

int run_train(const TrainFlags& f) {
  const Dataset d = read_dataset(f.data);
  for (const DatasetEntry& e : d.manifest.recordings) {
    if (e.label.empty() && e.split != Split::Test)
      throw InputError(f.data,
                       e.file + ": an unlabelled recording cannot train or validate a classifier");
  }
  PreprocessOptions p;
  p.filter = f.filter.options();
  p.window.length = f.window;
  p.window.stride = f.stride;
  p.window.center = f.center;
  p.decimation = f.decimation;
  const WindowSet train = make_windows(d, Split::Train, p);
  const WindowSet val = make_windows(d, Split::Val, p);
  // The z-score is fitted on what the network sees: the usable frames, or the training
  // windows themselves once they are decimated or centred.
  const ChannelStats stats = f.center || f.decimation > 1
                                 ? fit_channel_stats(train)
                                 : fit_channel_stats(d, Split::Train, p.filter);
  ClassifierArchitecture arch;
  arch.hidden = f.hidden;
  arch.layers = f.layers;
  arch.dropout = f.dropout;
  TextureClassifier model(d.manifest.channels, d.manifest.classes, stats, f.window, arch, f.seed);
  TrainOptions t;
  t.max_epochs = f.epochs;
  t.patience = f.patience;
  t.batch_size = f.batch;
  t.learning_rate = f.learning_rate;
  t.max_grad_norm = f.clip;
  t.threads = f.threads;
  t.seed = f.seed;
  if (!f.quiet) {
    t.on_epoch = [](const EpochRecord& e) {
      std::fprintf(stderr, "epoch %d: train loss %.4f acc %.3f | val loss %.4f acc %.3f | %.1f s\n",
                   e.epoch, e.train_loss, e.train_accuracy, e.val_loss, e.val_accuracy, e.seconds);
    };
  }
  std::printf(
      "training on %zu windows (%zu validation), %zu channels, %zu classes, %lld parameters\n",
      train.size(), val.size(), d.manifest.channels.size(), d.manifest.classes.size(),
      static_cast<long long>(model.parameter_count()));
  const TrainingHistory h = model.train(train, val, t);
  nlohmann::json report = {{"data", f.data},
                           {"windows", {{"train", train.size()}, {"val", val.size()}}},
                           {"plain", history_to_json(h)}};
  report["parameters"]["plain"] = model.parameter_count();
  if (f.encoder) {
    EncoderOptions e;
    e.seed = f.seed;
    e.head = t;
    e.batch_size = f.batch;
    const EncoderHistory eh = model.train_encoder(train, val, e);
    report["encoder"] = history_to_json(eh.head);
    report["encoder"]["vae_epochs"] = eh.vae.size();
    report["encoder"]["vae_best_epoch"] = eh.vae_best_epoch;
    report["parameters"]["encoder"] = model.parameter_count(Head::Encoder);
  }
  if (val.size() > 0) {
    report["val_accuracy"]["plain"] =
        confusion_matrix(val.labels, model.predict(val), val.classes).accuracy();
    if (f.encoder)
      report["val_accuracy"]["encoder"] =
          confusion_matrix(val.labels, model.predict(val, Head::Encoder), val.classes).accuracy();
  }
  model.save(f.output);
  write_preprocess_file(f.output, p);  // MODEL/preprocess.json, for eval and classify
  write_training_curves_png((fs::path(f.output) / "training.png").string(), h,
                            "training: " + f.data);
  write_json((fs::path(f.output) / "training.json").string(), report);
  std::printf("kept epoch %d of %zu; model -> %s\n", h.best_epoch, h.epochs.size(),
              f.output.c_str());
  if (report.contains("val_accuracy"))
    std::printf("validation top-1: %s\n", report["val_accuracy"].dump().c_str());
  return 0;
}

Command add_train(CLI::App& texture) {
  auto f = std::make_shared<TrainFlags>();
  CLI::App* app = texture.add_subcommand(
      "train",
      "Train the LSTM classifier (Section 4.3.5) on a data set. The defaults are the thesis' "
      "protocol (200-frame windows, stride 50, the level kept), not the settings "
      "doc/texture.md found necessary: on fabricslide's boards raw windows gave 0.947 and "
      "--decimation 4 --window 40 --stride 2 --center 1.000; in simulation --center lifted "
      "0.508 to 0.631 (doc/results.md). Pass --center where the level drifts");
  app->add_option("--data", f->data, "data-set folder (manifest.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("-o,--output", f->output, "model folder to write")->required();
  add_filter_flags(app, f->filter);
  app->add_option("--window", f->window, "frames per window")->check(CLI::PositiveNumber);
  app->add_option("--decimation", f->decimation,
                  "average this many usable frames into one before windowing (window and stride "
                  "then count decimated frames)")
      ->check(CLI::PositiveNumber);
  app->add_flag("--center", f->center,
                "subtract each window's per-channel mean (level drifts with force or speed; "
                "classify then needs whole windows: no --stdin)");
  app->add_option("--stride", f->stride, "frames between window starts")
      ->check(CLI::PositiveNumber);
  app->add_option("--hidden", f->hidden, "LSTM units per layer")->check(CLI::PositiveNumber);
  app->add_option("--layers", f->layers, "stacked LSTM layers")->check(CLI::PositiveNumber);
  app->add_option("--dropout", f->dropout, "dropout before the output layer")
      ->check(CLI::Range(0.0, 0.95));
  app->add_option("--epochs", f->epochs, "maximum epochs")->check(CLI::PositiveNumber);
  app->add_option("--patience", f->patience, "early stopping patience (epochs)")
      ->check(CLI::PositiveNumber);
  app->add_option("--batch", f->batch, "batch size")->check(CLI::PositiveNumber);
  app->add_option("--lr", f->learning_rate, "Adam learning rate")->check(CLI::PositiveNumber);
  app->add_option("--clip", f->clip,
                  "clip each step's gradient to this L2 norm (0: off, Keras' default; 1 steadies "
                  "long LSTM trainings)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--threads", f->threads, "LibTorch threads")->check(CLI::PositiveNumber);
  app->add_flag("--encoder", f->encoder, "also train the VAE feature encoder head (Figure 4.24)");
  app->add_option("--seed", f->seed, "seed of initialisation, shuffling and dropout");
  app->add_flag("-q,--quiet", f->quiet, "no per-epoch progress");
  return {app, [f] { return run_train(*f); }};
}

// ---- eval -----------------------------------------------------------------------------

struct EvalFlags {
  std::string model;
  std::string data;
  std::string split = "val";
  std::string head = "plain";
  std::string confusion;
  std::string json;
  int stride = 0;
};

int run_eval(const EvalFlags& f) {
  const TextureClassifier model = TextureClassifier::load(f.model);
  const Dataset d = read_dataset(f.data);
  model.require_compatible(d.manifest.channels, d.manifest.classes, f.data);
  PreprocessOptions p = read_preprocess_file(f.model);
  p.window.length = model.window_length();
  p.window.stride = f.stride > 0 ? f.stride : model.window_length();
  const WindowSet w = make_windows(d, parse_split(f.split, "--split"), p);
  if (w.size() == 0) throw InputError(f.data, "no windows in split '" + f.split + "'");
  const Head head = parse_head(f.head);
  const ConfusionMatrix cm = confusion_matrix(w.labels, model.predict(w, head), w.classes);
  std::printf("%s split, %zu windows, %s head: top-1 %.4f, loss %.4f\n", f.split.c_str(), w.size(),
              to_string(head), cm.accuracy(), model.loss(w, head));
  std::printf("| class | windows | precision | recall |\n| --- | --- | --- | --- |\n");
  nlohmann::json per_class = nlohmann::json::array();
  for (std::size_t k = 0; k < cm.classes.size(); ++k) {
    const int i = static_cast<int>(k);
    std::printf("| %s | %d | %.3f | %.3f |\n", cm.classes[k].c_str(), cm.counts.row(i).sum(),
                cm.precision(i), cm.recall(i));
    per_class.push_back({{"class", cm.classes[k]},
                         {"windows", cm.counts.row(i).sum()},
                         {"precision", cm.precision(i)},
                         {"recall", cm.recall(i)}});
  }
  if (!f.confusion.empty())
    write_confusion_png(f.confusion, cm,
                        f.split + " split, " + std::string(to_string(head)) + " head");
  if (!f.json.empty()) {
    nlohmann::json counts = nlohmann::json::array();
    for (int r = 0; r < cm.counts.rows(); ++r) {
      std::vector<int> row(cm.counts.cols());
      for (int c = 0; c < cm.counts.cols(); ++c) row[static_cast<std::size_t>(c)] = cm.counts(r, c);
      counts.push_back(row);
    }
    write_json(f.json, {{"model", f.model},
                        {"data", f.data},
                        {"split", f.split},
                        {"head", to_string(head)},
                        {"windows", w.size()},
                        {"accuracy", cm.accuracy()},
                        {"classes", cm.classes},
                        {"confusion", counts},
                        {"per_class", per_class}});
  }
  return 0;
}

Command add_eval(CLI::App& texture) {
  auto f = std::make_shared<EvalFlags>();
  CLI::App* app =
      texture.add_subcommand("eval", "Top-1, per-class precision/recall, confusion matrix");
  app->add_option("--model", f->model, "model folder")->required()->check(CLI::ExistingDirectory);
  app->add_option("--data", f->data, "data-set folder")->required()->check(CLI::ExistingDirectory);
  app->add_option("--split", f->split, "train, val or test")
      ->check(CLI::IsMember({"train", "val", "test"}));
  app->add_option("--head", f->head, "plain or encoder")->check(CLI::IsMember(head_names()));
  app->add_option("--stride", f->stride, "frames between windows (default: the window length)");
  app->add_option("--confusion", f->confusion, "write the confusion matrix as PNG");
  app->add_option("--json", f->json, "write the figures as JSON");
  return {app, [f] { return run_eval(*f); }};
}

// ---- classify -------------------------------------------------------------------------

struct ClassifyFlags {
  std::string model;
  std::string recording;
  std::string format = "sensor-recording-csv";
  std::string head = "plain";
  std::string output;
  int stride = 0;
  bool stream_stdin = false;
};

std::string result_line(std::int64_t first, std::int64_t last, double t, const Eigen::VectorXf& p,
                        const std::vector<std::string>& classes) {
  Eigen::Index best = 0;
  p.maxCoeff(&best);
  std::ostringstream line;
  line << first << ',' << last << ',' << t << ',' << classes[static_cast<std::size_t>(best)];
  for (Eigen::Index k = 0; k < p.size(); ++k) line << ',' << p[k];
  return line.str();
}

std::string result_header(const std::vector<std::string>& classes) {
  std::string h = "first_frame,last_frame,t_end,label";
  for (const std::string& c : classes) h += ",p_" + c;
  return h;
}

// Streams a series CSV (header `t,<channels...>`) from stdin: each frame that passes the
// barometer filter advances the classifier; one line per completed window on stdout.
int run_stream(const ClassifyFlags& f, const TextureClassifier& model, int stride) {
  const PreprocessOptions p = read_preprocess_file(f.model);
  const FrameFilterOptions& filter = p.filter;
  if (p.window.center)
    throw InputError((fs::path(f.model) / "preprocess.json").string(),
                     "the model was trained on centred windows, which need the window's mean "
                     "before its first frame: classify a --recording instead of --stdin");
  StreamingClassifier stream = model.streaming(stride, parse_head(f.head));
  std::string line;
  if (!std::getline(std::cin, line)) throw InputError("stdin", "no header line");
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<int> columns;
  for (const std::string& c : model.channels()) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end()) throw InputError("stdin", "no column '" + c + "'");
    columns.push_back(static_cast<int>(it - header.begin()));
  }
  const auto baro = std::find(header.begin(), header.end(), filter.baro_channel);
  std::printf("%s\n", result_header(model.classes()).c_str());
  std::int64_t row = 0;
  std::int64_t used = 0;
  Eigen::VectorXd block = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(columns.size()));
  while (std::getline(std::cin, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> fields;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');)
      fields.push_back(geom::parse_finite_number(v, "stdin, line " + std::to_string(row + 1)));
    if (fields.size() != header.size())
      throw InputError("stdin", "line " + std::to_string(row + 1) + ": wrong field count");
    if (filter.baro_range && baro != header.end()) {
      const double b = fields[static_cast<std::size_t>(baro - header.begin())];
      if (b > filter.baro_max || b < filter.baro_min) continue;
    }
    for (std::size_t k = 0; k < columns.size(); ++k)
      block[static_cast<Eigen::Index>(k)] += fields[static_cast<std::size_t>(columns[k])];
    ++used;
    if (used % p.decimation != 0) continue;  // the block mean of `decimation` usable frames
    const Eigen::VectorXd frame = block / static_cast<double>(p.decimation);
    block.setZero();
    if (const auto r = stream.push(frame)) {
      std::printf("%s\n", result_line(used - std::int64_t{model.window_length()} * p.decimation,
                                      used - 1, fields[0], r->probabilities, model.classes())
                              .c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

int run_classify(const ClassifyFlags& f) {
  const TextureClassifier model = TextureClassifier::load(f.model);
  const int stride = f.stride > 0 ? f.stride : model.window_length();
  if (f.stream_stdin && !f.output.empty())
    throw InputError("-o",
                     "--stdin streams one line per window to stdout as it completes; "
                     "redirect stdout instead of giving -o");
  if (f.stream_stdin) return run_stream(f, model, stride);
  if (f.recording.empty()) throw InputError("--recording", "give a recording or --stdin");
  const Series s = read_series_file(f.recording, f.format);
  PreprocessOptions p = read_preprocess_file(f.model);
  p.window.length = model.window_length();
  p.window.stride = stride;
  const WindowSet w = make_windows(s, model.channels(), p);
  const Eigen::MatrixXf prob = model.probabilities(w, parse_head(f.head));
  // Time of each window's last usable frame.
  const std::vector<bool> keep = usable_frames(s, p.filter);
  std::vector<double> usable_t;
  for (Eigen::Index i = 0; i < s.frames(); ++i)
    if (keep[static_cast<std::size_t>(i)]) usable_t.push_back(s.t[i]);
  std::string text = result_header(model.classes()) + "\n";
  Eigen::VectorXf mean = Eigen::VectorXf::Zero(prob.cols());
  for (Eigen::Index i = 0; i < prob.rows(); ++i) {
    // In usable (not decimated) frames: a decimated frame spans `decimation` of them.
    const std::int64_t first = i * stride * p.decimation;
    const std::int64_t last = (i * stride + model.window_length()) * p.decimation - 1;
    text += result_line(first, last, usable_t[static_cast<std::size_t>(last)],
                        prob.row(i).transpose(), model.classes()) +
            "\n";
    mean += prob.row(i).transpose() / static_cast<float>(prob.rows());
  }
  if (f.output.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    geom::write_file_atomically(f.output, [&](std::ostream& out) { out << text; });
  }
  Eigen::Index best = 0;
  mean.maxCoeff(&best);
  std::fprintf(stderr, "%zu windows; mean probability highest for '%s' (%.3f)\n", w.size(),
               model.classes()[static_cast<std::size_t>(best)].c_str(), mean[best]);
  return 0;
}

Command add_classify(CLI::App& texture) {
  auto f = std::make_shared<ClassifyFlags>();
  CLI::App* app =
      texture.add_subcommand("classify", "Per-window labels and probabilities of a recording");
  app->add_option("--model", f->model, "model folder")->required()->check(CLI::ExistingDirectory);
  app->add_option("--recording", f->recording, "recording CSV")->check(CLI::ExistingFile);
  app->add_option("--format", f->format, "sensor-recording-csv (default) or series-csv")
      ->check(CLI::IsMember({"sensor-recording-csv", "series-csv"}));
  app->add_option("--head", f->head, "plain or encoder")->check(CLI::IsMember(head_names()));
  app->add_option("--stride", f->stride, "frames between window ends (default: the window length)");
  app->add_flag("--stdin", f->stream_stdin,
                "stream CSV frames from stdin (header first), one line per window");
  app->add_option("-o,--output", f->output,
                  "write the CSV here instead of stdout (--recording only)");
  return {app, [f] { return run_classify(*f); }};
}

}  // namespace

Command add_texture_command(CLI::App& parent) {
  CLI::App* texture = parent.add_subcommand("texture", "Texture data sets and the LSTM classifier");
  texture->require_subcommand(1);
  auto commands = std::make_shared<std::vector<Command>>(
      std::vector<Command>{add_collect(*texture), add_import(*texture), add_train(*texture),
                           add_eval(*texture), add_classify(*texture)});
  return {texture, [commands] {
            for (const Command& c : *commands)
              if (c.app->parsed()) return c.run();
            return 2;
          }};
}

}  // namespace tactile::cli
