// Model selection on validation against fixed recipes, on real sliding recordings
// (fabricslide, MIT licence; doc/results.md "Texture model selection on real data"):
//
//   board:  pitch 2 mm vs 10 mm, leave-one-speed-out (train F120 + F150 of three speeds,
//           validation F135 of the same speeds, test the fourth speed);
//   fabric: 7 fabrics, one recording each, split within each recording in time
//           (train / val / test = 0.6 / 0.2 / 0.2, 128 frames left out between blocks).
//
// For each task: `--model auto` (the kept candidate's validation and test top-1), the best
// candidate of each model kind on validation, the fixed spectral baseline (band powers,
// mean and std + logistic regression on raw 128-frame windows, stride 16, and at the
// kept model's windows), and, as a reference only (never used to choose), the best test
// top-1 of any candidate. Prints Markdown; --json writes the figures.
//
//   build/bin/tactile_texture_selection [--task board|fabric|both] [--data DIR]
//       [--json PATH] [--seed 1] [--kinds spectral,cnn,lstm] [--only-speed V]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tactile/classify/import.hpp"
#include "tactile/classify/metrics.hpp"
#include "tactile/classify/texture_model.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tactile::classify;

struct Options {
  std::string data = std::string(TACTILE_SHARED_DIR) + "/data/tactile/fabricslide";
  std::string task = "both";
  std::string json;
  std::string kinds = "spectral,cnn,lstm";
  std::string only_speed;
  std::uint64_t seed = 1;
  bool quiet = false;
};

// The `tactile texture train --model auto` recipe base (its defaults).
Recipe default_base(std::uint64_t seed) {
  Recipe r;
  r.train.seed = seed;
  r.augment.copies = 1;
  r.augment.seed = seed;
  return r;
}

double accuracy(const TextureModel& m, const Dataset& d, const std::vector<int>& recs,
                int stride = 0) {
  PreprocessOptions p = m.preprocess();
  if (stride > 0) p.window.stride = stride;
  p.window.skip_short = true;
  const WindowSet w = make_windows(d, recs, p);
  if (w.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return confusion_matrix(w.labels, m.predict(w), w.classes).accuracy();
}

// The fixed spectral baseline: band powers + mean/std, logistic, on the given windowing.
std::pair<double, double> spectral_baseline(const Dataset& d, const std::vector<int>& train,
                                            const std::vector<int>& val,
                                            const std::vector<int>& test, int window, int stride,
                                            int decimation) {
  Recipe r;
  r.kind = ModelKind::Spectral;
  r.preprocess.window.length = window;
  r.preprocess.window.stride = stride;
  r.preprocess.decimation = decimation;
  const TrainedModel t = train_texture_model(d, train, val, r);
  return {t.val_accuracy, accuracy(t.model, d, test)};
}

struct Outcome {
  std::string name;
  double auto_val = 0, auto_test = 0;
  std::string kept;
  std::vector<std::pair<std::string, std::pair<double, double>>> per_kind;  // val, test
  double baseline_val = 0, baseline_test = 0;                               // 128 / 16 raw
  double matched_val = 0, matched_test = 0;  // at the kept model's windowing
  double oracle_test = 0;
  std::string oracle;
  double seconds = 0;
  std::size_t candidates = 0;
};

Outcome run_split(const std::string& name, const Dataset& d, const std::vector<int>& train,
                  const std::vector<int>& val, const std::vector<int>& test,
                  const std::vector<ModelKind>& kinds, const Options& o) {
  AutoGrid grid;
  grid.kinds = kinds;
  std::vector<int> all(d.recordings.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const std::vector<Recipe> candidates = auto_candidates(d, all, grid, default_base(o.seed));
  const Selection sel = select_texture_model(d, train, val, candidates, [&](const TrainedModel& t) {
    if (!o.quiet)
      std::fprintf(stderr, "  %s: val %.3f loss %.3f (%.1f s) %s\n", name.c_str(), t.val_accuracy,
                   t.val_loss, t.seconds, describe(t.recipe).c_str());
  });
  Outcome out;
  out.name = name;
  out.candidates = candidates.size();
  out.auto_val = sel.kept.val_accuracy;
  out.auto_test = accuracy(sel.kept.model, d, test);
  out.kept = describe(sel.kept.recipe);
  out.oracle_test = -1.0;
  for (const ModelKind k : kinds) {
    const TrainedModel* best = nullptr;
    for (const TrainedModel& t : sel.candidates) {
      if (t.recipe.kind != k) continue;
      if (!best || t.val_accuracy > best->val_accuracy + 1e-12 ||
          (std::abs(t.val_accuracy - best->val_accuracy) <= 1e-12 && t.val_loss < best->val_loss))
        best = &t;
    }
    if (best)
      out.per_kind.push_back({std::string(to_string(k)) + ": " + describe(best->recipe),
                              {best->val_accuracy, accuracy(best->model, d, test)}});
  }
  for (const TrainedModel& t : sel.candidates) {
    out.seconds += t.seconds;
    const double a = accuracy(t.model, d, test);  // reference only, chosen on nothing
    if (a > out.oracle_test) {
      out.oracle_test = a;
      out.oracle = describe(t.recipe);
    }
  }
  const auto b = spectral_baseline(d, train, val, test, 128, 16, 1);
  out.baseline_val = b.first;
  out.baseline_test = b.second;
  const PreprocessOptions& kp = sel.kept.model.preprocess();
  const auto m =
      spectral_baseline(d, train, val, test, kp.window.length, kp.window.stride, kp.decimation);
  out.matched_val = m.first;
  out.matched_test = m.second;
  return out;
}

Dataset import_folder(const std::string& dir, const std::string& prefix_regex,
                      const std::vector<std::pair<std::string, std::string>>& tags) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".csv") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw tactile::InputError(dir, "no CSV recordings");
  ImportOptions import;
  import.columns = parse_column_mapping("t=timestamp*0.001,*");
  import.label_regex = prefix_regex;
  import.tag_regexes = tags;
  import.source = "fabricslide (MIT): " + dir;
  return import_recordings(files, import);
}

