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
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "report_util.hpp"
#include "tactile/classify/classifier.hpp"
#include "tactile/classify/import.hpp"
#include "tactile/classify/metrics.hpp"
#include "tactile/classify/plots.hpp"
#include "tactile/classify/texture_model.hpp"
#include "tactile/classify/texture_stream.hpp"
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
  std::string split_within;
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
  if (!f.split_within.empty() && (f.val_fraction > 0.0 || f.test_fraction > 0.0))
    throw InputError("--split-within",
                     "splits either within recordings or by recording, not both "
                     "(drop --val-fraction / --test-fraction)");
  const SplitWithin within =
      f.split_within.empty() ? SplitWithin{} : parse_split_within(f.split_within, "--split-within");
  Dataset d = import_recordings(f.files, o);
  if (!f.split_within.empty()) d = split_within(d, within);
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
  app->add_option("--split-within", f->split_within,
                  "time:TRAIN,VAL,TEST[,gap=N]: cut each recording into contiguous train / val / "
                  "test blocks in time, N frames (default 128) left out between blocks; each "
                  "block becomes its own entry (doc/texture.md)");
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
  app->add_option("--device-seed", f->options.device_seed,
                  "seed of the module's constants (MARG biases, iron; default: from --seed): "
                  "the simulated robot's --device-seed for a live session");
  add_waypoint_options(*app, f->options);
  app->add_option("-o,--output", f->output, "data-set folder to write")->required();
  return {app, [f] { return run_collect(*f); }};
}

// ---- train ----------------------------------------------------------------------------

