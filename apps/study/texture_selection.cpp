// Model selection on validation against fixed recipes, on real sliding recordings
// (fabricslide, MIT licence; doc/results.md "Texture model selection on real data"):
//
//   board:  pitch 2 mm vs 10 mm, leave-one-speed-out (train F120 + F150 of three speeds,
//           validation F135 of the same speeds, test the fourth speed);
//   fabric: 7 fabrics, one recording each, split within each recording in time
//           (train / val / test = 0.6 / 0.2 / 0.2, 128 frames left out between blocks);
//   speed:  the sliding speed (5, 10, 20, 30 mm/s) of both boards, leave-one-force-out
//           (validation: the higher of the two other forces). Fixed before its first run,
//           after the selection rule, to test that rule on a task it was not made on.
//
// For each task: `--model auto` under both selection rules (one-se, the default, and loss;
// the kept candidate's validation and test top-1), the best
// candidate of each model kind on validation, the fixed spectral baseline (band powers,
// mean and std + logistic regression on raw 128-frame windows, stride 16, and at the
// kept model's windows), and, as a reference only (never used to choose), the best test
// top-1 of any candidate. Prints Markdown; --json writes the figures.
//
//   build/bin/tactile_texture_selection [--task board|fabric|both|speed] [--data DIR]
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
  double auto_val = 0, auto_test = 0;  // SelectionRule::OneStandardErrorParsimony
  std::string kept;
  double loss_rule_val = 0, loss_rule_test = 0;  // SelectionRule::BestThenLoss
  std::string loss_rule_kept;
  nlohmann::json candidates_json = nlohmann::json::array();  // val, test, parameters each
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
  std::vector<double> test_accuracy;  // reference only: no rule reads it
  for (const TrainedModel& t : sel.candidates) test_accuracy.push_back(accuracy(t.model, d, test));
  Outcome out;
  out.name = name;
  out.candidates = candidates.size();
  out.auto_val = sel.kept.val_accuracy;
  out.auto_test = test_accuracy[static_cast<std::size_t>(sel.kept_index)];
  out.kept = describe(sel.kept.recipe);
  const auto by_loss =
      static_cast<std::size_t>(kept_by_rule(sel.candidates, SelectionRule::BestThenLoss));
  out.loss_rule_val = sel.candidates[by_loss].val_accuracy;
  out.loss_rule_test = test_accuracy[by_loss];
  out.loss_rule_kept = describe(sel.candidates[by_loss].recipe);
  out.oracle_test = -1.0;
  for (const ModelKind k : kinds) {
    std::vector<TrainedModel> of_kind;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < sel.candidates.size(); ++i)
      if (sel.candidates[i].recipe.kind == k) {
        of_kind.push_back(sel.candidates[i]);
        index.push_back(i);
      }
    if (of_kind.empty()) continue;
    const std::size_t best =
        index[static_cast<std::size_t>(kept_by_rule(of_kind, SelectionRule::BestThenLoss))];
    out.per_kind.push_back(
        {std::string(to_string(k)) + ": " + describe(sel.candidates[best].recipe),
         {sel.candidates[best].val_accuracy, test_accuracy[best]}});
  }
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const TrainedModel& t = sel.candidates[i];
    out.seconds += t.seconds;
    out.candidates_json.push_back({{"recipe", describe(t.recipe)},
                                   {"val", t.val_accuracy},
                                   {"val_loss", t.val_loss},
                                   {"val_standard_error", validation_standard_error(t)},
                                   {"parameters", t.parameters},
                                   {"test", test_accuracy[i]}});
    if (test_accuracy[i] > out.oracle_test) {
      out.oracle_test = test_accuracy[i];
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
          {"auto_loss_rule",
           {{"val", r.loss_rule_val}, {"test", r.loss_rule_test}, {"kept", r.loss_rule_kept}}},
          {"every_candidate", r.candidates_json},
          {"best_per_kind_on_val", kinds},
          {"spectral_baseline_128_16", {{"val", r.baseline_val}, {"test", r.baseline_test}}},
          {"spectral_baseline_matched", {{"val", r.matched_val}, {"test", r.matched_test}}},
          {"best_test_of_any_candidate", {{"test", r.oracle_test}, {"recipe", r.oracle}}},
          {"candidates", r.candidates},
          {"seconds", r.seconds}};
}

void print(const Outcome& r) {
  std::printf("| %s | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |", r.name.c_str(), r.auto_val,
              r.auto_test, r.loss_rule_val, r.loss_rule_test, r.baseline_val, r.baseline_test);
  std::printf(" %.3f / %.3f |", r.matched_val, r.matched_test);
  for (const auto& k : r.per_kind) std::printf(" %.3f / %.3f |", k.second.first, k.second.second);
  std::printf(" %.3f | %.0f |\n", r.oracle_test, r.seconds);
  std::printf("|  | kept: %s | kept: %s | | | ", r.kept.c_str(), r.loss_rule_kept.c_str());
  for (const auto& k : r.per_kind) std::printf("%s | ", k.first.c_str());
  std::printf("%s | |\n", r.oracle.c_str());
  std::fflush(stdout);
}

