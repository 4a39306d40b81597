#pragma once
// PNG figures of the texture experiments (libgeom's raster layer): confusion matrices
// (Figures 5.10, 5.11) and training curves.
#include <string>

#include "tactile/classify/classifier.hpp"
#include "tactile/classify/metrics.hpp"

namespace tactile::classify {

// Rows: true class, columns: predicted; each cell shows the count and the row share.
// Written atomically. Throws Error(path, ...) when the file cannot be written.
void write_confusion_png(const std::string& path, const ConfusionMatrix& matrix,
                         const std::string& title);

// Loss (left) and accuracy (right) per epoch, training and validation, with the kept
// epoch marked. Throws InputError(path, "no epochs") for an empty history.
void write_training_curves_png(const std::string& path, const TrainingHistory& history,
                               const std::string& title);

}  // namespace tactile::classify
