// tactile experiment section-5.5: the thesis' 2 x 2 comparison of Section 5.5 (pressure
// adjustment on/off x plain LSTM / VAE encoder head) on simulated sliding data, with the
// confusion matrices (Figures 5.10, 5.11) and the barometer and MARG plots (Figures
// 5.7-5.9). Runs in tactile-ml; the light `tactile` hands `experiment section-5.5` over.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "commands.hpp"
#include "line_plot.hpp"
#include "ml_experiments.hpp"
#include "report_util.hpp"
#include "tactile/classify/classifier.hpp"
#include "tactile/classify/metrics.hpp"
#include "tactile/classify/plots.hpp"
#include "tactile/classify/preprocess.hpp"
#include "tactile/classify/spectral_baseline.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/sense/recording_csv.hpp"
#include "texture_collect.hpp"

namespace tactile::cli {
namespace {

namespace fs = std::filesystem;
using namespace tactile::classify;

struct CellResult {
  double plain = 0.0;  // test top-1 (the split early stopping never saw)
  double encoder = 0.0;
  double val_plain = 0.0;  // validation top-1 (early stopping selected on it)
  double val_encoder = 0.0;
  // Band powers + logistic per channel group, test top-1: "baro" is the barometer-only
  // control, "no_baro" the classifier without the barometer channel.
  std::vector<std::pair<std::string, double>> spectral;
  nlohmann::json pressure;  // PressureShares::to_json of the data set
  std::size_t train_windows = 0;
  std::size_t val_windows = 0;
  std::size_t test_windows = 0;
  double seconds = 0.0;
};

double spectral_of(const CellResult& r, const std::string& group) {
  for (const auto& [name, a] : r.spectral)
    if (name == group) return a;
  return 0.0;
}

// The windows' channels named in `keep`, in that order (for per-group baselines).
WindowSet select_channels(const WindowSet& w, const std::vector<std::string>& keep) {
  WindowSet out = w;
  out.channels = keep;
  out.values.clear();
  std::vector<std::size_t> index;
  for (const std::string& c : keep)
    index.push_back(static_cast<std::size_t>(std::find(w.channels.begin(), w.channels.end(), c) -
                                             w.channels.begin()));
  for (std::size_t i = 0; i < w.size(); ++i)
    for (int t = 0; t < w.length; ++t)
      for (std::size_t c : index)
        out.values.push_back(w.window(i)[static_cast<std::size_t>(t) * w.channel_count() + c]);
  return out;
}

// How separable the windows are without a network: log band powers (with window mean and
// std) and a logistic regression per channel group, fitted on train, test top-1. "baro"
// and "no_baro" are the controls: a classifier that sees the barometer alone (its level
// and spectrum) and one that sees every channel but the barometer.
std::vector<std::pair<std::string, double>> spectral_separability(const WindowSet& train,
                                                                  const WindowSet& val) {
  std::vector<std::string> no_baro;
  for (const std::string& c : train.channels)
    if (c != "baro") no_baro.push_back(c);
  const std::vector<std::pair<std::string, std::vector<std::string>>> groups = {
      {"acc", {"ax", "ay", "az"}}, {"gyro", {"gx", "gy", "gz"}}, {"mag", {"mx", "my", "mz"}},
      {"baro", {"baro"}},          {"no_baro", no_baro},         {"all", train.channels}};
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, channels] : groups) {
    const WindowSet a = select_channels(train, channels), b = select_channels(val, channels);
    LogisticRegression lr;
    lr.fit(spectral_features(a, {}), a.labels, static_cast<int>(a.classes.size()));
    const ConfusionMatrix cm =
        confusion_matrix(b.labels, lr.predict(spectral_features(b, {})), b.classes);
    out.emplace_back(name, cm.accuracy());
  }
  return out;
}

