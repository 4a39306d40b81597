// Issue 16: the CNN and the saveable spectral model behind TextureModel, model selection on
// validation, augmentation, normalisation, the windowing stored with a model, and
// splitting within recordings.
#include "tactile/classify/texture_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "tactile/geom/error.hpp"
#include "test_data.hpp"

namespace tactile::classify {
namespace {

namespace fs = std::filesystem;
using testing::sine_dataset;

std::string scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("classify_texture_model_" + name);
  fs::remove_all(p);
  return p.string();
}

Recipe small_recipe(ModelKind kind) {
  Recipe r;
  r.kind = kind;
  r.preprocess.window.length = 40;
  r.preprocess.window.stride = 10;
  r.architecture.hidden = 8;
  r.architecture.cnn_channels = 8;
  r.train.max_epochs = 30;
  r.train.patience = 30;
  r.train.learning_rate = 0.01;
  r.train.batch_size = 8;
  return r;
}

TEST(ClassifyAugment, CopiesAreSeededAndKeepLabels) {
  const Dataset d = sine_dataset(2, 2, 100, 2, 3);
  PreprocessOptions p;
  p.window.length = 40;
  p.window.stride = 20;
  const WindowSet w = make_windows(d, Split::Train, p);
  AugmentOptions o;
  o.copies = 2;
  const WindowSet a = augment_windows(w, o);
  const WindowSet b = augment_windows(w, o);
  ASSERT_EQ(a.size(), 3 * w.size());
  EXPECT_EQ(a.values, b.values);  // same seed, same copies
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(a.labels[i + w.size()], w.labels[i]);
  o.seed = 2;
  EXPECT_NE(augment_windows(w, o).values, a.values);
  // No crop, warp or gain: the copies are the windows.
  o.crop = o.warp = o.gain = 0.0;
  const WindowSet same = augment_windows(w, o);
  for (std::size_t i = 0; i < w.values.size(); ++i)
    EXPECT_NEAR(same.values[i + w.values.size()], w.values[i], 1e-5);
  o.copies = -1;
  EXPECT_THROW(augment_windows(w, o), InputError);
}

TEST(ClassifyNormalization, PerWindowAndPerRecording) {
  Dataset d = sine_dataset(2, 1, 100, 2, 5);
  d.recordings[0].values.array() = d.recordings[0].values.array() * 7.0 + 40.0;
  PreprocessOptions p;
  p.window.length = 20;
  p.window.stride = 20;
  p.window.normalization = Normalization::Window;
  const WindowSet w = make_windows(d, Split::Train, p);
  for (std::size_t i = 0; i < w.size(); ++i) {
    double mean = 0.0, sq = 0.0;
    for (int f = 0; f < 20; ++f) mean += w.window(i)[f * 2] / 20.0;
    for (int f = 0; f < 20; ++f) sq += std::pow(w.window(i)[f * 2] - mean, 2) / 20.0;
    EXPECT_NEAR(mean, 0.0, 1e-5);
    EXPECT_NEAR(sq, 1.0, 1e-4);
  }
  p.window.normalization = Normalization::Recording;
  p.window.length = 100;
  const WindowSet r = make_windows(d, Split::Train, p);
  double mean = 0.0;
  for (int f = 0; f < 100; ++f) mean += r.window(0)[f * 2] / 100.0;
  EXPECT_NEAR(mean, 0.0, 1e-5);
  EXPECT_EQ(parse_normalization("recording", "x"), Normalization::Recording);
  EXPECT_THROW(parse_normalization("none", "x"), InputError);
}

TEST(ClassifyPreprocessFile, StoresTheWindowingAndReadsOldFolders) {
  const std::string dir = scratch("preprocess");
  fs::create_directories(dir);
  PreprocessOptions p;
  p.window.length = 32;
  p.window.stride = 4;
  p.decimation = 4;
  p.window.center = true;
  p.window.normalization = Normalization::Window;
  write_preprocess_file(dir, p);
  const PreprocessOptions q = read_preprocess_file(dir);
  EXPECT_EQ(q.window.length, 32);
  EXPECT_EQ(q.window.stride, 4);
  EXPECT_EQ(q.decimation, 4);
  EXPECT_TRUE(q.window.center);
  EXPECT_EQ(q.window.normalization, Normalization::Window);
  EXPECT_EQ(stored_stride_or_default(q, 32), 4);
  // A file of before (filters only): nothing stored, a quarter of the window.
  std::ofstream(dir + "/preprocess.json")
      << R"({"motion_only": true, "min_joint_speed": 0.01, "baro_range": true,
             "baro_channel": "baro", "baro_max": 350, "baro_min": null})";
  const PreprocessOptions old = read_preprocess_file(dir);
  EXPECT_EQ(old.window.length, 0);
  EXPECT_EQ(old.window.normalization, Normalization::Global);
  EXPECT_EQ(stored_stride_or_default(old, 200), 50);
  fs::remove_all(dir);
}

