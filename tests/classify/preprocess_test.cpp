#include "tactile/classify/preprocess.hpp"

#include <gtest/gtest.h>

#include <set>

#include "tactile/geom/error.hpp"
#include "test_data.hpp"

namespace tactile::classify {
namespace {

// 10 frames at 10 Hz: channel x = frame index, baro = 100 * (9 - frame index) (900..0),
// joint j2 still up to frame 4 and moving at 0.5 rad/s after it.
Series hand_made() {
  Series s;
  s.name = "hand";
  s.channels = {"x", "baro", "j1", "j2", "j3", "j4"};
  s.t.resize(10);
  s.values = Eigen::MatrixXd::Zero(10, 6);
  for (int f = 0; f < 10; ++f) {
    s.t[f] = 0.1 * f;
    s.values(f, 0) = f;
    s.values(f, 1) = 100.0 * (9 - f);
    s.values(f, 3) = f < 4 ? 0.0 : 0.05 * (f - 4);
  }
  return s;
}

TEST(ClassifyPreprocess, MotionAndBaroFiltersKeepMovingFramesAtOrBelow350) {
  const std::vector<bool> keep = usable_frames(hand_made(), {});
  // Central differences: frame 4 moves ((0.05 - 0) / 0.2 s = 0.25 rad/s), frames 0..3 do
  // not. Baro <= 350 keeps frames 6..9. Together: frames 6..9.
  const std::vector<bool> expected = {false, false, false, false, false,
                                      false, true,  true,  true,  true};
  EXPECT_EQ(keep, expected);
}

TEST(ClassifyPreprocess, FiltersApplyOnlyWhenTheirChannelsExist) {
  Series s = hand_made();
  FrameFilterOptions o;
  o.baro_max = 1e9;
  const std::vector<bool> motion = usable_frames(s, o);
  EXPECT_EQ(std::count(motion.begin(), motion.end(), true), 6);  // frames 4..9
  s.channels = {"x", "pressure", "a", "b", "c", "d"};            // no baro, no joints
  const std::vector<bool> all = usable_frames(s, {});
  EXPECT_EQ(std::count(all.begin(), all.end(), true), 10);
}

TEST(ClassifyPreprocess, BaroMinimumDropsLostContact) {
  FrameFilterOptions o;
  o.motion_only = false;
  o.baro_min = 150.0;
  const std::vector<bool> keep = usable_frames(hand_made(), o);
  // 150 <= baro <= 350: baro 300 (frame 6) and 200 (frame 7).
  EXPECT_EQ(keep, (std::vector<bool>{false, false, false, false, false, false, true, true, false,
                                     false}));
}

TEST(ClassifyPreprocess, WindowCountFollowsLengthAndStride) {
  EXPECT_EQ(window_count(199, 200, 50), 0u);
  EXPECT_EQ(window_count(200, 200, 50), 1u);
  EXPECT_EQ(window_count(249, 200, 50), 1u);
  EXPECT_EQ(window_count(250, 200, 50), 2u);
  EXPECT_EQ(window_count(1000, 200, 200), 5u);
}

TEST(ClassifyPreprocess, WindowsHoldConsecutiveUsableFramesOfOneRecording) {
  Series s = hand_made();
  PreprocessOptions o;
  o.filter.baro_max = 1e9;  // frames 4..9 usable (x = 4..9)
  o.window.length = 3;
  o.window.stride = 2;
  const WindowSet w = make_windows(s, {"x"}, o);
  ASSERT_EQ(w.size(), 2u);  // starts at usable frames 0 and 2: x = 4, 5, 6 and 6, 7, 8
  EXPECT_FLOAT_EQ(w.window(0)[0], 4.0f);
  EXPECT_FLOAT_EQ(w.window(1)[0], 6.0f);
  EXPECT_FLOAT_EQ(w.window(1)[2], 8.0f);
}

TEST(ClassifyPreprocess, DecimationAveragesBlocksAndDropsTheRemainder) {
  Eigen::MatrixXd frames(7, 2);
  for (int f = 0; f < 7; ++f) frames.row(f) << f, 10.0 * f;
  const Eigen::MatrixXd d = decimate(frames, 3);  // blocks 0-2, 3-5; frame 6 dropped
  ASSERT_EQ(d.rows(), 2);
  EXPECT_DOUBLE_EQ(d(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(d(1, 0), 4.0);
  EXPECT_DOUBLE_EQ(d(1, 1), 40.0);
  EXPECT_EQ(decimate(frames, 1), frames);
  EXPECT_THROW(decimate(frames, 0), InputError);
}

TEST(ClassifyPreprocess, DecimatedWindowsCountAndHoldDecimatedFrames) {
  Series s = hand_made();
  PreprocessOptions o;
  o.filter.baro_max = 1e9;  // usable x = 4..9, decimated by 2: 4.5, 6.5, 8.5
  o.decimation = 2;
  o.window.length = 2;
  o.window.stride = 1;
  const WindowSet w = make_windows(s, {"x"}, o);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_FLOAT_EQ(w.window(0)[0], 4.5f);
  EXPECT_FLOAT_EQ(w.window(0)[1], 6.5f);
  EXPECT_FLOAT_EQ(w.window(1)[1], 8.5f);
  o.window.length = 4;  // 3 decimated frames are fewer than a window
  EXPECT_THROW(make_windows(s, {"x"}, o), InputError);
  o.decimation = 0;
  o.window.length = 2;
  EXPECT_THROW(make_windows(s, {"x"}, o), InputError);
}

TEST(ClassifyPreprocess, CenteredWindowsLoseTheirLevelAndKeepTheirShape) {
  Series s = hand_made();
  PreprocessOptions o;
  o.filter.baro_max = 1e9;  // usable x = 4..9
  o.window.length = 3;
  o.window.stride = 3;
  o.window.center = true;
  const WindowSet w = make_windows(s, {"x"}, o);
  ASSERT_EQ(w.size(), 2u);  // x = 4, 5, 6 and 7, 8, 9, each minus its own mean
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_FLOAT_EQ(w.window(i)[0], -1.0f);
    EXPECT_FLOAT_EQ(w.window(i)[1], 0.0f);
    EXPECT_FLOAT_EQ(w.window(i)[2], 1.0f);
  }
}

TEST(ClassifyPreprocess, DefaultsKeepTheThesisProtocol) {
  const PreprocessOptions o;
  EXPECT_EQ(o.decimation, 1);
  EXPECT_FALSE(o.window.center);
}

TEST(ClassifyPreprocess, WindowStatisticsArePopulationMeanAndStdOfTheWindowsFrames) {
  Series s = hand_made();
  PreprocessOptions o;
  o.filter.baro_max = 1e9;  // usable x = 4..9
  o.window.length = 3;
  o.window.stride = 3;  // frames 4..9, each once
  const ChannelStats stats = fit_channel_stats(make_windows(s, {"x"}, o));
  ASSERT_EQ(stats.channels, std::vector<std::string>{"x"});
  EXPECT_NEAR(stats.mean[0], 6.5, 1e-12);
  EXPECT_NEAR(stats.stddev[0], std::sqrt(35.0 / 12.0), 1e-6);  // population std of 4..9
  EXPECT_THROW(fit_channel_stats(WindowSet{}), InputError);
}

TEST(ClassifyPreprocess, ZScoreIsFittedOnTheTrainingSplitOnly) {
  Dataset d = testing::sine_dataset(2, 4, 300, 2, 1);
  // Offset the validation recordings: the training statistics must not move.
  const ChannelStats before = fit_channel_stats(d, Split::Train, {});
  for (std::size_t i = 0; i < d.recordings.size(); ++i)
    if (d.manifest.recordings[i].split == Split::Val) d.recordings[i].values.array() += 1000.0;
  const ChannelStats after = fit_channel_stats(d, Split::Train, {});
  EXPECT_EQ(before.mean, after.mean);
  EXPECT_EQ(before.stddev, after.stddev);
  // And it is the population mean / std of the training frames.
  Eigen::MatrixXd train(0, 2);
  for (std::size_t i = 0; i < d.recordings.size(); ++i) {
    if (d.manifest.recordings[i].split != Split::Train) continue;
    Eigen::MatrixXd grown(train.rows() + d.recordings[i].values.rows(), 2);
    grown << train, d.recordings[i].values;
    train = grown;
  }
  const Eigen::RowVectorXd mean = train.colwise().mean();
  EXPECT_NEAR(after.mean[0], mean[0], 1e-12);
  EXPECT_NEAR(after.stddev[1], std::sqrt((train.col(1).array() - mean[1]).square().mean()), 1e-12);

  PreprocessOptions o;
  o.window.length = 50;
  o.window.stride = 50;
  WindowSet w = make_windows(d, Split::Train, o);
  zscore(w, after);
  double sum = 0.0;
  for (float v : w.values) sum += v;
  EXPECT_NEAR(sum / static_cast<double>(w.values.size()), 0.0, 1e-5);
}

TEST(ClassifyPreprocess, NoExecutionHasWindowsOnBothSides) {
  const Dataset d = testing::sine_dataset(2, 8, 260, 2, 3);
  PreprocessOptions o;
  o.window.length = 100;
  o.window.stride = 40;
  const WindowSet train = make_windows(d, Split::Train, o);
  const WindowSet val = make_windows(d, Split::Val, o);
  EXPECT_EQ(train.size(), 12u * 5u);  // 12 training executions x ((260 - 100) / 40 + 1)
  const std::set<std::string> a(train.execution.begin(), train.execution.end());
  for (const std::string& e : val.execution) EXPECT_EQ(a.count(e), 0u) << e;
}

TEST(ClassifyPreprocess, ExecutionSplitAcrossSidesIsRejected) {
  Dataset d = testing::sine_dataset(2, 4, 100, 1, 1);
  d.manifest.recordings[0].execution = "shared";
  d.manifest.recordings[3].execution = "shared";  // recording 3 is val, 0 is train
  EXPECT_THROW(validate_manifest(d.manifest, "m"), InputError);
  const DatasetManifest reassigned = assign_splits(d.manifest, 0.25, 0.0, 7);
  EXPECT_EQ(reassigned.recordings[0].split, reassigned.recordings[3].split);
  EXPECT_NO_THROW(validate_manifest(reassigned, "m"));
}

TEST(ClassifyPreprocess, TooFewUsableFramesAndMissingChannelsAreInputErrors) {
  const Dataset d = testing::sine_dataset(2, 4, 150, 2, 1);
  PreprocessOptions o;  // 200-frame windows
  EXPECT_THROW(make_windows(d, Split::Train, o), InputError);
  o.window.skip_short = true;
  const WindowSet w = make_windows(d, Split::Train, o);
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(w.skipped.size(), 6u);
  EXPECT_THROW(make_windows(d.recordings[0], {"c0", "missing"}, {}), InputError);
}

}  // namespace
}  // namespace tactile::classify
