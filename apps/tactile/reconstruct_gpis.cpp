// tactile reconstruct --method gpis (reconstruct_gpis.hpp).
#include "reconstruct_gpis.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "report_util.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_extension.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/mesh_query.hpp"

namespace tactile::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinGradientNoise = 1e-3;  // keeps K well conditioned with exact normals

nlohmann::json deviation(const geom::Mesh& mesh, const std::string& path) {
  const geom::Mesh reference = geom::read_mesh(path);
  const geom::MeshQuery query(reference);
  std::vector<double> d;
  for (const geom::ClosestPoint& c : query.closest_points(mesh.vertices)) d.push_back(c.distance);
  nlohmann::json out = summarize_values(d);
  out["reference"] = path;
  out["what"] = "unsigned distance of the reconstruction's vertices to the reference mesh";
  return out;
}

}  // namespace

void add_gpis_options(CLI::App& app, GpisCliOptions& o) {
  app.add_option("--gpis-step", o.step, "gpis: marching-cubes lattice step (mm)")
      ->check(CLI::PositiveNumber);
  app.add_option("--gpis-value-noise", o.value_noise,
                 "gpis: std of a contact's position along its normal (mm)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gpis-normal-noise", o.normal_noise_deg,
                 "gpis: std of the contact normals' tilt (degrees)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gpis-noise", o.noise,
                 "gpis: the two noise levels as given (--gpis-value-noise, --gpis-normal-noise) "
                 "or fitted by marginal likelihood from them")
      ->check(CLI::IsMember({"given", "fit"}))
      ->capture_default_str();
  app.add_option("--gpis-length-scale", o.length_scale,
                 "gpis: kernel length scale (mm); default: by marginal likelihood")
      ->check(CLI::PositiveNumber);
  app.add_option("--sigma-png", o.sigma_png,
                 "gpis: heat map (PNG, top view) of the posterior std at the mesh vertices");
}

