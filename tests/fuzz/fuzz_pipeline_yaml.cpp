// libFuzzer target for the pipeline's configuration reader (load_config: YAML or JSON, via
// yaml-cpp, checked against the key schema). A tactile::Error is the expected answer to bad
// bytes; any other exception escaping (yaml-cpp's or nlohmann::json's), a sanitizer report,
// or a configuration that passes load_config but not validate_config is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_temp_file.hpp"
#include "pipeline_config.hpp"
#include "tactile/geom/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const tactile::fuzz::TempFile file(data, size, ".yaml");
  try {
    const nlohmann::json config = tactile::cli::pipeline::load_config(file.path(), size % 2 == 0);
    try {
      tactile::cli::pipeline::validate_config(config, "again");
    } catch (const tactile::Error&) {
      std::abort();
    }
    tactile::cli::pipeline::config_to_yaml(config);
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
