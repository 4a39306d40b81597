#pragma once
// Small shared helpers of the subcommands: JSON output, summaries of values and meshes.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactile/eval/distance_stats.hpp"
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

// The human-readable lines `tactile reconstruct` prints.
void print_reconstruct_summary(const nlohmann::json& summary);

}  // namespace tactile::cli