// One row of the comparison: collect, train the plain classifier, then the encoder head.
CellResult run_condition(const Section55Options& f, bool adjust, const std::string& name) {
  const auto start = std::chrono::steady_clock::now();
  CollectOptions c = f.collect;
  c.adjust = adjust;
  c.seed = f.seed;
  const std::string dir = (fs::path(f.output) / ("data-" + name)).string();
  PressureShares shares;
  collect_texture_dataset(dir, c, &shares);
  const Dataset d = read_dataset(dir);
  // The thesis' barometer filter (baro <= 350). Not its motion filter: the simulated joints
  // are encoder ticks, and at 6 mm/s a joint moves one tick every ~6 frames, so the
  // two-frame central difference reads 0 on ~17 % of the sliding frames, scattered, and
  // dropping them splices the series and blurs the slip timing (doc/results.md). The
  // 0.25 s standing at each end stays in instead.
  PreprocessOptions p;
  p.filter.motion_only = false;
  p.window.length = 200;
  p.window.stride = f.stride;
  p.window.skip_short = true;  // an execution that lost contact or pressed too hard
  p.window.center = f.center;
  const WindowSet train = make_windows(d, Split::Train, p);
  const WindowSet val = make_windows(d, Split::Val, p);
  const WindowSet test = make_windows(d, Split::Test, p);
  if (train.size() == 0 || val.size() == 0 || test.size() == 0)
    throw InputError("section-5.5", name + ": train, validation and test need a window each");
  const ChannelStats stats =
      f.center ? fit_channel_stats(train) : fit_channel_stats(d, Split::Train, p.filter);
  ClassifierArchitecture arch;
  arch.hidden = f.hidden;
  TextureClassifier model(d.manifest.channels, d.manifest.classes, stats, 200, arch, f.seed);
  TrainOptions t;
  t.max_epochs = f.epochs;
  t.patience = f.patience;
  t.threads = f.threads;
  t.seed = f.seed;
  t.max_grad_norm = f.max_grad_norm;
  t.on_epoch = [&](const EpochRecord& e) {
    std::fprintf(stderr,
                 "%s: epoch %d/%d  train loss %.3f acc %.3f  val loss %.3f acc %.3f  (%.0f s)\n",
                 name.c_str(), e.epoch, f.epochs, e.train_loss, e.train_accuracy, e.val_loss,
                 e.val_accuracy, e.seconds);
  };
  model.train(train, val, t);
  t.on_epoch = nullptr;
  EncoderOptions e;
  e.seed = f.seed;
  e.head = t;
  e.max_epochs = f.epochs;
  e.patience = f.patience;
  model.train_encoder(train, val, e);
  CellResult r;
  r.spectral = spectral_separability(train, test);
  r.pressure = shares.to_json();
  r.train_windows = train.size();
  r.val_windows = val.size();
  r.test_windows = test.size();
  for (Head head : {Head::Plain, Head::Encoder}) {
    const ConfusionMatrix cm =
        confusion_matrix(test.labels, model.predict(test, head), test.classes);
    const ConfusionMatrix cv = confusion_matrix(val.labels, model.predict(val, head), val.classes);
    (head == Head::Plain ? r.plain : r.encoder) = cm.accuracy();
    (head == Head::Plain ? r.val_plain : r.val_encoder) = cv.accuracy();
    const std::string h = to_string(head);
    write_confusion_png((fs::path(f.output) / ("confusion-" + name + "-" + h + ".png")).string(),
                        cm, name + ", " + h + " head, test");
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%s: test plain %.3f, encoder %.3f; val plain %.3f, encoder %.3f (%zu train / %zu val / "
      "%zu test windows, %.0f s); spectral (test):",
      name.c_str(), r.plain, r.encoder, r.val_plain, r.val_encoder, r.train_windows, r.val_windows,
      r.test_windows, r.seconds);
  for (const auto& [group, a] : r.spectral) std::printf(" %s %.3f", group.c_str(), a);
  std::printf("\n");
  std::fflush(stdout);
  return r;
}

nlohmann::json cell_to_json(const CellResult& r) {
  nlohmann::json spectral;
  for (const auto& [group, a] : r.spectral) spectral[group] = a;
  return {{"plain", r.plain},
          {"spectral_baseline", spectral},
          {"encoder", r.encoder},
          {"val_plain", r.val_plain},
          {"val_encoder", r.val_encoder},
          {"pressure", r.pressure},
          {"train_windows", r.train_windows},
          {"val_windows", r.val_windows},
          {"test_windows", r.test_windows},
          {"seconds", r.seconds}};
}

// A condition run in a child process (run_conditions). Its result, or its error, comes back
// in a file: the spectral groups as pairs, to keep their order.
struct ChildCondition {
  pid_t pid = -1;
  std::string result_path;
};

ChildCondition start_condition_in_child(const Section55Options& f, bool adjust,
                                        const std::string& name) {
  ChildCondition c{-1, (fs::path(f.output) / ("." + name + "-result.json")).string()};
  std::fflush(stdout);
  std::fflush(stderr);
  c.pid = fork();
  if (c.pid < 0)
    throw tactile::Error("section-5.5", "cannot start a process for the " + name + " condition");
  if (c.pid > 0) return c;
  nlohmann::json out;
  int code = 0;
  try {
    const CellResult r = run_condition(f, adjust, name);
    out = cell_to_json(r);
    out["spectral_baseline"] = r.spectral;
  } catch (const tactile::Error& e) {
    out = {{"where", e.where()}, {"reason", e.reason()}};
    code = 2;
  } catch (const std::exception& e) {
    out = {{"where", name}, {"reason", e.what()}};
    code = 1;
  }
  try {
    write_json(c.result_path, out);
  } catch (...) {
    code = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(code);
}

CellResult finish_condition(const ChildCondition& c) {
  int status = 0;
  waitpid(c.pid, &status, 0);
  std::ifstream in(c.result_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw tactile::Error(c.result_path, "the condition's process ended without a result");
  }
  fs::remove(c.result_path);
  if (j.contains("reason")) {
    const std::string where = j.at("where").get<std::string>();
    const std::string reason = j.at("reason").get<std::string>();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) throw tactile::InputError(where, reason);
    throw tactile::Error(where, reason);
  }
  CellResult r;
  r.plain = j.at("plain").get<double>();
  r.encoder = j.at("encoder").get<double>();
  r.val_plain = j.at("val_plain").get<double>();
  r.val_encoder = j.at("val_encoder").get<double>();
  r.pressure = j.at("pressure");
  r.test_windows = j.at("test_windows").get<std::size_t>();
  r.spectral = j.at("spectral_baseline").get<std::vector<std::pair<std::string, double>>>();
  r.train_windows = j.at("train_windows").get<std::size_t>();
  r.val_windows = j.at("val_windows").get<std::size_t>();
  r.seconds = j.at("seconds").get<double>();
  return r;
}

// Both conditions side by side on two cores: the adjusted one in a forked child process, the
// unadjusted one here. Each process has its own LibTorch generator, so the results are
// those of running the two one after the other (in one process, two trainings side by side
// would share the dropout's generator and not be reproducible). The command alone forks
// before LibTorch has run anything; the pipeline forks after its PPO stages, and the child
// sets its own thread counts before it trains (tests/cli/pipeline.sh runs that path).
std::pair<CellResult, CellResult> run_conditions(const Section55Options& f) {
  const ChildCondition adjusted = start_condition_in_child(f, true, "adjusted");
  CellResult off;
  try {
    off = run_condition(f, false, "unadjusted");
  } catch (...) {
    // The run has failed: stop the other condition instead of waiting minutes for a result
    // nobody reads, and report this error, not the child's.
    kill(adjusted.pid, SIGTERM);
    waitpid(adjusted.pid, nullptr, 0);
    std::error_code ignored;
    fs::remove(adjusted.result_path, ignored);
    throw;
  }
  return {finish_condition(adjusted), off};
}

// Figures 5.7-5.9: the barometer during one execution per texture with and without
// adjustment, and the MARG channels of one adjusted execution per texture: the first
// training execution of trajectory t1 in each data set.
void write_signal_figures(const Section55Options& f) {
  std::vector<PlotSeries> baro_on, baro_off, acc, gyro, mag;
  for (const std::string& texture : f.collect.textures) {
    for (bool adjust : {true, false}) {
      const fs::path file = fs::path(f.output) / (adjust ? "data-adjusted" : "data-unadjusted") /
                            (texture + "_t1_train_01.csv");
      const sense::Recording recording = sense::read_recording_csv(file.string());
      PlotSeries b{texture, {}, {}};
      PlotSeries ax{texture + " ax", {}, {}}, gy{texture + " gy", {}, {}},
          mx{texture + " mx", {}, {}};
      for (const sense::SensorFrame& fr : recording.frames) {
        b.x.push_back(fr.t);
        b.y.push_back(fr.baro);
        ax.x.push_back(fr.t);
        ax.y.push_back(fr.acc.x());
        gy.x.push_back(fr.t);
        gy.y.push_back(fr.gyro.y());
        mx.x.push_back(fr.t);
        mx.y.push_back(fr.mag.x());
      }
      (adjust ? baro_on : baro_off).push_back(b);
      if (adjust) {
        acc.push_back(ax);
        gyro.push_back(gy);
        mag.push_back(mx);
      }
    }
  }
  auto plot = [&](const char* file, const std::vector<PlotSeries>& series, const char* title,
                  const char* y) {
    LinePlotOptions o;
    o.title = title;
    o.x_label = "t (s)";
    o.y_label = y;
    write_line_plot_png((fs::path(f.output) / file).string(), series, o);
  };
  plot("fig-5.7-baro-adjusted.png", baro_on, "Barometer with pressure adjustment (Fig 5.7)",
       "baro (counts)");
  plot("fig-5.8-baro-unadjusted.png", baro_off, "Barometer without adjustment (Fig 5.8)",
       "baro (counts)");
  plot("fig-5.9-acc-x.png", acc, "Accelerometer x while sliding (Fig 5.9)", "acc x (m/s^2)");
  plot("fig-5.9-gyro-y.png", gyro, "Gyroscope y while sliding (Fig 5.9)", "gyro y (rad/s)");
  plot("fig-5.9-mag-x.png", mag, "Magnetometer x while sliding (Fig 5.9)", "mag x (uT)");
}

// What run_section55 wrote, for the caller's report.
ExperimentFiles section55_files(const std::string& markdown) {
  ExperimentFiles files;
  files.tables.push_back(
      {"Section 5.5 in simulation: texture recognition, with/without "
       "adjustment x plain/encoder (thesis beside)",
       "section-5.5.md", "section-5.5.json"});
  files.figures = {
      {"confusion-adjusted-plain.png", "Figure 5.10: confusion matrix, with adjustment, LSTM"},
      {"confusion-adjusted-encoder.png",
       "Figure 5.11: confusion matrix, with adjustment, LSTM + VAE encoder"},
      {"confusion-unadjusted-plain.png", "Confusion matrix without adjustment, LSTM"},
      {"confusion-unadjusted-encoder.png",
       "Confusion matrix without adjustment, LSTM + VAE encoder"},
      {"fig-5.7-baro-adjusted.png", "Figure 5.7: barometer while sliding, with adjustment"},
      {"fig-5.8-baro-unadjusted.png", "Figure 5.8: barometer while sliding, without adjustment"},
      {"fig-5.9-acc-x.png", "Figure 5.9: accelerometer x while sliding"},
      {"fig-5.9-gyro-y.png", "Figure 5.9: gyroscope y while sliding"},
      {"fig-5.9-mag-x.png", "Figure 5.9: magnetometer x while sliding"},
  };
  files.text = markdown;
  return files;
}

}  // namespace