struct Fold {
  std::string name;
  std::vector<int> train, val, test;
};

// Recordings whose tag `test_tag` is `test_value` test; of the others, those whose tag
// `val_tag` is `val_value` validate, the rest train.
Fold fold_by_tag(const Dataset& d, const std::string& name, const std::string& test_tag,
                 const std::string& test_value, const std::string& val_tag,
                 const std::string& val_value) {
  Fold f{name, {}, {}, {}};
  for (std::size_t i = 0; i < d.manifest.recordings.size(); ++i) {
    const DatasetEntry& e = d.manifest.recordings[i];
    if (e.tags.at(test_tag) == test_value)
      f.test.push_back(static_cast<int>(i));
    else if (e.tags.at(val_tag) == val_value)
      f.val.push_back(static_cast<int>(i));
    else
      f.train.push_back(static_cast<int>(i));
  }
  return f;
}

int run(const Options& o) {
  std::vector<ModelKind> kinds;
  {
    std::stringstream s(o.kinds);
    for (std::string k; std::getline(s, k, ',');) kinds.push_back(parse_model_kind(k, "--kinds"));
  }
  std::string header =
      "| split | auto (one-se rule) val / test | auto (loss rule) val / test | "
      "spectral baseline (128/16) val / test | spectral baseline at the kept windows |";
  std::string rule = "| --- | --- | --- | --- | --- |";
  for (const ModelKind k : kinds) {
    header += std::string(" best ") + to_string(k) + " on val: val / test |";
    rule += " --- |";
  }
  header += " best test of any candidate (reference) | s |";
  rule += " --- | --- |";
  nlohmann::json report;
  report["seed"] = o.seed;
  const auto run_folds = [&](const std::string& key, const std::string& title, const Dataset& all,
                             const std::vector<Fold>& folds) {
    std::printf("## %s (seed %llu)\n\n%s\n%s\n", title.c_str(),
                static_cast<unsigned long long>(o.seed), header.c_str(), rule.c_str());
    double auto_mean = 0, loss_mean = 0, base_mean = 0, matched_mean = 0;
    std::vector<double> kind_mean(kinds.size(), 0.0);
    for (const Fold& f : folds) {
      const Outcome r = run_split(f.name, all, f.train, f.val, f.test, kinds, o);
      print(r);
      report[key]["folds"].push_back(to_json(r));
      auto_mean += r.auto_test;
      loss_mean += r.loss_rule_test;
      base_mean += r.baseline_test;
      matched_mean += r.matched_test;
      for (std::size_t k = 0; k < r.per_kind.size() && k < kinds.size(); ++k)
        kind_mean[k] += r.per_kind[k].second.second;
    }
    if (folds.empty()) return;
    const double n = static_cast<double>(folds.size());
    std::printf("| mean test | %.3f | %.3f | %.3f | %.3f |", auto_mean / n, loss_mean / n,
                base_mean / n, matched_mean / n);
    for (double m : kind_mean) std::printf(" %.3f |", m / n);
    std::printf(" | |\n\n");
    report[key]["mean_test"] = {{"auto", auto_mean / n},
                                {"auto_loss_rule", loss_mean / n},
                                {"spectral_baseline_128_16", base_mean / n},
                                {"spectral_baseline_matched", matched_mean / n}};
  };
  if (o.task == "board" || o.task == "both") {
    const Dataset all = import_folder(o.data + "/board", "^Board(\\d+mm)_",
                                      {{"speed", "_V-(\\d+)mmps"}, {"force", "_(F\\d+)_"}});
    std::vector<Fold> folds;
    for (const std::string speed : {"5", "10", "20", "30"})
      if (o.only_speed.empty() || speed == o.only_speed)
        folds.push_back(fold_by_tag(all, speed + " mm/s", "speed", speed, "force", "F135"));
    run_folds("board", "board pitch, leave-one-speed-out", all, folds);
  }
  if (o.task == "speed") {
    // Fixed before its first run (doc/results.md): the class is the sliding speed; the
    // test force is left out, validation is the higher of the two other forces.
    const Dataset all = import_folder(o.data + "/board", "_V-(\\d+mmps)_",
                                      {{"board", "^Board(\\d+mm)_"}, {"force", "_(F\\d+)_"}});
    const std::vector<std::pair<std::string, std::string>> test_val = {
        {"F120", "F150"}, {"F135", "F150"}, {"F150", "F135"}};
    std::vector<Fold> folds;
    for (const auto& [test_force, val_force] : test_val)
      folds.push_back(fold_by_tag(all, "test " + test_force + ", val " + val_force, "force",
                                  test_force, "force", val_force));
    run_folds("speed", "sliding speed (4 classes, both boards), leave-one-force-out", all, folds);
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
  app.add_option("--task", o.task,
                 "board, fabric, both (board and fabric) or speed (sliding speed as the class)")
      ->check(CLI::IsMember({"board", "fabric", "both", "speed"}));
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