TEST(ClassifySplitWithin, ContiguousBlocksWithGaps) {
  const Dataset d = sine_dataset(2, 1, 120, 2, 7);
  SplitWithin o;
  o.gap = 10;
  const Dataset s = split_within(d, o);
  ASSERT_EQ(s.recordings.size(), 6u);
  EXPECT_EQ(s.manifest.recordings[0].split, Split::Train);
  EXPECT_EQ(s.manifest.recordings[0].tags.at("frames"), "0-59");
  EXPECT_EQ(s.manifest.recordings[1].tags.at("frames"), "70-89");
  EXPECT_EQ(s.manifest.recordings[2].tags.at("frames"), "100-119");
  EXPECT_EQ(s.manifest.recordings[2].split, Split::Test);
  EXPECT_EQ(s.recordings[1].frames(), 20);
  EXPECT_DOUBLE_EQ(s.recordings[1].t[0], d.recordings[0].t[70]);
  EXPECT_NO_THROW(validate_manifest(s.manifest, "m"));
  const SplitWithin parsed = parse_split_within("time:0.8,0.2,0,gap=4", "x");
  EXPECT_DOUBLE_EQ(parsed.train, 0.8);
  EXPECT_EQ(parsed.gap, 4);
  EXPECT_EQ(split_within(d, parsed).recordings.size(), 4u);  // no test block
  EXPECT_THROW(parse_split_within("time:0.5,0.2,0.2", "x"), InputError);
  EXPECT_THROW(parse_split_within("0.6,0.2,0.2", "x"), InputError);
  o.gap = 100;
  EXPECT_THROW(split_within(d, o), InputError);
}

TEST(ClassifyTextureModel, SpectralAndCnnSaveLoadPredictTheSame) {
  const Dataset d = sine_dataset(2, 4, 120, 2, 11);
  for (const ModelKind kind : {ModelKind::Spectral, ModelKind::Cnn}) {
    const TrainedModel t = train_texture_model(d, recordings_in(d, Split::Train),
                                               recordings_in(d, Split::Val), small_recipe(kind));
    EXPECT_GE(t.val_accuracy, 0.9) << to_string(kind);
    const std::string dir = scratch(to_string(kind));
    t.model.save(dir);
    const TextureModel loaded = TextureModel::load(dir);
    EXPECT_EQ(loaded.kind(), kind);
    EXPECT_EQ(loaded.preprocess().window.length, 40);
    EXPECT_EQ(loaded.preprocess().window.stride, 10);
    const WindowSet w = make_windows(d, Split::Val, loaded.preprocess());
    EXPECT_TRUE(loaded.probabilities(w).isApprox(t.model.probabilities(w), 1e-5));
    if (kind == ModelKind::Cnn) {
      EXPECT_THROW(loaded.network().streaming(10), InputError);
    } else {
      EXPECT_THROW(loaded.network(), InputError);
    }
    fs::remove_all(dir);
  }
}

