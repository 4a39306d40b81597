#pragma once
// The manifest of `tactile eval --manifest` (batch mode, one thesis table): reading and
// checking it. On its own (JSON and the error type only) so that its fuzz target
// (tests/fuzz/fuzz_json_inputs.cpp) links nothing else.
#include <nlohmann/json.hpp>
#include <string>

namespace tactile::cli {

// Reads and validates a manifest: {"pairs": [{"reference": ..., "compared": ...,
// "name"?: ...}, ...], "layout"?: "full" | "cloud", "first_column"?: ...}.
nlohmann::json read_manifest(const std::string& path);
// A path of the manifest, relative to the manifest's folder unless absolute.
std::string resolve(const std::string& manifest_path, const nlohmann::json& path);

}  // namespace tactile::cli
