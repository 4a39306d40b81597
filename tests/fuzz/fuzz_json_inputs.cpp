// libFuzzer target for the JSON inputs of the commands: the first byte picks the reader,
// the rest is the file: 0 the manifest of `tactile eval --manifest` (eval_manifest.cpp),
// 1 the manifest of a texture data set (libclassify's read_manifest, checked by
// validate_manifest). A tactile::Error is the expected answer to bad bytes; any other
// exception escaping (nlohmann::json's type errors included), a sanitizer report or a
// broken invariant is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "eval_manifest.hpp"
#include "fuzz_temp_file.hpp"
#include "tactile/classify/dataset.hpp"
#include "tactile/geom/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const tactile::fuzz::TempFile file(data + 1, size - 1, ".json");
  try {
    switch (data[0] % 2) {
      case 0: {
        const nlohmann::json m = tactile::cli::read_manifest(file.path());
        for (const nlohmann::json& pair : m.at("pairs")) {
          tactile::cli::resolve(file.path(), pair.at("reference"));
          tactile::cli::resolve(file.path(), pair.at("compared"));
        }
        break;
      }
      default: {
        const tactile::classify::DatasetManifest m = tactile::classify::read_manifest(file.path());
        tactile::classify::validate_manifest(m, "again");  // read_manifest checked it already
        break;
      }
    }
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
