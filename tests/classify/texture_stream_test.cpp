// TextureStream (texture_stream.hpp): frames one at a time give the windowed path's
// windows and probabilities, with the joint-speed and barometer filters and decimation
// applied as usable_frames does; models that cannot stream and bad frames are refused.
#include "tactile/classify/texture_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tactile/geom/error.hpp"
#include "test_data.hpp"

namespace tactile::classify {
namespace {

TextureModel tiny_lstm(int decimation) {
  const Dataset d = testing::sine_dataset(2, 2, 160, 2, 5);
  Recipe r;
  r.kind = ModelKind::Lstm;
  r.preprocess.decimation = decimation;
  r.preprocess.window.length = 20;
  r.preprocess.window.stride = 5;
  r.architecture.hidden = 6;
  r.train.max_epochs = 2;
  r.train.batch_size = 8;
  std::vector<int> all;
  for (std::size_t i = 0; i < d.manifest.recordings.size(); ++i) all.push_back(static_cast<int>(i));
  return train_texture_model(d, all, {}, r).model;
}

// c0, c1 as the training data, a barometer that passes 350 for a while and joints that
// stand still twice: both filters drop frames.
Series filtered_series() {
  Series s = testing::sine_series("stream", 1, 300, 2, 9);
  s.channels.insert(s.channels.end(), {"baro", "j1", "j2", "j3", "j4"});
  s.values.conservativeResize(Eigen::NoChange, 7);
  double q = 0.0;
  for (Eigen::Index i = 0; i < s.frames(); ++i) {
    const bool still = (i >= 60 && i < 90) || (i >= 200 && i < 215);
    if (!still) q += 0.002;  // 0.2 rad/s at 100 Hz, above the 0.01 rad/s threshold
    s.values(i, 2) = (i >= 130 && i < 150) ? 400.0 : 200.0;
    for (int k = 0; k < 4; ++k) s.values(i, 3 + k) = q * (k + 1);
  }
  return s;
}

std::vector<TextureStreamResult> stream_all(TextureStream& stream, const Series& s) {
  std::vector<TextureStreamResult> out;
  for (Eigen::Index i = 0; i < s.frames(); ++i)
    if (auto r = stream.push(s.t[i], s.values.row(i).transpose())) out.push_back(*r);
  if (auto r = stream.finish()) out.push_back(*r);
  return out;
}

TEST(TextureStream, GivesTheWindowedPathsWindowsThroughBothFilters) {
  for (int decimation : {1, 2}) {
    const TextureModel model = tiny_lstm(decimation);
    const Series s = filtered_series();
    const WindowSet windows = make_windows(s, model.channels(), model.preprocess());
    const Eigen::MatrixXf expected = model.probabilities(windows);
    TextureStream stream(model, s.channels, "model", "frames");
    const std::vector<TextureStreamResult> got = stream_all(stream, s);
    ASSERT_EQ(static_cast<Eigen::Index>(got.size()), expected.rows()) << decimation;
    ASSERT_GT(got.size(), 3u);
    const std::vector<bool> keep = usable_frames(s, model.preprocess().filter);
    EXPECT_EQ(stream.usable_frames(), std::count(keep.begin(), keep.end(), true));
    EXPECT_LT(stream.usable_frames(), s.frames() - 60);  // both filters dropped frames
    for (std::size_t i = 0; i < got.size(); ++i) {
      for (Eigen::Index c = 0; c < expected.cols(); ++c)
        EXPECT_NEAR(got[i].probabilities[c], expected(static_cast<Eigen::Index>(i), c), 1e-5);
      EXPECT_EQ(got[i].last_frame - got[i].first_frame + 1, 20 * decimation);
    }
  }
}

TEST(TextureStream, RefusesMissingColumnsAndBadFrames) {
  const TextureModel model = tiny_lstm(1);
  EXPECT_THROW(TextureStream(model, {"c0", "baro"}, "model", "frames"), InputError);  // no c1
  TextureStream stream(model, {"c0", "c1"}, "model", "frames");
  EXPECT_THROW(stream.push(0.0, Eigen::VectorXd::Zero(3)), InputError);
  EXPECT_THROW(stream.push(0.0, Eigen::Vector2d(NAN, 0.0)), InputError);
  stream.push(0.0, Eigen::Vector2d(0.1, 0.2));
  EXPECT_THROW(stream.push(0.0, Eigen::Vector2d(0.1, 0.2)), InputError);  // time repeated
}

}  // namespace
}  // namespace tactile::classify