ExperimentFiles run_section55(Section55Options f) {
  if (f.quick) {
    f.collect.runs = 3;
    f.collect.val_runs = 2;
    f.collect.test_runs = 2;
    f.collect.trajectories = 1;
    f.hidden = 16;
    f.epochs = 6;
    f.patience = 3;
    f.stride = 100;
  }
  fs::create_directories(f.output);
  const auto [on, off] = run_conditions(f);
  write_signal_figures(f);
  // Top level: the four test accuracies, their validation counterparts, the controls, the
  // pressure distributions and the waypoints (doc/formats.md "section-5.5.json").
  nlohmann::json j = {
      {"adjusted", cell_to_json(on)},
      {"unadjusted", cell_to_json(off)},
      {"split", "test"},
      {"waypoints", f.collect.waypoints},
      {"validation",
       {{"adjusted", {{"plain", on.val_plain}, {"encoder", on.val_encoder}}},
        {"unadjusted", {{"plain", off.val_plain}, {"encoder", off.val_encoder}}}}},
      {"controls",
       {{"baro_only",
         {{"adjusted", spectral_of(on, "baro")}, {"unadjusted", spectral_of(off, "baro")}}},
        {"no_baro",
         {{"adjusted", spectral_of(on, "no_baro")}, {"unadjusted", spectral_of(off, "no_baro")}}},
        {"all_channels",
         {{"adjusted", spectral_of(on, "all")}, {"unadjusted", spectral_of(off, "all")}}},
        {"chance", 1.0 / static_cast<double>(f.collect.textures.size())},
        {"model", "band powers + mean/std per channel, logistic regression"}}},
      {"pressure", {{"adjusted", on.pressure}, {"unadjusted", off.pressure}}},
      {"thesis",
       {{"adjusted", {{"plain", 0.87}, {"encoder", 0.91}}},
        {"unadjusted", {{"plain", 0.57}, {"encoder", 0.63}}}}},
      {"settings",
       {{"quick", f.quick},
        {"runs", f.collect.runs},
        {"val_runs", f.collect.val_runs},
        {"test_runs", f.collect.test_runs},
        {"trajectories", f.collect.trajectories},
        {"waypoints", f.collect.waypoints},
        {"arm_drag", f.collect.simulation.arm_drag.on},
        {"hidden", f.hidden},
        {"epochs", f.epochs},
        {"patience", f.patience},
        {"stride", f.stride},
        {"center", f.center},
        {"max_grad_norm", f.max_grad_norm},
        {"seed", f.seed}}}};
  write_json((fs::path(f.output) / "section-5.5.json").string(), j);
  std::ostringstream md;
  md.precision(3);
  auto share = [](const nlohmann::json& p, const char* key) { return p.at(key).get<double>(); };
  md << "# Section 5.5: test top-1 (simulation, seed " << f.seed << ", " << f.collect.waypoints
     << " waypoints)\n\n"
     << "| pressure adjustment | plain LSTM | VAE encoder | val plain | val encoder | band powers "
        "+ logistic | barometer only | without barometer | thesis plain | thesis encoder |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [label, r, tp, te] :
       {std::tuple<const char*, const CellResult*, double, double>{"with", &on, 0.87, 0.91},
        {"without", &off, 0.57, 0.63}}) {
    md << "| " << label << " | " << r->plain << " | " << r->encoder << " | " << r->val_plain
       << " | " << r->val_encoder << " | " << spectral_of(*r, "all") << " | "
       << spectral_of(*r, "baro") << " | " << spectral_of(*r, "no_baro") << " | " << tp << " | "
       << te << " |\n";
  }
  md << "\nShare of frames by barometer level (counts):\n\n"
     << "| pressure adjustment | < 5 | 5-150 | 150-250 | 250-350 | > 350 | arm standing |\n"
     << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [label, r] :
       {std::pair<const char*, const CellResult*>{"with", &on}, {"without", &off}}) {
    md << "| " << label << " | " << share(r->pressure, "below_5") << " | "
       << share(r->pressure, "5_150") << " | " << share(r->pressure, "150_250") << " | "
       << share(r->pressure, "250_350") << " | " << share(r->pressure, "above_350") << " | "
       << share(r->pressure, "stuck") << " |\n";
  }
  geom::write_file_atomically((fs::path(f.output) / "section-5.5.md").string(),
                              [&](std::ostream& out) { out << md.str(); });
  return section55_files(md.str());
}

