#pragma once
// What `tactile eval` writes: the JSON document (doc/formats.md, "Evaluation JSON"), the
// thesis-table row, the heat map, the lines on stdout, and the manifest of batch mode.
#include <nlohmann/json.hpp>
#include <string>

#include "eval_manifest.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/fit_table.hpp"
#include "tactile/eval/thesis_table.hpp"

namespace tactile::cli {

// {"inputs", "alignment": {"method", "rms_mm", "matrix"}, "metrics": {...,
// "hausdorff": {...}}, "thesis_octree": {...}, "warnings", "timings_s"}.
nlohmann::json evaluation_json(const eval::EvaluationResult& r, const std::string& reference,
                               const std::string& compared);

eval::ThesisTableRow thesis_row(const std::string& name, const eval::EvaluationResult& r);
eval::ThesisTableLayout table_layout(const std::string& name);  // "full" | "cloud"

// The fitted distributions of a result, one row per metric (empty without --fit).
std::vector<eval::FitTableRow> fit_rows(const std::string& name, const eval::EvaluationResult& r);
// What --table writes: the thesis table, then (when there are fits) the fit table.
std::string batch_table(const std::vector<eval::ThesisTableRow>& rows,
                        const std::vector<eval::FitTableRow>& fits, const std::string& layout,
                        const std::string& first_column);

// Histogram of the main metric (signed C2M, else C2M, else C2C) as a density, with the
// fitted Gaussian and Weibull densities (needs the fits), as a PNG line plot.
void write_fit_histogram(const std::string& path, const eval::EvaluationResult& r);

// `tactile eval merge`: reads the shard outputs of `eval --manifest --shard K/N --json`,
// checks that they are shards 1..N of one manifest with every pair once, and rebuilds the
// serial run's JSON ({"pairs": [...]} in manifest order) and --table (byte for byte).
// Throws InputError(part file, reason) for unreadable, foreign or incomplete parts.
struct MergedShards {
  nlohmann::json json;
  std::string table;
};
MergedShards merge_shard_outputs(const std::vector<std::string>& parts);

// Signed C2M when computed, else the C2C z component (a height error), as a heat map.
void write_distance_heatmap(const std::string& path, const eval::EvaluationResult& r);

void print_evaluation(const eval::EvaluationResult& r);

}  // namespace tactile::cli
