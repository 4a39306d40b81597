#pragma once
// `tactile reconstruct --method gpis`: contacts -> Gaussian-process implicit surface ->
// marching-cubes mesh with a sigma field, NURBS fit for IGES / STEP (doc/reconstruction.md,
// section "GPIS").
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/contact.hpp"

namespace tactile::cli {

struct GpisCliOptions {
  double step = 1.0;              // --gpis-step (mm)
  double value_noise = 0.05;      // --gpis-value-noise (mm)
  double normal_noise_deg = 1.0;  // --gpis-normal-noise (degrees)
  double length_scale = 0.0;      // --gpis-length-scale (mm; 0: marginal likelihood)
  std::string noise = "given";    // --gpis-noise: given | fit (marginal likelihood)
  std::string sigma_png;          // --sigma-png
};

// Registers the --gpis-* options and --sigma-png on `app`.
void add_gpis_options(CLI::App& app, GpisCliOptions& options);

struct GpisOutputs {
  std::string mesh;  // .stl, .obj, or .ply (with scalar_sigma)
  std::string iges;
  std::string step;
  std::string summary;
  std::string reference;  // ground truth for the summary's deviation, optional
};

// Runs the reconstruction and writes every output together (StagedOutputs). `extra` may
// stage more outputs and add to the summary before the commit (the probing ones).
int run_reconstruct_gpis(
    const std::vector<geom::Contact>& contacts, const std::string& source, const GpisOutputs& out,
    const GpisCliOptions& options,
    const std::function<void(geom::StagedOutputs&, nlohmann::json&)>& extra = {});

}  // namespace tactile::cli