struct TrainFlags {
  std::string data;
  std::string output;
  std::string model;  // empty: auto with validation recordings, spectral without
  std::string selection = "one-se";
  FilterFlags filter;
  int window = 200;
  int stride = 50;
  int decimation = 1;
  bool center = false;
  std::string normalization = "global";
  int hidden = 200;
  int layers = 2;
  int cnn_channels = 64;
  int cnn_layers = 3;
  int kernel = 5;
  double dropout = 0.2;
  int epochs = 200;
  int patience = 10;
  double min_delta = 0.0;
  int batch = 32;
  double learning_rate = 1e-3;
  double clip = 0.0;
  int augment = 1;
  int threads = 1;
  bool encoder = false;
  std::uint64_t seed = 1;
  bool quiet = false;
  // Which of the windowing flags were given (with --model auto they pin the grid).
  bool window_given = false, stride_given = false, decimation_given = false, center_given = false,
       normalization_given = false, selection_given = false;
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

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json recipe_to_json(const Recipe& r) {
  const PreprocessOptions& p = r.preprocess;
  nlohmann::json j = {
      {"model", to_string(r.kind)}, {"decimation", p.decimation},
      {"window", p.window.length},  {"stride", p.window.stride},
      {"center", p.window.center},  {"normalization", to_string(p.window.normalization)},
      {"description", describe(r)}};
  if (r.kind != ModelKind::Spectral) j["augment_copies"] = r.augment.copies;
  return j;
}

nlohmann::json candidate_to_json(const TrainedModel& t) {
  nlohmann::json j = recipe_to_json(t.recipe);
  j["val_accuracy"] = number_or_null(t.val_accuracy);
  j["val_loss"] = number_or_null(t.val_loss);
  j["val_standard_error"] = number_or_null(validation_standard_error(t));
  j["parameters"] = t.parameters;
  j["windows"] = {{"train", t.train_windows}, {"val", t.val_windows}};
  j["seconds"] = t.seconds;
  return j;
}

Recipe base_recipe(const TrainFlags& f) {
  Recipe r;
  r.preprocess.filter = f.filter.options();
  r.preprocess.window.length = f.window;
  r.preprocess.window.stride = f.stride;
  r.preprocess.window.center = f.center;
  r.preprocess.window.normalization = parse_normalization(f.normalization, "--normalization");
  r.preprocess.decimation = f.decimation;
  r.architecture.hidden = f.hidden;
  r.architecture.layers = f.layers;
  r.architecture.dropout = f.dropout;
  r.architecture.cnn_channels = f.cnn_channels;
  r.architecture.cnn_layers = f.cnn_layers;
  r.architecture.kernel = f.kernel;
  r.train.max_epochs = f.epochs;
  r.train.patience = f.patience;
  r.train.min_delta = f.min_delta;
  r.train.batch_size = f.batch;
  r.train.learning_rate = f.learning_rate;
  r.train.max_grad_norm = f.clip;
  r.train.threads = f.threads;
  r.train.seed = f.seed;
  r.augment.copies = f.augment;
  r.augment.seed = f.seed;
  if (!f.quiet) {
    r.train.on_epoch = [](const EpochRecord& e) {
      std::fprintf(stderr, "epoch %d: train loss %.4f acc %.3f | val loss %.4f acc %.3f | %.1f s\n",
                   e.epoch, e.train_loss, e.train_accuracy, e.val_loss, e.val_accuracy, e.seconds);
    };
  }
  return r;
}

int run_train(const TrainFlags& f) {
  const Dataset d = read_dataset(f.data);
  for (const DatasetEntry& e : d.manifest.recordings) {
    if (e.label.empty() && e.split != Split::Test)
      throw InputError(f.data,
                       e.file + ": an unlabelled recording cannot train or validate a classifier");
  }
  const std::vector<int> train = recordings_in(d, Split::Train);
  const std::vector<int> val = recordings_in(d, Split::Val);
  if (train.empty()) throw InputError(f.data, "no recordings in split 'train'");
  Recipe base = base_recipe(f);
  nlohmann::json report = {{"data", f.data}};
  std::optional<TrainedModel> kept;
  // The default (doc/texture.md, "The default"): selection on validation where there is a
  // validation split to select on.
  std::string model_name = f.model;
  if (model_name.empty()) {
    model_name = val.empty() ? "spectral" : "auto";
    if (val.empty())
      std::printf("no validation recordings: no model selection, training --model spectral\n");
  }
  if (f.selection_given && model_name != "auto")
    throw InputError("--selection", "chooses among --model auto's candidates; --model " +
                                        model_name + " trains one");
  if (model_name == "auto") {
    if (f.encoder) throw InputError("--encoder", "train the encoder head with a single --model");
    AutoGrid grid;
    if (f.window_given) grid.window = f.window;
    if (f.stride_given) grid.stride = f.stride;
    if (f.decimation_given) grid.decimations = grid.lstm_decimations = {f.decimation};
    if (f.center_given) grid.centring = {f.center};
    if (f.normalization_given)
      grid.spectral_normalizations =
          grid.network_normalizations = {parse_normalization(f.normalization, "--normalization")};
    std::vector<int> all(d.recordings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    Recipe quiet_base = base;
    quiet_base.train.on_epoch = nullptr;
    const std::vector<Recipe> candidates = auto_candidates(d, all, grid, quiet_base);
    std::printf("model selection on validation: %zu candidates\n", candidates.size());
    std::fflush(stdout);
    int index = 0;
    const SelectionRule rule = parse_selection_rule(f.selection, "--selection");
    double elapsed = 0.0;
    const Selection sel = select_texture_model(
        d, train, val, candidates,
        [&](const TrainedModel& t) {
          elapsed += t.seconds;
          ++index;
          const double eta = elapsed / index * static_cast<double>(candidates.size() - index);
          std::printf(
              "  [%d/%zu, ETA %.0f s] val top-1 %.4f, loss %.4f, %lld parameters "
              "(%zu / %zu windows, %.1f s): %s\n",
              index, candidates.size(), eta, t.val_accuracy, t.val_loss,
              static_cast<long long>(t.parameters), t.train_windows, t.val_windows, t.seconds,
              describe(t.recipe).c_str());
          std::fflush(stdout);
        },
        rule);
    nlohmann::json list = nlohmann::json::array();
    for (const TrainedModel& t : sel.candidates) list.push_back(candidate_to_json(t));
    const char* criterion =
        rule == SelectionRule::BestThenLoss
            ? "validation top-1, ties: lower validation loss"
            : "one standard error: fewest parameters within one standard error of the best "
              "validation top-1, then lower validation loss";
    report["selection"] = {{"rule", to_string(rule)},
                           {"criterion", criterion},
                           {"candidates", list},
                           {"kept", sel.kept_index}};
    kept = sel.kept;
  } else {
    base.kind = parse_model_kind(model_name, "--model");
    // Windowing not given: the thesis' 200 / 50 for the LSTM; 128 / 16 for the CNN and the
    // spectral model, halved while the shortest usable recording is shorter (lengths only).
    if (base.kind != ModelKind::Lstm && !f.window_given) {
      Eigen::Index shortest = std::numeric_limits<Eigen::Index>::max();
      for (const Series& r : d.recordings) {
        const std::vector<bool> keep = usable_frames(r, base.preprocess.filter);
        shortest = std::min<Eigen::Index>(
            shortest, static_cast<Eigen::Index>(std::count(keep.begin(), keep.end(), true)) /
                          base.preprocess.decimation);
      }
      int window = 128;
      while (window > 16 && window > shortest) window /= 2;
      base.preprocess.window.length = window;
      if (!f.stride_given) base.preprocess.window.stride = std::max(1, window / 8);
    }
    std::printf("training %s\n", describe(base).c_str());
    kept = train_texture_model(d, train, val, base);
  }
  TrainedModel& t = *kept;
  report["model"] = recipe_to_json(t.recipe);
  report["windows"] = {{"train", t.train_windows}, {"val", t.val_windows}};
  report["val_accuracy"]["plain"] = number_or_null(t.val_accuracy);
  if (t.model.kind() != ModelKind::Spectral) {
    report["plain"] = history_to_json(t.history);
    report["parameters"]["plain"] = t.model.network().parameter_count();
  }
  if (f.encoder) {
    if (t.model.kind() == ModelKind::Spectral)
      throw InputError("--encoder", "the spectral model has no feature encoder");
    PreprocessOptions p = t.recipe.preprocess;
    p.window.skip_short = true;
    const WindowSet train_w = make_windows(d, train, p);
    const WindowSet val_w = make_windows(d, val, p);
    EncoderOptions e;
    e.seed = f.seed;
    e.head = base.train;
    e.batch_size = f.batch;
    const EncoderHistory eh = t.model.network().train_encoder(train_w, val_w, e);
    report["encoder"] = history_to_json(eh.head);
    report["encoder"]["vae_epochs"] = eh.vae.size();
    report["encoder"]["vae_best_epoch"] = eh.vae_best_epoch;
    report["parameters"]["encoder"] = t.model.network().parameter_count(Head::Encoder);
    if (val_w.size() > 0)
      report["val_accuracy"]["encoder"] =
          confusion_matrix(val_w.labels, t.model.predict(val_w, Head::Encoder), val_w.classes)
              .accuracy();
  }
  t.model.save(f.output);  // model.json (+ weights.pt), preprocess.json
  if (t.model.kind() != ModelKind::Spectral && !t.history.epochs.empty())
    write_training_curves_png((fs::path(f.output) / "training.png").string(), t.history,
                              "training: " + f.data);
  write_json((fs::path(f.output) / "training.json").string(), report);
  if (report.contains("selection"))
    write_json((fs::path(f.output) / "selection.json").string(), report["selection"]);
  std::printf("kept: %s; model -> %s\n", describe(t.recipe).c_str(), f.output.c_str());
  std::printf("validation top-1: %s\n", report["val_accuracy"].dump().c_str());
  return 0;
}

Command add_train(CLI::App& texture) {
  auto f = std::make_shared<TrainFlags>();
  CLI::App* app = texture.add_subcommand(
      "train",
      "Train a texture classifier on a data set (doc/texture.md). The default, --model auto: "
      "band powers + logistic regression, the 1-D CNN and the LSTM over a grid of windowings "
      "(decimation, window, centring, normalisation), keeping by the validation split alone "
      "the one with the fewest parameters within one standard error of the best validation "
      "top-1 (--selection; minutes; selection.json); without validation recordings, --model "
      "spectral. --model spectral: band powers, mean and std per channel + logistic "
      "regression on 128-frame windows, stride 16 (halved for short recordings); --model "
      "lstm|cnn trains one recipe (lstm: the thesis' 200-frame windows, stride 50)");
  app->add_option("--data", f->data, "data-set folder (manifest.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("-o,--output", f->output, "model folder to write")->required();
  app->add_option("--model", f->model,
                  "auto (the default where the data set has a validation split; spectral "
                  "otherwise), spectral, lstm or cnn")
      ->check(CLI::IsMember({"auto", "lstm", "cnn", "spectral"}));
  auto* selection =
      app->add_option("--selection", f->selection,
                      "--model auto's rule: one-se (default; the fewest parameters within one "
                      "standard error of the best validation top-1) or loss (the best validation "
                      "top-1, ties to the lower validation loss)")
          ->check(CLI::IsMember({"one-se", "loss"}));
  add_filter_flags(app, f->filter);
  auto* window = app->add_option("--window", f->window, "frames per window (decimated frames)")
                     ->check(CLI::PositiveNumber);
  auto* decimation =
      app->add_option("--decimation", f->decimation,
                      "average this many usable frames into one before windowing (window and "
                      "stride then count decimated frames)")
          ->check(CLI::PositiveNumber);
  auto* center = app->add_flag("--center", f->center,
                               "subtract each window's per-channel mean (level drifts with force "
                               "or speed; classify then needs whole windows: no --stdin)");
  auto* normalization =
      app->add_option("--normalization", f->normalization,
                      "global (the model's z-score only), recording (z-score each recording "
                      "first) or window (z-score each window)")
          ->check(CLI::IsMember({"global", "recording", "window"}));
  auto* stride = app->add_option("--stride", f->stride, "frames between window starts")
                     ->check(CLI::PositiveNumber);
  app->add_option("--hidden", f->hidden, "LSTM units per layer")->check(CLI::PositiveNumber);
  app->add_option("--layers", f->layers, "stacked LSTM layers")->check(CLI::PositiveNumber);
  app->add_option("--cnn-channels", f->cnn_channels, "CNN filters per convolution")
      ->check(CLI::PositiveNumber);
  app->add_option("--cnn-layers", f->cnn_layers, "CNN convolutions (dilations 1, 2, 4, ...)")
      ->check(CLI::PositiveNumber);
  app->add_option("--kernel", f->kernel, "CNN kernel width (odd)")->check(CLI::PositiveNumber);
  app->add_option("--dropout", f->dropout, "dropout before the output layer")
      ->check(CLI::Range(0.0, 0.95));
  app->add_option("--epochs", f->epochs, "maximum epochs")->check(CLI::PositiveNumber);
  app->add_option("--patience", f->patience, "early stopping patience (epochs)")
      ->check(CLI::PositiveNumber);
  app->add_option("--min-delta", f->min_delta,
                  "early stopping: smallest validation-loss gain that counts")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--batch", f->batch, "batch size")->check(CLI::PositiveNumber);
  app->add_option("--lr", f->learning_rate, "Adam learning rate")->check(CLI::PositiveNumber);
  app->add_option("--clip", f->clip,
                  "clip each step's gradient to this L2 norm (0: off, Keras' default; 1 steadies "
                  "long LSTM trainings)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--augment", f->augment,
                  "augmented copies of each training window for the networks (random crop, "
                  "time-warp, gain jitter; 0: off)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--threads", f->threads, "LibTorch threads")->check(CLI::PositiveNumber);
  app->add_flag("--encoder", f->encoder, "also train the VAE feature encoder head (Figure 4.24)");
  app->add_option("--seed", f->seed, "seed of initialisation, shuffling, dropout, augmentation");
  app->add_flag("-q,--quiet", f->quiet, "no per-epoch progress");
  return {app, [f, window, stride, decimation, center, normalization, selection] {
            f->window_given = window->count() > 0;
            f->stride_given = stride->count() > 0;
            f->decimation_given = decimation->count() > 0;
            f->center_given = center->count() > 0;
            f->normalization_given = normalization->count() > 0;
            f->selection_given = selection->count() > 0;
            return run_train(*f);
          }};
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
  const TextureModel model = TextureModel::load(f.model);
  const Dataset d = read_dataset(f.data);
  model.require_compatible(d.manifest.channels, d.manifest.classes, f.data);
  PreprocessOptions p = model.preprocess();
  if (f.stride > 0) p.window.stride = f.stride;
  const WindowSet w = make_windows(d, parse_split(f.split, "--split"), p);
  if (w.size() == 0) throw InputError(f.data, "no windows in split '" + f.split + "'");
  const Head head = parse_head(f.head);
  const ConfusionMatrix cm = confusion_matrix(w.labels, model.predict(w, head), w.classes);
  std::printf(
      "%s split, %zu windows (window %d, stride %d), %s model, %s head: top-1 %.4f, "
      "loss %.4f\n",
      f.split.c_str(), w.size(), p.window.length, p.window.stride, to_string(model.kind()),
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
                        {"kind", to_string(model.kind())},
                        {"head", to_string(head)},
                        {"window", p.window.length},
                        {"stride", p.window.stride},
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
  app->add_option("--stride", f->stride,
                  "frames between windows (default: the training stride stored in the model)")
      ->check(CLI::PositiveNumber);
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

// Streams a series CSV (header `t,<channels...>`) from stdin through a TextureStream (the
// model's frame filters, decimation and LSTM): one line per completed window on stdout.
int run_stream(const ClassifyFlags& f, const TextureModel& texture_model, int stride) {
  std::string line;
  if (!std::getline(std::cin, line)) throw InputError("stdin", "no header line");
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  if (header.empty() || header.front() != "t")
    throw InputError("stdin", "the first column is not t");
  const std::vector<std::string> columns(header.begin() + 1, header.end());
  // The model's problems name its preprocess.json, a missing column names stdin.
  TextureStream stream(texture_model, columns, (fs::path(f.model) / "preprocess.json").string(),
                       "stdin", stride, parse_head(f.head));
  std::printf("%s\n", texture_window_header(texture_model.classes()).c_str());
  auto print = [&](const std::optional<TextureStreamResult>& r) {
    if (!r) return;
    std::printf("%s\n", texture_window_line(r->first_frame, r->last_frame, r->t_end,
                                            r->probabilities, texture_model.classes())
                            .c_str());
    std::fflush(stdout);
  };
  std::int64_t row = 0;
  Eigen::VectorXd values(static_cast<Eigen::Index>(columns.size()));
  while (std::getline(std::cin, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> fields;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');)
      fields.push_back(geom::parse_finite_number(v, "stdin, line " + std::to_string(row + 1)));
    if (fields.size() != header.size())
      throw InputError("stdin", "line " + std::to_string(row + 1) + ": wrong field count");
    for (std::size_t k = 1; k < fields.size(); ++k)
      values[static_cast<Eigen::Index>(k - 1)] = fields[k];
    try {
      print(stream.push(fields[0], values));
    } catch (const InputError& e) {
      throw InputError("stdin", "line " + std::to_string(row + 1) + ": " + e.reason());
    }
  }
  print(stream.finish());
  return 0;
}

int run_classify(const ClassifyFlags& f) {
  const TextureModel model = TextureModel::load(f.model);
  const int window_length = model.preprocess().window.length;
  const int stride = f.stride > 0 ? f.stride : model.preprocess().window.stride;
  if (f.stream_stdin && !f.output.empty())
    throw InputError("-o",
                     "--stdin streams one line per window to stdout as it completes; "
                     "redirect stdout instead of giving -o");
  if (f.stream_stdin) return run_stream(f, model, stride);
  if (f.recording.empty()) throw InputError("--recording", "give a recording or --stdin");
  const Series s = read_series_file(f.recording, f.format);
  PreprocessOptions p = model.preprocess();
  p.window.stride = stride;
  const WindowSet w = make_windows(s, model.channels(), p);
  const Eigen::MatrixXf prob = model.probabilities(w, parse_head(f.head));
  // Time of each window's last usable frame.
  const std::vector<bool> keep = usable_frames(s, p.filter);
  std::vector<double> usable_t;
  for (Eigen::Index i = 0; i < s.frames(); ++i)
    if (keep[static_cast<std::size_t>(i)]) usable_t.push_back(s.t[i]);
  std::string text = texture_window_header(model.classes()) + "\n";
  Eigen::VectorXf mean = Eigen::VectorXf::Zero(prob.cols());
  for (Eigen::Index i = 0; i < prob.rows(); ++i) {
    // In usable (not decimated) frames: a decimated frame spans `decimation` of them.
    const std::int64_t first = i * stride * p.decimation;
    const std::int64_t last = (i * stride + window_length) * p.decimation - 1;
    text += texture_window_line(first, last, usable_t[static_cast<std::size_t>(last)],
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
  app->add_option("--stride", f->stride,
                  "frames between window ends (default: the training stride stored in the model; "
                  "--stdin needs one that divides the window)")
      ->check(CLI::PositiveNumber);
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
