// libFuzzer target for the JSON inputs of the commands: the first byte picks the reader,
// the rest is the file: 0 the manifest of `tactile eval --manifest` (eval_manifest.cpp),
// 1 the manifest of a texture data set (libclassify's read_manifest, checked by
// validate_manifest), 2 a trajectory plan (`tactile trajectory adjust --plan`, the pressure
// node; librl's read_trajectory_plan), 3 an adjusted trajectory (the sliding node's
// --adjusted; read_settled_poses). `texture collect`'s waypoints.json is written only:
// nothing reads it. A tactile::Error is the expected answer to bad bytes; any other
// exception escaping (nlohmann::json's type errors included), a sanitizer report or a
// broken invariant is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "eval_manifest.hpp"
#include "fuzz_temp_file.hpp"
#include "tactile/classify/dataset.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/rl/trajectory_plan_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const tactile::fuzz::TempFile file(data + 1, size - 1, ".json");
  try {
    switch (data[0] % 4) {
      case 0: {
        const nlohmann::json m = tactile::cli::read_manifest(file.path());
        for (const nlohmann::json& pair : m.at("pairs")) {
          tactile::cli::resolve(file.path(), pair.at("reference"));
          tactile::cli::resolve(file.path(), pair.at("compared"));
        }
        break;
      }
      case 1: {
        const tactile::classify::DatasetManifest m = tactile::classify::read_manifest(file.path());
        tactile::classify::validate_manifest(m, "again");  // read_manifest checked it already
        break;
      }
      case 2: {
        const tactile::rl::TrajectoryPlanFile plan = tactile::rl::read_trajectory_plan(file.path());
        if (plan.points.empty() || plan.points.size() != plan.normals.size()) std::abort();
        for (std::size_t i = 0; i < plan.points.size(); ++i) {
          if (!plan.points[i].allFinite() || !plan.normals[i].allFinite()) std::abort();
        }
        break;
      }
      default: {
        const std::vector<Eigen::Vector4d> poses = tactile::rl::read_settled_poses(file.path());
        if (poses.size() < 2) std::abort();
        for (const Eigen::Vector4d& q : poses) {
          if (!q.allFinite()) std::abort();
        }
        break;
      }
    }
  } catch (const tactile::Error&) {
    // Rejected with a reason: fine.
  }
  return 0;
}
