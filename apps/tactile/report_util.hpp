#pragma once
// Small shared helpers of the subcommands: JSON output, summaries of values and meshes.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/eval_shard.hpp"
#include "tactile/geom/mesh.hpp"

namespace tactile::cli {

// {"count", "invalid", "mean", "std" (population), "rms", "min", "max", "p50", "p95",
// "p99"}: the statistics object of every JSON this command writes.
nlohmann::json stats_json(const eval::DistanceStats& stats);

// stats_json of all `values` (mm).
nlohmann::json summarize_values(const std::vector<double>& values);

// vertices, triangles, area, volume (closed meshes), bounding box, watertightness.
nlohmann::json mesh_summary(const geom::Mesh& mesh);

// A vector as a JSON array, a non-finite entry (e.g. the joints of an unreachable pose)
// as null.
nlohmann::json vector_json(const Eigen::VectorXd& v);

// Pretty JSON, written atomically.
void write_json(const std::string& path, const nlohmann::json& value);

// Text (a Markdown table), written atomically.
void write_text(const std::string& path, const std::string& text);

// The "shard" object of a part written by a sharded run ({"index": K, "count": N}), and
// back: shard outputs of `eval --manifest` and parts of seed studies carry the same one.
// shard_from_json throws InputError(where, ...) for a missing or non-integer entry or
// K outside 1..N (nlohmann::json::exception for an object without them).
nlohmann::json shard_json(const eval::Shard& shard);
eval::Shard shard_from_json(const nlohmann::json& j, const std::string& where);

// The human-readable lines `tactile reconstruct` prints.
void print_reconstruct_summary(const nlohmann::json& summary);

}  // namespace tactile::cli