nlohmann::json to_json(const Outcome& r) {
  nlohmann::json kinds = nlohmann::json::array();
  for (const auto& k : r.per_kind)
    kinds.push_back({{"recipe", k.first}, {"val", k.second.first}, {"test", k.second.second}});
  return {{"name", r.name},
          {"auto", {{"val", r.auto_val}, {"test", r.auto_test}, {"kept", r.kept}}},
          {"best_per_kind_on_val", kinds},
          {"spectral_baseline_128_16", {{"val", r.baseline_val}, {"test", r.baseline_test}}},
          {"spectral_baseline_matched", {{"val", r.matched_val}, {"test", r.matched_test}}},
          {"best_test_of_any_candidate", {{"test", r.oracle_test}, {"recipe", r.oracle}}},
          {"candidates", r.candidates},
          {"seconds", r.seconds}};
}

void print(const Outcome& r) {
  std::printf("| %s | %.3f / %.3f | %.3f / %.3f |", r.name.c_str(), r.auto_val, r.auto_test,
              r.baseline_val, r.baseline_test);
  std::printf(" %.3f / %.3f |", r.matched_val, r.matched_test);
  for (const auto& k : r.per_kind) std::printf(" %.3f / %.3f |", k.second.first, k.second.second);
  std::printf(" %.3f | %.0f |\n", r.oracle_test, r.seconds);
  std::printf("|  | kept: %s | | | ", r.kept.c_str());
  for (const auto& k : r.per_kind) std::printf("%s | ", k.first.c_str());
  std::printf("%s | |\n", r.oracle.c_str());
  std::fflush(stdout);
}

