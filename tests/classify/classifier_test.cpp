#include "tactile/classify/classifier.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tactile/classify/metrics.hpp"
#include "tactile/classify/plots.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "test_data.hpp"

namespace tactile::classify {
namespace {

namespace fs = std::filesystem;

constexpr int kWindow = 20;

struct Tiny {
  Dataset data = testing::sine_dataset(2, 4, 60, 3, 11);
  WindowSet train;
  WindowSet val;
  ChannelStats stats;
  Tiny() {
    PreprocessOptions o;
    o.window.length = kWindow;
    o.window.stride = 10;
    train = make_windows(data, Split::Train, o);
    val = make_windows(data, Split::Val, o);
    stats = fit_channel_stats(data, Split::Train, o.filter);
  }
};

ClassifierArchitecture tiny_architecture() {
  ClassifierArchitecture a;
  a.hidden = 8;
  a.layers = 2;
  a.dropout = 0.0;
  return a;
}

TrainOptions quick(int epochs) {
  TrainOptions o;
  o.max_epochs = epochs;
  o.batch_size = 8;
  o.learning_rate = 0.02;
  o.patience = epochs;
  o.seed = 3;
  return o;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(TACTILE_BINARY_DIR) / "classify_test_tmp" / name;
  fs::remove_all(dir);
  return dir;
}

const Tiny& tiny() {
  static const Tiny t;
  return t;
}

// One trained tiny model with an encoder, shared by the tests that only read it.
TextureClassifier& trained() {
  static TextureClassifier model = [] {
    const Tiny& t = tiny();
    TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                        tiny_architecture(), 1);
    m.train(t.train, t.val, quick(40));
    EncoderOptions e;
    e.hidden = 8;
    e.latent = 4;
    e.max_epochs = 30;
    e.batch_size = 8;
    e.learning_rate = 0.01;
    e.head = quick(30);
    m.train_encoder(t.train, t.val, e);
    return m;
  }();
  return model;
}

TEST(ClassifyLstm, TinyNetworkOverfitsATinySeparableSet) {
  const Tiny& t = tiny();
  TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                      tiny_architecture(), 1);
  const TrainingHistory h = m.train(t.train, {}, quick(40));
  ASSERT_FALSE(h.epochs.empty());
  EXPECT_LT(h.epochs[h.best_epoch - 1].train_loss, 0.5 * h.epochs.front().train_loss);
  const ConfusionMatrix cm = confusion_matrix(t.train.labels, m.predict(t.train), t.train.classes);
  EXPECT_DOUBLE_EQ(cm.accuracy(), 1.0);
  EXPECT_DOUBLE_EQ(confusion_matrix(t.val.labels, m.predict(t.val), t.val.classes).accuracy(), 1.0);
}

TEST(ClassifyLstm, TrainingIsDeterministicForASeed) {
  const Tiny& t = tiny();
  const auto run = [&] {
    TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                        tiny_architecture(), 5);
    m.train(t.train, t.val, quick(3));
    return m.probabilities(t.val);
  };
  EXPECT_EQ(run(), run());
}

TEST(ClassifyLstm, GradientClippingChangesTheStepsAndRejectsNegativeLimits) {
  const Tiny& t = tiny();
  const auto run = [&](double limit) {
    TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                        tiny_architecture(), 5);
    TrainOptions o = quick(3);
    o.max_grad_norm = limit;
    m.train(t.train, t.val, o);
    return m.probabilities(t.val);
  };
  const Eigen::MatrixXf free = run(0.0);
  // A limit far above the gradients' norm never acts; a tiny one rescales every step, which
  // Adam's normalisation does not undo across steps of different sizes.
  EXPECT_EQ(run(1e6), free);
  EXPECT_NE(run(1e-4), free);
  EXPECT_THROW(run(-1.0), InputError);
}

