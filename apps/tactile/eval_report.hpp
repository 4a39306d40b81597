#pragma once
// What `tactile eval` writes: the JSON document (doc/formats.md, "Evaluation JSON"), the
// thesis-table row, the heat map, the lines on stdout, and the manifest of batch mode.
#include <nlohmann/json.hpp>
#include <string>

#include "eval_manifest.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/thesis_table.hpp"

namespace tactile::cli {

// {"inputs", "alignment": {"method", "rms_mm", "matrix"}, "metrics": {...,
// "hausdorff": {...}}, "thesis_octree": {...}, "warnings", "timings_s"}.
nlohmann::json evaluation_json(const eval::EvaluationResult& r, const std::string& reference,
                               const std::string& compared);

eval::ThesisTableRow thesis_row(const std::string& name, const eval::EvaluationResult& r);
eval::ThesisTableLayout table_layout(const std::string& name);  // "full" | "cloud"

// Signed C2M when computed, else the C2C z component (a height error), as a heat map.
void write_distance_heatmap(const std::string& path, const eval::EvaluationResult& r);

void write_text(const std::string& path, const std::string& text);
void print_evaluation(const eval::EvaluationResult& r);

}  // namespace tactile::cli