int run(const Options& o) {
  std::vector<ModelKind> kinds;
  {
    std::stringstream s(o.kinds);
    for (std::string k; std::getline(s, k, ',');) kinds.push_back(parse_model_kind(k, "--kinds"));
  }
  std::string header =
      "| split | auto val / test | spectral baseline (128/16) val / test | "
      "spectral baseline at the kept windows |";
  std::string rule = "| --- | --- | --- | --- |";
  for (const ModelKind k : kinds) {
    header += std::string(" best ") + to_string(k) + " on val: val / test |";
    rule += " --- |";
  }
  header += " best test of any candidate (reference) | s |";
  rule += " --- | --- |";
  nlohmann::json report;
  report["seed"] = o.seed;
  if (o.task == "board" || o.task == "both") {
    const Dataset all = import_folder(o.data + "/board", "^Board(\\d+mm)_",
                                      {{"speed", "_V-(\\d+)mmps"}, {"force", "_(F\\d+)_"}});
    std::printf("## board pitch, leave-one-speed-out (seed %llu)\n\n%s\n%s\n",
                static_cast<unsigned long long>(o.seed), header.c_str(), rule.c_str());
    double auto_mean = 0, base_mean = 0, matched_mean = 0;
    int folds = 0;
    std::vector<double> kind_mean(kinds.size(), 0.0);
    for (const std::string speed : {"5", "10", "20", "30"}) {
      if (!o.only_speed.empty() && speed != o.only_speed) continue;
      std::vector<int> train, val, test;
      for (std::size_t i = 0; i < all.manifest.recordings.size(); ++i) {
        const DatasetEntry& e = all.manifest.recordings[i];
        if (e.tags.at("speed") == speed)
          test.push_back(static_cast<int>(i));
        else if (e.tags.at("force") == "F135")
          val.push_back(static_cast<int>(i));
        else
          train.push_back(static_cast<int>(i));
      }
      const Outcome r = run_split(speed + " mm/s", all, train, val, test, kinds, o);
      print(r);
      report["board"]["folds"].push_back(to_json(r));
      auto_mean += r.auto_test;
      base_mean += r.baseline_test;
      matched_mean += r.matched_test;
      for (std::size_t k = 0; k < r.per_kind.size() && k < kinds.size(); ++k)
        kind_mean[k] += r.per_kind[k].second.second;
      ++folds;
    }
    if (folds > 0) {
      std::printf("| mean test | %.3f | %.3f | %.3f |", auto_mean / folds, base_mean / folds,
                  matched_mean / folds);
      for (double m : kind_mean) std::printf(" %.3f |", m / folds);
      std::printf(" | |\n\n");
      report["board"]["mean_test"] = {{"auto", auto_mean / folds},
                                      {"spectral_baseline_128_16", base_mean / folds},
                                      {"spectral_baseline_matched", matched_mean / folds}};
    }
  }
  if (o.task == "fabric" || o.task == "both") {
    const Dataset raw = import_folder(o.data + "/fabric", "^([A-Za-z]+)_F", {});
    const Dataset d = split_within(raw, SplitWithin{});
    std::printf(
        "## 7 fabrics, split within recordings (time:0.6,0.2,0.2, gap 128; seed %llu)\n\n"
        "%s\n%s\n",
        static_cast<unsigned long long>(o.seed), header.c_str(), rule.c_str());
    const Outcome r =
        run_split("fabric", d, recordings_in(d, Split::Train), recordings_in(d, Split::Val),
                  recordings_in(d, Split::Test), kinds, o);
    print(r);
    report["fabric"] = to_json(r);
  }
  if (!o.json.empty())
    tactile::geom::write_file_atomically(o.json,
                                         [&](std::ostream& out) { out << report.dump(2) << '\n'; });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Texture model selection on validation, on fabricslide's board and fabric tasks"};
  app.add_option("--data", o.data, "fabricslide folder (board/, fabric/)");
  app.add_option("--task", o.task, "board, fabric or both")
      ->check(CLI::IsMember({"board", "fabric", "both"}));
  app.add_option("--json", o.json, "write the figures as JSON here");
  app.add_option("--kinds", o.kinds, "model kinds of the selection (comma-separated)");
  app.add_option("--only-speed", o.only_speed, "board: run only the fold of this speed (mm/s)");
  app.add_option("--seed", o.seed, "seed of the networks and the augmentation");
  app.add_flag("-q,--quiet", o.quiet, "no per-candidate progress");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const tactile::InputError& e) {
    std::fprintf(stderr, "tactile_texture_selection: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tactile_texture_selection: internal error: %s\n", e.what());
    return 1;
  }
}