Command add_section55_command(CLI::App& experiment) {
  auto f = std::make_shared<Section55Options>();
  CLI::App* app = experiment.add_subcommand(
      "section-5.5", "Texture recognition with/without pressure adjustment x plain/encoder");
  app->add_option("-o,--output", f->output, "run folder")->required();
  app->add_flag("--quick", f->quick, "reduced CI variant (under 2 minutes)");
  app->add_option("--runs", f->collect.runs, "training executions per trajectory")
      ->check(CLI::PositiveNumber);
  app->add_option("--val-runs", f->collect.val_runs, "validation executions per trajectory")
      ->check(CLI::PositiveNumber);
  app->add_flag("--arm-drag,!--no-arm-drag", f->collect.simulation.arm_drag.on,
                "the arm's friction drag on the pressed module (doc/simulators.md \"Sliding\")");
  app->add_option("--trajectories", f->collect.trajectories, "trajectories per texture")
      ->check(CLI::PositiveNumber);
  add_waypoint_options(*app, f->collect);
  app->add_option("--hidden", f->hidden, "LSTM units per layer")->check(CLI::PositiveNumber);
  app->add_option("--epochs", f->epochs, "maximum epochs")->check(CLI::PositiveNumber);
  app->add_option("--patience", f->patience, "early stopping patience")->check(CLI::PositiveNumber);
  app->add_option("--stride", f->stride, "frames between training windows")
      ->check(CLI::PositiveNumber);
  app->add_option("--threads", f->threads, "LibTorch threads")->check(CLI::PositiveNumber);
  app->add_option("--clip", f->max_grad_norm,
                  "clip each step's gradient to this L2 norm (0: off, the thesis' Keras default)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--seed", f->seed, "seed of data and training");
  app->add_flag("--center,!--no-center", f->center,
                "subtract each window's per-channel mean before the LSTM (the pose's gravity "
                "and field; doc/texture.md)");
  return {app, [f] { return print_experiment_result(run_section55(*f)); }};
}

}  // namespace tactile::cli
