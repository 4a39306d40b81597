// Board pitch (2 mm vs 10 mm) from real sliding recordings (fabricslide, MIT licence):
// leave-one-speed-out cross-validation of the LSTM classifier against two baselines, the
// majority class and a spectral-feature logistic regression (doc/results.md,
// doc/texture.md). Prints a Markdown table; --json writes the figures.
//
//   build/bin/tactile_fabricslide_pitch [--data DIR] [--json PATH] [--figures DIR]
//       [--decimation 4 --window 40 --stride 2 --center|--no-center] [--only-speed V]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "tactile/classify/classifier.hpp"
#include "tactile/classify/import.hpp"
#include "tactile/classify/metrics.hpp"
#include "tactile/classify/plots.hpp"
#include "tactile/classify/spectral_baseline.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tactile::classify;

struct Options {
  std::string data = std::string(TACTILE_SHARED_DIR) + "/data/tactile/fabricslide/board";
  std::string json;
  std::string figures;
  // The LSTM's input (doc/texture.md, "Real data"): decimated by 4 (35.6 -> 8.9 Hz),
  // windows of 40 decimated frames (4.5 s), stride 2, each window centred.
  int decimation = 4;
  int window = 40;
  int stride = 2;
  bool center = true;
  // The baselines' windows: raw frames, 128 long (3.6 s), stride 16 (the first protocol).
  int baseline_window = 128;
  int baseline_stride = 16;
  int hidden = 200;
  int epochs = 60;
  int patience = 10;
  // A validation-loss gain below this is no gain: once the loss is ~1e-5 nats it keeps
  // creeping down and patience would never end (runtime, not accuracy).
  double min_delta = 1e-4;
  std::string val_force = "F135";
  std::string only_speed;  // run one fold only (quick checks)
  std::uint64_t seed = 1;
};

struct FoldResult {
  std::string speed;
  std::size_t train_windows = 0, val_windows = 0, test_windows = 0;
  std::size_t baseline_fit_windows = 0, baseline_test_windows = 0;
  double majority = 0.0, spectral = 0.0, spectral_moments = 0.0, lstm = 0.0, encoder = 0.0;
  double moments_same_input = 0.0;  // band powers, mean, std + logistic on the LSTM's windows
  double val_accuracy = 0.0;        // LSTM on the validation windows (training speeds)
  int best_epoch = 0;
  double seconds = 0.0;
};

double accuracy(const WindowSet& w, const std::vector<int>& predicted) {
  return confusion_matrix(w.labels, predicted, w.classes).accuracy();
}

WindowSet joined(const WindowSet& a, const WindowSet& b) {
  WindowSet out = a;
  out.values.insert(out.values.end(), b.values.begin(), b.values.end());
  out.labels.insert(out.labels.end(), b.labels.begin(), b.labels.end());
  out.execution.insert(out.execution.end(), b.execution.begin(), b.execution.end());
  out.recording.insert(out.recording.end(), b.recording.begin(), b.recording.end());
  return out;
}

