// Example 06: classify a texture recording with a saved LSTM model (thesis Section 4.3):
// the recording is cut into the model's windows after the same preprocessing as in
// training (MODEL/preprocess.json), each window gets class probabilities, and the
// recording the class of highest mean probability.
//
//   example_06_texture_classify MODEL_DIR RECORDING.csv [series-csv|sensor-recording-csv]
//
// MODEL_DIR is what `tactile texture train -o MODEL_DIR` writes (model.json, weights.pt,
// preprocess.json; testdata/textures/model is a tiny one, see testdata/textures/README.md).
// RECORDING: a series CSV `t,CHANNEL...` (default) or a sensor recording CSV holding the
// model's channels.
#include <Eigen/Core>
#include <cstdio>
#include <string>

#include "tactile/classify/classifier.hpp"
#include "tactile/classify/preprocess.hpp"
#include "tactile/classify/series.hpp"
#include "tactile/geom/error.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: %s MODEL_DIR RECORDING.csv [series-csv|sensor-recording-csv]\n",
                 argv[0]);
    return 2;
  }
  using namespace tactile::classify;
  try {
    const TextureClassifier model = TextureClassifier::load(argv[1]);
    PreprocessOptions preprocess = read_preprocess_file(argv[1]);  // as in training
    preprocess.window.length = model.window_length();
    preprocess.window.stride = model.window_length();  // back-to-back windows

    const Series recording = read_series_file(argv[2], argc == 4 ? argv[3] : "series-csv");
    const WindowSet windows = make_windows(recording, model.channels(), preprocess);
    const Eigen::MatrixXf p = model.probabilities(windows);  // windows x classes

    const Eigen::VectorXf mean = p.colwise().mean().transpose();
    Eigen::Index best = 0;
    mean.maxCoeff(&best);
    for (std::size_t k = 0; k < model.classes().size(); ++k) {
      std::printf("%-12s mean probability %.3f\n", model.classes()[k].c_str(),
                  mean[static_cast<Eigen::Index>(k)]);
    }
    std::printf("%zu windows of %d frames: %s\n", windows.size(), model.window_length(),
                model.classes()[static_cast<std::size_t>(best)].c_str());
  } catch (const tactile::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
