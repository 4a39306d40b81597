// tactile reconstruct: contacts CSV -> NURBS patch grid -> STL (+ IGES / STEP, summary).
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "probing_cli.hpp"
#include "reconstruct_gpis.hpp"
#include "report_util.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gpis_fill.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/mesh_query.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/tessellate.hpp"

namespace tactile::cli {
namespace {

// The patch methods of libgeom, and the Gaussian-process implicit surface.
std::vector<std::string> reconstruction_method_names() {
  std::vector<std::string> methods = geom::patch_method_names();
  methods.push_back("gpis");
  return methods;
}

struct ReconstructOptions {
  std::string contacts;
  ProbingSource probing;     // --recording + --grid instead of --contacts
  std::string contacts_out;  // with --recording: also write the extracted contacts
  std::string output;
  std::string method = "hermite";
  std::string iges;
  std::string step;
  std::string summary;
  std::string reference;
  int samples = 16;
  bool solid = false;
  double base_thickness = 2.0;
  GpisCliOptions gpis;        // --method gpis
  std::string fill = "none";  // --fill gpis: holes of the grid from a GPIS
};

// Distances from the reconstruction's vertices to the reference mesh (mm): a quick
// accuracy figure for the summary; `tactile eval` is the full metrology.
nlohmann::json deviation_from_reference(const geom::Mesh& mesh, const std::string& path) {
  const geom::Mesh reference = geom::read_mesh(path);
  const geom::MeshQuery query(reference);
  const std::vector<geom::ClosestPoint> closest = query.closest_points(mesh.vertices);
  std::vector<double> distances;
  distances.reserve(closest.size());
  for (const geom::ClosestPoint& c : closest) distances.push_back(c.distance);
  nlohmann::json out = summarize_values(distances);
  out["reference"] = path;
  out["what"] = "unsigned distance of the reconstruction's vertices to the reference mesh";
  return out;
}

nlohmann::json control_point_report(const geom::PatchGridReport& r) {
  return {{"total", r.control_points},
          {"regular", r.regular},
          {"parallel_planes", r.parallel_planes},
          {"coincident_contacts", r.coincident_contacts},
          {"opposing_normals", r.opposing_normals},
          {"corrected_by_algorithm_1", r.corrected},
          {"vertical_unprojected", r.unprojected}};
}

int run_reconstruct(const ReconstructOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<ProbingRun> probing;
  if (!o.probing.recording.path.empty()) {
    probing = run_probing(o.probing);
    print_probing_summary(*probing);
  }
  if (o.method == "gpis") {
    if (o.solid) throw InputError("reconstruct", "--solid is not available with --method gpis");
    return run_reconstruct_gpis(
        probing ? probing->result.contacts : geom::read_contact_list_csv(o.contacts),
        probing ? o.probing.recording.path : o.contacts,
        {o.output, o.iges, o.step, o.summary, o.reference}, o.gpis,
        [&](geom::StagedOutputs& outputs, nlohmann::json& summary) {
          if (!probing) return;
          summary["probing"] = probing_report(*probing);
          if (o.contacts_out.empty()) return;
          outputs.stage(o.contacts_out, [&](const std::string& tmp) {
            geom::write_contact_list_csv(tmp, probing->result.contacts);
          });
          summary["outputs"]["contacts"] = o.contacts_out;
        });
  }
  const std::string source = probing ? o.probing.recording.path : o.contacts;
  std::optional<geom::FilledGrid> filled;
  if (o.fill == "gpis") {
    filled = geom::fill_grid_with_gpis(
        probing ? probing->result.contacts : geom::read_contact_list_csv(o.contacts), source);
  }
  const geom::ContactGrid contacts =
      filled    ? filled->grid
      : probing ? geom::assemble_contact_grid(probing->result.contacts, o.probing.recording.path)
                : geom::read_contacts_csv(o.contacts);
  geom::PatchGridOptions grid_options;
  grid_options.method = geom::parse_patch_method(o.method);
  const geom::PatchGrid patches(contacts, grid_options);

  geom::TessellationOptions tess;
  tess.samples_per_side = o.samples;
  tess.solid = o.solid;
  tess.base_thickness = o.base_thickness;
  const geom::Mesh mesh = geom::tessellate(patches, tess);

  nlohmann::json summary = {
      {"contacts", source},
      {"grid", {{"rows", contacts.rows()}, {"cols", contacts.cols()}}},
      {"method", geom::to_string(patches.method())},
      {"patches", patches.patches().size()},
      {"patch_degree", patches.patches().front().degree_u()},
      {"samples_per_side", o.samples},
      {"solid", o.solid},
      {"mesh", mesh_summary(mesh)},
  };
  if (patches.method() != geom::PatchMethod::Hermite) {
    summary["control_points"] = control_point_report(patches.report());
  }
  if (filled) {
    nlohmann::json holes = nlohmann::json::array();
    for (std::size_t i = 0; i < filled->filled.size(); ++i) {
      holes.push_back({{"row", filled->filled[i].first},
                       {"col", filled->filled[i].second},
                       {"sigma_mm", filled->sigma[i]}});
    }
    summary["filled_by_gpis"] = holes;
  }
  if (!o.reference.empty()) summary["deviation"] = deviation_from_reference(mesh, o.reference);

  // All outputs are staged and appear together: a failure in any leaves none behind.
  geom::StagedOutputs outputs;
  outputs.stage(o.output, [&](const std::string& tmp) { geom::write_mesh(tmp, mesh); });
  summary["outputs"]["mesh"] = o.output;
  if (!o.iges.empty()) {
    outputs.stage(o.iges,
                  [&](const std::string& tmp) { geom::write_iges(tmp, patches.patches()); });
    summary["outputs"]["iges"] = o.iges;
  }
  if (!o.step.empty()) {
    outputs.stage(o.step,
                  [&](const std::string& tmp) { geom::write_step(tmp, patches.patches()); });
    summary["outputs"]["step"] = o.step;
  }
  if (probing) {
    summary["probing"] = probing_report(*probing);
    if (!o.contacts_out.empty()) {
      outputs.stage(o.contacts_out, [&](const std::string& tmp) {
        geom::write_contact_list_csv(tmp, probing->result.contacts);
      });
      summary["outputs"]["contacts"] = o.contacts_out;
    }
  }
  if (!o.summary.empty()) summary["outputs"]["summary"] = o.summary;
  summary["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.summary.empty()) {
    outputs.stage(o.summary, [&](const std::string& tmp) { write_json(tmp, summary); });
  }
  outputs.commit();
  print_reconstruct_summary(summary);
  return 0;
}

}  // namespace

Command add_reconstruct_command(CLI::App& parent) {
  auto options = std::make_shared<ReconstructOptions>();
  CLI::App* app = parent.add_subcommand(
      "reconstruct", "Contact grid -> NURBS patches -> mesh (STL/PLY/OBJ), IGES, STEP");
  auto* contacts = app->add_option("--contacts", options->contacts, "contacts CSV (doc/formats.md)")
                       ->check(CLI::ExistingFile);
  // Or the contacts straight from a probing recording (same options as `contacts extract`).
  add_recording_options(*app, options->probing.recording, false);
  app->add_option("--grid", options->probing.grid, "with --recording: the grid plan JSON")
      ->check(CLI::ExistingFile);
  app->add_option("--module-offset", options->probing.module_offset,
                  "with --recording: mm from the OMX tool point to the module's contact point");
  app->add_option("--contacts-out", options->contacts_out,
                  "with --recording: also write the extracted contacts CSV");
  auto* recording = app->get_option("--recording");
  contacts->excludes(recording);
  recording->needs("--grid");
  app->add_option("-o,--output", options->output, "output mesh (.stl, .ply or .obj)")->required();
  app->add_option("--method", options->method,
                  "patch method: hermite (C1 bicubic, default), thesis (exactly the thesis: "
                  "biquadratic, averaged centre), coons (biquadratic, Coons centre), gpis "
                  "(Gaussian-process implicit surface: mesh with a sigma field, NURBS fit)")
      ->check(CLI::IsMember(reconstruction_method_names()));
  add_gpis_options(*app, options->gpis);
  app->add_option("--fill", options->fill,
                  "patch methods: none (default: a grid with holes is refused) or gpis (each "
                  "missing contact from a Gaussian-process implicit surface of the others)")
      ->check(CLI::IsMember({"none", "gpis"}));
  app->add_option("--iges", options->iges, "also write the patches as IGES (entity 128)");
  app->add_option("--step", options->step, "also write the patches as STEP");
  app->add_option("--samples", options->samples, "samples per patch side (uniform in u, v)")
      ->check(CLI::Range(2, 1000));
  app->add_flag("--solid", options->solid, "close into a solid (walls + base) for 3D printing");
  app->add_option("--base-thickness", options->base_thickness,
                  "solid only: mm from the lowest point to the base")
      ->check(CLI::PositiveNumber);
  app->add_option("--reference", options->reference,
                  "ground-truth mesh: report the vertices' distances to it in the summary")
      ->check(CLI::ExistingFile);
  app->add_option("--summary", options->summary, "write a JSON summary here");
  return {app, [options] {
            if (options->contacts.empty() && options->probing.recording.path.empty()) {
              throw InputError("reconstruct",
                               "give --contacts FILE.csv or --recording FILE --grid PLAN.json");
            }
            return run_reconstruct(*options);
          }};
}

}  // namespace tactile::cli