FoldResult run_fold(const Dataset& all, const std::string& test_speed, const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  // Test: every recording at this speed. Validation (early stopping): the other speeds at
  // one force. Training: the rest. Each recording is its own execution.
  std::vector<int> train, val, test;
  for (std::size_t i = 0; i < all.manifest.recordings.size(); ++i) {
    const DatasetEntry& e = all.manifest.recordings[i];
    const int index = static_cast<int>(i);
    if (e.tags.at("speed") == test_speed)
      test.push_back(index);
    else if (e.tags.at("force") == o.val_force)
      val.push_back(index);
    else
      train.push_back(index);
  }
  FoldResult r;
  r.speed = test_speed;

  // Baselines on raw windows (no decimation, no centring), fitted on training +
  // validation windows (they need no early stopping, so they get all the non-test data).
  PreprocessOptions bp;
  bp.window.length = o.baseline_window;
  bp.window.stride = o.baseline_stride;
  const WindowSet fit_w = joined(make_windows(all, train, bp), make_windows(all, val, bp));
  const WindowSet base_test_w = make_windows(all, test, bp);
  r.baseline_fit_windows = fit_w.size();
  r.baseline_test_windows = base_test_w.size();
  // Baseline 1: the majority class of the fitted windows.
  const int majority = majority_class(fit_w.labels, static_cast<int>(fit_w.classes.size()));
  r.majority = accuracy(base_test_w, std::vector<int>(base_test_w.size(), majority));
  // Baseline 2: log FFT band powers per channel + logistic regression; also with each
  // channel's window mean and log std appended (a stronger variant).
  const auto spectral = [](const WindowSet& fit, const WindowSet& scored, bool moments) {
    SpectralFeatureOptions f;
    f.add_mean_and_std = moments;
    LogisticRegression lr;
    lr.fit(spectral_features(fit, f), fit.labels, static_cast<int>(fit.classes.size()));
    return accuracy(scored, lr.predict(spectral_features(scored, f)));
  };
  r.spectral = spectral(fit_w, base_test_w, false);
  r.spectral_moments = spectral(fit_w, base_test_w, true);

  // The LSTM's windows: decimated, centred (options above).
  PreprocessOptions p;
  p.decimation = o.decimation;
  p.window.length = o.window;
  p.window.stride = o.stride;
  p.window.center = o.center;
  const WindowSet train_w = make_windows(all, train, p);
  const WindowSet val_w = make_windows(all, val, p);
  const WindowSet test_w = make_windows(all, test, p);
  r.train_windows = train_w.size();
  r.val_windows = val_w.size();
  r.test_windows = test_w.size();
  r.moments_same_input = spectral(joined(train_w, val_w), test_w, true);

  // The LSTM of Section 4.3.5, z-score fitted on the training recordings only (on their
  // windows when centred: the recordings' level is gone from the input).
  const ChannelStats stats =
      o.center ? fit_channel_stats(train_w) : fit_channel_stats(all, train, p.filter);
  ClassifierArchitecture arch;
  arch.hidden = o.hidden;
  TextureClassifier model(all.manifest.channels, all.manifest.classes, stats, o.window, arch,
                          o.seed);
  TrainOptions t;
  t.max_epochs = o.epochs;
  t.patience = o.patience;
  t.min_delta = o.min_delta;
  t.seed = o.seed;
  t.on_epoch = [&](const EpochRecord& e) {
    std::fprintf(stderr,
                 "  fold %s epoch %d: train loss %.3f acc %.3f, val loss %.3f acc %.3f (%.1f s)\n",
                 test_speed.c_str(), e.epoch, e.train_loss, e.train_accuracy, e.val_loss,
                 e.val_accuracy, e.seconds);
  };
  const TrainingHistory h = model.train(train_w, val_w, t);
  r.best_epoch = h.best_epoch;
  r.val_accuracy = accuracy(val_w, model.predict(val_w));
  const std::vector<int> predicted = model.predict(test_w);
  r.lstm = accuracy(test_w, predicted);

  // The VAE feature encoder (Figure 4.24) on the frozen extractor.
  EncoderOptions e;
  e.seed = o.seed;
  e.head.seed = o.seed;
  e.head.max_epochs = 100;
  e.head.patience = 10;
  e.max_epochs = 100;
  model.train_encoder(train_w, val_w, e);
  r.encoder = accuracy(test_w, model.predict(test_w, Head::Encoder));

  if (!o.figures.empty()) {
    fs::create_directories(o.figures);
    const std::string stem = o.figures + "/fabricslide_" + test_speed + "mmps";
    write_confusion_png(stem + "_confusion.png",
                        confusion_matrix(test_w.labels, predicted, test_w.classes),
                        "fabricslide pitch, test speed " + test_speed + " mm/s (LSTM)");
    write_training_curves_png(stem + "_training.png", h,
                              "fabricslide, test speed " + test_speed + " mm/s");
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

int run(const Options& o) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(o.data))
    if (entry.path().extension() == ".csv" &&
        entry.path().filename().string().rfind("Board", 0) == 0)
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw tactile::InputError(o.data, "no Board*.csv recordings");
  ImportOptions import;
  import.columns = parse_column_mapping("t=timestamp*0.001,*");
  import.label_regex = "^Board(\\d+mm)_";
  import.tag_regexes = {{"speed", "_V-(\\d+)mmps"}, { "force", "_(F\\d+)_" }};
  import.source = "fabricslide (MIT): " + o.data;
  const Dataset all = import_recordings(files, import);

  std::vector<std::string> speeds;
  for (const DatasetEntry& e : all.manifest.recordings) speeds.push_back(e.tags.at("speed"));
  std::sort(speeds.begin(), speeds.end(),
            [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());

  std::printf("fabricslide board pitch: %zu recordings, %zu channels, classes", files.size(),
              all.manifest.channels.size());
  for (const std::string& c : all.manifest.classes) std::printf(" %s", c.c_str());
  std::printf(
      ", %.1f Hz; LSTM input: decimation %d, window %d, stride %d, %s; LSTM %d-%d, <= %d "
      "epochs (patience %d, min delta %g), seed %llu; baselines: raw windows of %d, stride %d\n\n",
      all.manifest.rate_hz, o.decimation, o.window, o.stride, o.center ? "centred" : "not centred",
      o.hidden, o.hidden, o.epochs, o.patience, o.min_delta,
      static_cast<unsigned long long>(o.seed), o.baseline_window, o.baseline_stride);
  std::printf(
      "| test speed | baseline fit / test windows | majority | band powers + logistic | "
      "band powers, mean, std + logistic | LSTM train / val / test windows | same features on "
      "the LSTM's windows | LSTM (val) | LSTM | LSTM + VAE encoder | kept epoch | s |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  std::vector<FoldResult> folds;
  nlohmann::json report;
  for (const std::string& speed : speeds) {
    if (!o.only_speed.empty() && speed != o.only_speed) continue;
    folds.push_back(run_fold(all, speed, o));
    const FoldResult& r = folds.back();
    std::printf(
        "| %s mm/s | %zu / %zu | %.3f | %.3f | %.3f | %zu / %zu / %zu | %.3f | %.3f | %.3f | "
        "%.3f | %d | %.0f |\n",
        r.speed.c_str(), r.baseline_fit_windows, r.baseline_test_windows, r.majority, r.spectral,
        r.spectral_moments, r.train_windows, r.val_windows, r.test_windows, r.moments_same_input,
        r.val_accuracy, r.lstm, r.encoder, r.best_epoch, r.seconds);
    std::fflush(stdout);
    report["folds"].push_back(
        {{"test_speed_mmps", std::stoi(r.speed)},
         {"windows",
          {{"train", r.train_windows}, {"val", r.val_windows}, {"test", r.test_windows}}},
         {"baseline_windows", {{"fit", r.baseline_fit_windows}, {"test", r.baseline_test_windows}}},
         {"lstm_val_accuracy", r.val_accuracy},
         {"accuracy",
          {{"majority", r.majority},
           {"spectral_logistic", r.spectral},
           {"spectral_moments_logistic", r.spectral_moments},
           {"spectral_moments_logistic_lstm_windows", r.moments_same_input},
           {"lstm", r.lstm},
           {"lstm_vae_encoder", r.encoder}}},
         {"best_epoch", r.best_epoch},
         {"seconds", r.seconds}});
  }
  const auto mean = [&](double FoldResult::*field) {
    double s = 0.0;
    for (const FoldResult& r : folds) s += r.*field;
    return s / static_cast<double>(folds.size());
  };
  double seconds = 0.0;
  for (const FoldResult& r : folds) seconds += r.seconds;
  if (folds.empty()) throw tactile::InputError(o.data, "no fold at speed " + o.only_speed);
  std::printf("| mean | | %.3f | %.3f | %.3f | | %.3f | %.3f | %.3f | %.3f | | %.0f |\n",
              mean(&FoldResult::majority), mean(&FoldResult::spectral),
              mean(&FoldResult::spectral_moments), mean(&FoldResult::moments_same_input),
              mean(&FoldResult::val_accuracy), mean(&FoldResult::lstm), mean(&FoldResult::encoder),
              seconds);
  report["mean_accuracy"] = {
      {"majority", mean(&FoldResult::majority)},
      {"spectral_logistic", mean(&FoldResult::spectral)},
      {"spectral_moments_logistic", mean(&FoldResult::spectral_moments)},
      {"spectral_moments_logistic_lstm_windows", mean(&FoldResult::moments_same_input)},
      {"lstm_val", mean(&FoldResult::val_accuracy)},
      {"lstm", mean(&FoldResult::lstm)},
      {"lstm_vae_encoder", mean(&FoldResult::encoder)}};
  report["settings"] = {{"decimation", o.decimation},
                        {"center", o.center},
                        {"baseline_window", o.baseline_window},
                        {"baseline_stride", o.baseline_stride},
                        {"window", o.window},
                        {"stride", o.stride},
                        {"hidden", o.hidden},
                        {"max_epochs", o.epochs},
                        {"patience", o.patience},
                        {"min_delta", o.min_delta},
                        {"val_force", o.val_force},
                        {"seed", o.seed},
                        {"data", o.data}};
  if (!o.json.empty()) {
    tactile::geom::write_file_atomically(o.json,
                                         [&](std::ostream& out) { out << report.dump(2) << '\n'; });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Board pitch from fabricslide recordings: leave-one-speed-out cross-validation"};
  app.add_option("--data", o.data, "folder of Board*.csv recordings");
  app.add_option("--json", o.json, "write the figures as JSON here");
  app.add_option("--figures", o.figures,
                 "write confusion and training-curve PNGs into this folder");
  app.add_option("--decimation", o.decimation, "LSTM input: block-mean decimation factor")
      ->check(CLI::PositiveNumber);
  app.add_option("--window", o.window, "LSTM input: (decimated) frames per window")
      ->check(CLI::PositiveNumber);
  app.add_option("--stride", o.stride, "LSTM input: (decimated) frames between window starts")
      ->check(CLI::PositiveNumber);
  app.add_flag("--center,!--no-center", o.center,
               "LSTM input: subtract each window's channel means (default on)");
  app.add_option("--baseline-window", o.baseline_window, "baselines: raw frames per window")
      ->check(CLI::PositiveNumber);
  app.add_option("--baseline-stride", o.baseline_stride, "baselines: raw frames between starts")
      ->check(CLI::PositiveNumber);
  app.add_option("--hidden", o.hidden, "LSTM units per layer (thesis: 200)")
      ->check(CLI::PositiveNumber);
  app.add_option("--epochs", o.epochs, "maximum epochs")->check(CLI::PositiveNumber);
  app.add_option("--patience", o.patience, "early-stopping patience (epochs)")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-delta", o.min_delta, "early stopping: smallest validation-loss gain")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--val-force", o.val_force, "force level held out for early stopping");
  app.add_option("--only-speed", o.only_speed, "run only the fold that tests this speed (mm/s)");
  app.add_option("--seed", o.seed, "seed of initialisation, shuffling and dropout");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const tactile::InputError& e) {
    std::fprintf(stderr, "tactile_fabricslide_pitch: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tactile_fabricslide_pitch: internal error: %s\n", e.what());
    return 1;
  }
}