TEST(ClassifyLstm, ParameterCountsMatchTheFormulas) {
  const Tiny& t = tiny();
  const TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                            tiny_architecture(), 1);
  EXPECT_EQ(m.parameter_count(), lstm_classifier_parameter_count(3, 2, tiny_architecture(), false));
  // The thesis' model (10 inputs, 4 classes, LSTM 200 -> LSTM 200 -> dense 4), Keras count.
  const ClassifierArchitecture thesis;
  EXPECT_EQ(lstm_classifier_parameter_count(10, 4, thesis, true), 490404);
  EXPECT_EQ(lstm_classifier_parameter_count(10, 4, thesis, false), 492004);
  ClassifierArchitecture bidirectional;
  bidirectional.bidirectional = true;
  EXPECT_EQ(lstm_classifier_parameter_count(10, 4, bidirectional, true), 1300804);  // "1.3M"
  ChannelStats stats10;
  for (int c = 0; c < 10; ++c) stats10.channels.push_back("c" + std::to_string(c));
  stats10.mean = Eigen::VectorXd::Zero(10);
  stats10.stddev = Eigen::VectorXd::Ones(10);
  const TextureClassifier b(stats10.channels, {"a", "b", "c", "d"}, stats10, 200, bidirectional, 1);
  EXPECT_EQ(b.parameter_count(), lstm_classifier_parameter_count(10, 4, bidirectional, false));
}

TEST(ClassifyLstm, VaeLossDecreasesAndTheEncoderHeadClassifies) {
  const Tiny& t = tiny();
  TextureClassifier m(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                      tiny_architecture(), 1);
  EncoderOptions e;
  EXPECT_THROW(m.train_encoder(t.train, t.val, e), InputError);  // untrained extractor
  m.train(t.train, t.val, quick(40));
  e.hidden = 8;
  e.latent = 4;
  e.max_epochs = 30;
  e.patience = 30;
  e.batch_size = 8;
  e.learning_rate = 0.01;
  e.head = quick(30);
  const EncoderHistory h = m.train_encoder(t.train, t.val, e);
  ASSERT_GE(h.vae.size(), 10u);
  EXPECT_LT(h.vae.back().train_loss, 0.5 * h.vae.front().train_loss);
  EXPECT_TRUE(m.has_encoder());
  EXPECT_GT(m.parameter_count(Head::Encoder), 0);
  const ConfusionMatrix cm =
      confusion_matrix(t.val.labels, m.predict(t.val, Head::Encoder), t.val.classes);
  EXPECT_GE(cm.accuracy(), 0.9);
}

TEST(ClassifyLstm, SaveLoadRoundTripGivesIdenticalOutputs) {
  const Tiny& t = tiny();
  const TextureClassifier& m = trained();
  const fs::path dir = fresh_dir("model");
  m.save(dir.string());
  const TextureClassifier back = TextureClassifier::load(dir.string());
  EXPECT_EQ(back.channels(), m.channels());
  EXPECT_EQ(back.classes(), m.classes());
  EXPECT_EQ(back.stats().mean, m.stats().mean);
  EXPECT_EQ(back.probabilities(t.val, Head::Plain), m.probabilities(t.val, Head::Plain));
  EXPECT_EQ(back.probabilities(t.val, Head::Encoder), m.probabilities(t.val, Head::Encoder));
}

TEST(ClassifyLstm, StreamingAgreesWithWindowedInference) {
  const Tiny& t = tiny();
  const TextureClassifier& m = trained();
  const Series& s = t.data.recordings[0];
  PreprocessOptions o;
  o.window.length = kWindow;
  o.window.stride = 5;
  const WindowSet windows = make_windows(s, m.channels(), o);
  for (Head head : {Head::Plain, Head::Encoder}) {
    const Eigen::MatrixXf expected = m.probabilities(windows, head);
    StreamingClassifier stream = m.streaming(5, head);
    std::size_t w = 0;
    for (Eigen::Index f = 0; f < s.frames(); ++f) {
      const std::optional<StreamResult> r = stream.push(s.values.row(f).transpose());
      if (!r) continue;
      ASSERT_LT(w, windows.size());
      EXPECT_EQ(r->end_frame, static_cast<std::int64_t>(w * 5 + kWindow - 1));
      EXPECT_LT((r->probabilities.transpose() - expected.row(static_cast<Eigen::Index>(w)))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-5f)
          << to_string(head) << " window " << w;
      ++w;
    }
    EXPECT_EQ(w, windows.size());
  }
}