TEST(ClassifyTextureModel, SelectionKeepsTheBestOnValidation) {
  const Dataset d = sine_dataset(2, 4, 120, 2, 13);
  AutoGrid g;
  g.kinds = {ModelKind::Spectral};
  g.spans = {40, 200};  // 200 is longer than the recordings: left out
  g.decimations = {1, 2};
  std::vector<int> all(d.recordings.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const std::vector<Recipe> c = auto_candidates(d, all, g, Recipe{});
  // 2 decimations x (2 centrings x 3 normalisations - the centred per-window one); the
  // decimated 20-frame window still has 10 bins for 8 bands.
  ASSERT_EQ(c.size(), 10u);
  const Selection s =
      select_texture_model(d, recordings_in(d, Split::Train), recordings_in(d, Split::Val), c, {},
                           SelectionRule::BestThenLoss);
  ASSERT_EQ(s.candidates.size(), c.size());
  for (const TrainedModel& t : s.candidates) EXPECT_LE(t.val_accuracy, s.kept.val_accuracy);
  EXPECT_EQ(describe(s.kept.recipe), describe(s.candidates[s.kept_index].recipe));
  EXPECT_EQ(s.kept.parameters, s.kept.model.parameter_count());
  // Spectral: 2 channels x (8 bands + mean + std) x 2 classes + 2 biases.
  EXPECT_EQ(s.kept.parameters, 2 * 10 * 2 + 2);
  EXPECT_THROW(select_texture_model(d, recordings_in(d, Split::Train), {}, c), InputError);
}

// Copies of one trained candidate with the scores set by hand: the rule reads only
// val_accuracy, val_loss, parameters, val_windows and the windowing.
std::vector<TrainedModel> scored_candidates(const TrainedModel& t,
                                            const std::vector<std::array<double, 3>>& rows) {
  std::vector<TrainedModel> out;
  for (const auto& [accuracy, loss, parameters] : rows) {
    TrainedModel c = t;
    c.val_accuracy = accuracy;
    c.val_loss = loss;
    c.parameters = static_cast<std::int64_t>(parameters);
    out.push_back(c);
  }
  return out;
}

TEST(ClassifyTextureModel, OneStandardErrorRuleKeepsTheSimplestOfTheNearBest) {
  const Dataset d = sine_dataset(2, 4, 120, 2, 13);
  TrainedModel t =
      train_texture_model(d, recordings_in(d, Split::Train), recordings_in(d, Split::Val),
                          small_recipe(ModelKind::Spectral));
  // 80 windows of 40 frames, stride 10: 20 non-overlapping ones; a perfect score smoothed
  // to 21/22.
  t.val_windows = 80;
  const double p = 21.0 / 22.0;
  t.val_accuracy = 1.0;
  EXPECT_NEAR(validation_standard_error(t), std::sqrt(p * (1 - p) / 20.0), 1e-12);  // 0.0466
  // Rows: accuracy, loss, parameters.
  const std::vector<TrainedModel> c = scored_candidates(t, {{1.0, 0.01, 500000},
                                                            {0.96, 0.20, 35000},
                                                            {1.0, 0.05, 35000},
                                                            {0.96, 0.30, 362},
                                                            {0.90, 0.50, 100}});
  EXPECT_EQ(kept_by_rule(c, SelectionRule::BestThenLoss), 0);  // the tie's lower loss
  // Within 0.0466 of 1.0: rows 0-3; the fewest parameters among them: row 3. Row 4 has
  // fewer but is 0.10 below.
  EXPECT_EQ(kept_by_rule(c, SelectionRule::OneStandardErrorParsimony), 3);
  // Equal parameters within the band: the lower loss, then the earlier candidate.
  EXPECT_EQ(kept_by_rule(scored_candidates(t, {{1.0, 0.3, 10}, {0.97, 0.2, 10}}),
                         SelectionRule::OneStandardErrorParsimony),
            1);
  EXPECT_EQ(kept_by_rule(scored_candidates(t, {{0.97, 0.2, 10}, {1.0, 0.2, 10}}),
                         SelectionRule::OneStandardErrorParsimony),
            0);
  // More validation windows narrow the band: 0.96 is then out.
  t.val_windows = 4000;
  EXPECT_EQ(kept_by_rule(scored_candidates(t, {{1.0, 0.3, 500000}, {0.96, 0.2, 10}}),
                         SelectionRule::OneStandardErrorParsimony),
            0);
  // No validation score: unscored candidates rank below the scored ones.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kept_by_rule(scored_candidates(t, {{nan, nan, 1}, {0.5, 0.7, 100}}),
                         SelectionRule::OneStandardErrorParsimony),
            1);
  EXPECT_EQ(kept_by_rule({}, SelectionRule::OneStandardErrorParsimony), -1);
  EXPECT_EQ(parse_selection_rule("one-se", "x"), SelectionRule::OneStandardErrorParsimony);
  EXPECT_EQ(parse_selection_rule("loss", "x"), SelectionRule::BestThenLoss);
  EXPECT_THROW(parse_selection_rule("best", "--selection"), InputError);
}

}  // namespace
}  // namespace tactile::classify
