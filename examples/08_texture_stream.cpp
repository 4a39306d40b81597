// Example 08: classify a texture frame by frame as a live sensor delivers it (thesis
// Sections 4.3.3-4.3.5; what the ROS sliding node and `tactile texture classify --stdin`
// run). A TextureStream applies the model's frame filters and decimation to each frame and
// advances its LSTM; every completed window prints its class probabilities at once. Here
// the frames come from a recording, one at a time, as they would from a driver.
//
//   example_08_texture_stream MODEL_DIR RECORDING.csv
//
// MODEL_DIR: an LSTM from `tactile texture train` (testdata/textures/model is a tiny one);
// RECORDING: a series CSV `t,CHANNEL...` holding the model's channels.
#include <Eigen/Core>
#include <cstdio>

#include "tactile/classify/series.hpp"
#include "tactile/classify/texture_model.hpp"
#include "tactile/classify/texture_stream.hpp"
#include "tactile/geom/error.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL_DIR RECORDING.csv\n", argv[0]);
    return 2;
  }
  using namespace tactile::classify;
  try {
    const TextureModel model = TextureModel::load(argv[1]);
    const Series recording = read_series_csv(argv[2]);
    // The frame's columns by name: the stream picks the model's channels, the barometer and
    // the joints (for the motion filter) among them.
    TextureStream stream(model, recording.channels, argv[1], argv[2]);
    auto print = [&](const std::optional<TextureStreamResult>& window) {
      if (!window) return;
      std::printf("frames %lld-%lld (t %.2f s): %s", static_cast<long long>(window->first_frame),
                  static_cast<long long>(window->last_frame), window->t_end,
                  stream.classes()[static_cast<std::size_t>(window->label)].c_str());
      for (Eigen::Index c = 0; c < window->probabilities.size(); ++c)
        std::printf(" %.3f", window->probabilities[c]);
      std::printf("\n");
    };
    for (Eigen::Index i = 0; i < recording.frames(); ++i) {
      print(stream.push(recording.t[i], recording.values.row(i).transpose()));
    }
    print(stream.finish());  // the last frame is decided at the end
    std::printf("%lld usable frames\n", static_cast<long long>(stream.usable_frames()));
  } catch (const tactile::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