TEST(ClassifyLstm, BadInputsAreInputErrors) {
  const Tiny& t = tiny();
  const TextureClassifier& m = trained();
  // Wrong channel count for the model.
  WindowSet fewer = t.val;
  fewer.channels.pop_back();
  EXPECT_THROW(m.probabilities(fewer), InputError);
  EXPECT_THROW(m.require_compatible({"c0", "c1"}, m.classes(), "data"), InputError);
  EXPECT_THROW(m.require_compatible(m.channels(), {"class0", "other"}, "data"), InputError);
  EXPECT_NO_THROW(m.require_compatible(m.channels(), m.classes(), "data"));
  // Unlabelled training data.
  TextureClassifier fresh(t.data.manifest.channels, t.data.manifest.classes, t.stats, kWindow,
                          tiny_architecture(), 1);
  WindowSet unlabelled = t.train;
  unlabelled.labels[0] = -1;
  EXPECT_THROW(fresh.train(unlabelled, {}, quick(1)), InputError);
  // Streaming with a stride that does not divide the window; frames of the wrong size.
  EXPECT_THROW(m.streaming(3), InputError);
  StreamingClassifier stream = m.streaming(10);
  EXPECT_THROW(stream.push(Eigen::VectorXd::Zero(2)), InputError);
  // A saved model whose weights do not fit its description.
  const fs::path dir = fresh_dir("model_bad");
  m.save(dir.string());
  std::ofstream(dir / "weights.pt", std::ios::trunc) << "not a torch archive";
  EXPECT_THROW(TextureClassifier::load(dir.string()), InputError);
  EXPECT_THROW(TextureClassifier::load((dir / "absent").string()), InputError);
}

TEST(ClassifyPlots, ConfusionAndCurvesArePngFiles) {
  const Tiny& t = tiny();
  const TextureClassifier& m = trained();
  const fs::path dir = fresh_dir("plots");
  fs::create_directories(dir);
  const ConfusionMatrix cm = confusion_matrix(t.val.labels, m.predict(t.val), t.val.classes);
  write_confusion_png((dir / "cm.png").string(), cm, "tiny");
  TrainingHistory h;
  h.epochs = {{1, 1.0, 0.5, 1.1, 0.5, 0.0}, {2, 0.5, 0.9, 0.6, 0.8, 0.0}};
  h.best_epoch = 2;
  write_training_curves_png((dir / "curves.png").string(), h, "tiny");
  for (const char* name : {"cm.png", "curves.png"}) {
    std::ifstream in(dir / name, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << name;
  }
  // Read back: the layout's sizes, and the first cell filled by its row share (white to
  // blue), sampled in its corner away from the border and the centred labels.
  const geom::RgbImage curves = geom::read_png_rgb((dir / "curves.png").string());
  EXPECT_EQ(curves.width(), 900);
  EXPECT_EQ(curves.height(), 420);
  const geom::RgbImage matrix = geom::read_png_rgb((dir / "cm.png").string());
  const int n = static_cast<int>(cm.classes.size());
  EXPECT_EQ(matrix.height(), 80 + 90 * n + 60);
  EXPECT_GE(matrix.width(), 130 + 90 * n + 30);
  const double share = static_cast<double>(cm.counts(0, 0)) / cm.counts.row(0).sum();
  const geom::Rgb8 fill = matrix.at(130 + 3, 80 + 3);
  EXPECT_NEAR(fill.r, 255 - 230 * share, 1.0);
  EXPECT_NEAR(fill.g, 255 - 200 * share, 1.0);
  EXPECT_EQ(fill.b, 255);
  EXPECT_THROW(write_training_curves_png((dir / "none.png").string(), {}, "x"), InputError);
}

}  // namespace
}  // namespace tactile::classify
