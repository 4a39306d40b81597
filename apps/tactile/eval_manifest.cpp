#include "eval_manifest.hpp"

#include <filesystem>
#include <fstream>

#include "tactile/geom/error.hpp"

namespace tactile::cli {

nlohmann::json read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open manifest");
  nlohmann::json manifest;
  try {
    in >> manifest;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!manifest.is_object() || !manifest.contains("pairs") || !manifest["pairs"].is_array() ||
      manifest["pairs"].empty()) {
    throw InputError(path, "expected {\"pairs\": [{\"reference\": ..., \"compared\": ...}, ...]}");
  }
  for (const char* key : {"layout", "first_column"}) {
    if (manifest.contains(key) && !manifest[key].is_string()) {
      throw InputError(path, std::string("\"") + key + "\" must be a string");
    }
  }
  for (std::size_t i = 0; i < manifest["pairs"].size(); ++i) {
    const auto& p = manifest["pairs"][i];
    for (const char* key : {"reference", "compared"}) {
      if (!p.is_object() || !p.contains(key) || !p[key].is_string()) {
        throw InputError(path, "pair " + std::to_string(i + 1) + " needs a string \"" + key + "\"");
      }
    }
    if (p.contains("name") && !p["name"].is_string()) {
      throw InputError(path, "pair " + std::to_string(i + 1) + ": \"name\" must be a string");
    }
  }
  return manifest;
}

std::string resolve(const std::string& manifest_path, const nlohmann::json& path) {
  const std::filesystem::path p(path.get<std::string>());
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(manifest_path).parent_path() / p).string();
}

}  // namespace tactile::cli
