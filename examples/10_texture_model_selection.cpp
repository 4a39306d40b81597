// Example 10: choose a texture model on the validation split alone (doc/texture.md, "The
// selection rule"): train band powers + logistic regression and a small 1-D CNN over a
// few windowings, then keep, by Breiman's one-standard-error rule, the candidate with the
// fewest parameters among those whose validation top-1 is within one standard error of the
// best. The first round's rule (the best top-1, ties to the lower loss) is printed beside
// it. The test split is never read.
//
//   example_10_texture_model_selection DATASET_DIR
//
// DATASET_DIR is what `tactile texture import ... --val-fraction F -o DATASET_DIR` writes
// (manifest.json with train and val recordings).
#include <cstdio>
#include <vector>

#include "tactile/classify/dataset.hpp"
#include "tactile/classify/texture_model.hpp"
#include "tactile/geom/error.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DATASET_DIR\n", argv[0]);
    return 2;
  }
  using namespace tactile::classify;
  try {
    const Dataset data = read_dataset(argv[1]);
    const std::vector<int> train = recordings_in(data, Split::Train);
    const std::vector<int> val = recordings_in(data, Split::Val);

    // A small grid: two kinds, 40- and 80-frame windows, no decimation, global z-score.
    AutoGrid grid;
    grid.kinds = {ModelKind::Spectral, ModelKind::Cnn};
    grid.spans = {40, 80};
    grid.decimations = {1};
    grid.centring = {false};
    grid.spectral_normalizations = grid.network_normalizations = {Normalization::Global};
    grid.max_epochs = 20;
    Recipe base;
    base.architecture.cnn_channels = 8;  // a small CNN: still far more parameters
    base.train.seed = 1;

    std::vector<int> all(data.recordings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const std::vector<Recipe> candidates = auto_candidates(data, all, grid, base);
    const Selection kept = select_texture_model(data, train, val, candidates);

    for (std::size_t i = 0; i < kept.candidates.size(); ++i) {
      const TrainedModel& t = kept.candidates[i];
      std::printf("candidate %zu: val %.4f se %.4f loss %.4f parameters %lld | %s\n", i,
                  t.val_accuracy, validation_standard_error(t), t.val_loss,
                  static_cast<long long>(t.parameters), describe(t.recipe).c_str());
    }
    std::printf("kept (one-se): %d\n", kept.kept_index);
    std::printf("kept (loss): %d\n", kept_by_rule(kept.candidates, SelectionRule::BestThenLoss));
  } catch (const tactile::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