int run_reconstruct_gpis(const std::vector<geom::Contact>& contacts, const std::string& source,
                         const GpisOutputs& out, const GpisCliOptions& options,
                         const std::function<void(geom::StagedOutputs&, nlohmann::json&)>& extra) {
  const auto start = std::chrono::steady_clock::now();
  const std::string extension = geom::lowercase_extension(out.mesh);
  if (extension != ".stl" && extension != ".ply" && extension != ".obj") {
    throw InputError(out.mesh,
                     "unknown mesh format '" + extension + "' (write .stl, .ply or .obj)");
  }
  if (options.noise == "fit" && !(options.value_noise > 0.0)) {
    throw InputError("--gpis-value-noise",
                     "must be > 0 with --gpis-noise fit (the fit starts there)");
  }
  geom::GpImplicitSurfaceOptions gp_options;
  gp_options.value_noise = options.value_noise;
  gp_options.gradient_noise =
      std::max(kMinGradientNoise, options.normal_noise_deg * kPi / 180.0 / std::sqrt(2.0));
  gp_options.length_scale = options.length_scale;
  gp_options.fit_noise = options.noise == "fit";
  std::vector<geom::Contact> good;
  for (const geom::Contact& c : contacts) {
    if (c.flags == 0) good.push_back(c);
  }
  const geom::GpImplicitSurface surface(good, gp_options);
  const double fit_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  geom::GpisReconstructionOptions rec_options;
  rec_options.step = options.step;
  const geom::GpisReconstruction r = geom::reconstruct_gpis(surface, rec_options);

  const geom::GpHyperparameters& h = surface.gp().hyperparameters();
  nlohmann::json summary = {
      {"contacts", source},
      {"method", "gpis"},
      {"contact_count", good.size()},
      {"skipped_flagged_contacts", contacts.size() - good.size()},
      {"gp",
       {{"kernel", "matern52"},
        {"observations", surface.gp().size()},
        {"length_scale_mm", h.length_scale},
        {"signal_std_mm", h.signal_std},
        {"value_noise_mm", h.value_noise},
        {"gradient_noise", h.gradient_noise},
        {"noise", options.noise},
        {"log_marginal_likelihood", surface.gp().log_marginal_likelihood()},
        {"jitter", surface.gp().jitter()},
        {"seconds", fit_seconds}}},
      {"lattice", {{"nx", r.nx}, {"ny", r.ny}, {"nz", r.nz}, {"seconds", r.mesh_seconds}}},
      {"mesh", mesh_summary(r.mesh)},
      {"sigma", summarize_values(r.sigma)},
  };
  summary["prior"] = surface.prior() == geom::GpisPrior::Sphere ? "sphere" : "plane";
  if (r.nurbs) {
    summary["nurbs"] = {
        {"degree", r.nurbs->surface.degree_u()},
        {"control_points", {r.nurbs->surface.count_u(), r.nurbs->surface.count_v()}},
        {"fit_max_error_mm", r.nurbs->max_error},
        {"fit_rms_error_mm", r.nurbs->rms_error},
        {"seconds", r.fit_seconds}};
  } else {
    summary["nurbs"] = nullptr;
    if (!out.iges.empty() || !out.step.empty()) {
      throw InputError("GPIS",
                       "contacts all around an object give a closed surface: no NURBS "
                       "patch for --iges / --step (write the mesh instead)");
    }
  }
  if (!out.reference.empty()) summary["deviation"] = deviation(r.mesh, out.reference);

  geom::StagedOutputs outputs;
  outputs.stage(out.mesh, [&](const std::string& tmp) {
    if (extension == ".ply") {
      geom::write_mesh_ply(tmp, r.mesh, {{"sigma", r.sigma}});  // tmp keeps the extension
    } else {
      geom::write_mesh(tmp, r.mesh);
    }
  });
  summary["outputs"]["mesh"] = out.mesh;
  std::vector<geom::NurbsSurface> patches;
  if (r.nurbs) patches.push_back(r.nurbs->surface);
  if (!out.iges.empty()) {
    outputs.stage(out.iges, [&](const std::string& tmp) { geom::write_iges(tmp, patches); });
    summary["outputs"]["iges"] = out.iges;
  }
  if (!out.step.empty()) {
    outputs.stage(out.step, [&](const std::string& tmp) { geom::write_step(tmp, patches); });
    summary["outputs"]["step"] = out.step;
  }
  if (!options.sigma_png.empty()) {
    outputs.stage(options.sigma_png, [&](const std::string& tmp) {
      eval::HeatmapOptions heat;
      heat.title = "GPIS posterior std (mm)";
      heat.diverging = false;
      eval::write_heatmap_png(tmp, r.mesh.vertices, r.sigma, {}, heat);
    });
    summary["outputs"]["sigma_png"] = options.sigma_png;
  }
  if (extra) extra(outputs, summary);
  if (!out.summary.empty()) summary["outputs"]["summary"] = out.summary;
  summary["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!out.summary.empty()) {
    outputs.stage(out.summary, [&](const std::string& tmp) { write_json(tmp, summary); });
  }
  outputs.commit();

  std::printf("reconstructed %zu contacts -> GPIS (Matern 5/2, l = %.2f mm, s = %.3g mm)\n",
              good.size(), h.length_scale, h.signal_std);
  const auto& m = summary["mesh"];
  std::printf("mesh: %zu vertices, %zu triangles, %.1f mm^2; sigma mean %.4f mm, max %.4f mm\n",
              m["vertices"].get<std::size_t>(), m["triangles"].get<std::size_t>(),
              m["area_mm2"].get<double>(), summary["sigma"]["mean"].get<double>(),
              summary["sigma"]["max"].get<double>());
  if (r.nurbs) {
    std::printf("nurbs: %d x %d control points, fit max %.2g mm\n", r.nurbs->surface.count_u(),
                r.nurbs->surface.count_v(), r.nurbs->max_error);
  }
  if (summary.contains("deviation")) {
    const auto& d = summary["deviation"];
    std::printf("distance to reference: mean %.4f mm, rms %.4f mm, max %.4f mm (%zu vertices)\n",
                d["mean"].get<double>(), d["rms"].get<double>(), d["max"].get<double>(),
                d["count"].get<std::size_t>());
  }
  for (const auto& [kind, path] : summary["outputs"].items()) {
    std::printf("wrote %s: %s\n", kind.c_str(), path.get<std::string>().c_str());
  }
  return 0;
}

}  // namespace tactile::cli
