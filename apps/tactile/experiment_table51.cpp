// tactile experiment table-5.1: the thesis' Table 5.1 in simulation. The five synthetic
// surfaces are probed by the simulated arm and module, the contacts come from the
// recordings by the real-data code, the reconstructions are evaluated against the truth
// with automatic alignment. Writes RUN/table.json, RUN/table-5.1.md, RUN/run.json and a
// heat map per surface (doc/results.md discusses the full-settings run).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "eval_report.hpp"
#include "experiments.hpp"
#include "report_util.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/sense/contact_flags.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/recording_csv.hpp"

namespace tactile::cli {
namespace {

// Table 5.1 of the thesis, mean and std (mm) per cell, in the table's column order.
const std::vector<std::vector<ThesisValue>> kThesisTable51 = {
    {{0.75, 0.53}, {0.017, 0.93}, {0.75, 0.54}, {-0.009, 0.32}, {0.01, 0.38}, {0.005, 0.43}},
    {{0.70, 0.52}, {0.011, 0.90}, {0.69, 0.48}, {-0.005, 0.48}, {0.02, 0.42}, {0.009, 0.41}},
    {{0.53, 0.42}, {0.014, 0.95}, {0.49, 0.37}, {0.044, 0.36}, {0.004, 0.75}, {0.016, 0.12}},
    {{0.72, 0.57}, {0.012, 0.88}, {0.67, 0.60}, {0.003, 0.59}, {0.007, 0.72}, {-0.017, 0.14}},
    {{0.55, 0.42}, {0.003, 0.75}, {0.59, 0.44}, {0.012, 0.17}, {0.008, 0.25}, {0.009, 0.57}},
};

std::vector<SurfaceCase> selected_surfaces(const Table51Options& o) {
  std::vector<SurfaceCase> out = select_thesis_surfaces(o.surfaces);
  for (SurfaceCase& s : out) {
    if (s.reference == "2") s.module_offset_mm = o.surface2_offset;
  }
  return out;
}

struct SurfaceResult {
  SurfaceCase surface;
  ProbedSurface probed;
  SurfaceEvaluation primary;
  std::optional<SurfaceEvaluation> compared;
};

nlohmann::json probing_json(const ProbedSurface& p) {
  std::size_t blocked = 0;
  std::size_t flagged = 0;
  for (const auto& a : p.simulation.approaches) blocked += a.case_touched;
  for (const auto& c : p.contacts.contacts) flagged += c.flags != 0;
  return {{"grid", {{"rows", p.simulation.plan.rows}, {"cols", p.simulation.plan.cols}}},
          {"module_offset_mm", p.simulation.plan.module_offset},
          {"contacts", p.contacts.contacts.size()},
          {"missing", p.contacts.missing.size()},
          {"blocked_by_case", blocked},
          {"flagged", flagged},
          {"frames", p.simulation.recording.size()}};
}

std::string markdown(const std::vector<SurfaceResult>& results, const Table51Options& o) {
  std::vector<eval::ThesisTableRow> ours;
  std::vector<eval::ThesisTableRow> thesis;
  std::string failures;
  for (const SurfaceResult& r : results) {
    const int number = r.surface.reference[0] - '0';
    thesis.push_back(thesis_values_row(std::to_string(number), kThesisTable51[number - 1]));
    if (r.primary.evaluation) {
      ours.push_back(thesis_row(std::to_string(number), *r.primary.evaluation));
    } else {
      failures += "- " + r.surface.name + ": " + r.primary.error + "\n";
    }
  }
  std::ostringstream out;
  out << "# Table 5.1 in simulation\n\n"
      << "Tactile reconstructions (" << o.method << " patches) of the five synthetic surfaces "
      << "against the ground truth, after automatic alignment. Mean ± standard deviation (mm). "
      << "Grid spacing " << o.settings.spacing << " mm, noise profile '" << o.settings.noise.profile
      << "', seed " << o.settings.seed << ".\n\n"
      << "## This run\n\n"
      << eval::thesis_table_markdown(ours, eval::ThesisTableLayout::Full, "Surfaces", 3) << "\n"
      << "## Thesis, Table 5.1\n\n"
      << eval::thesis_table_markdown(thesis, eval::ThesisTableLayout::Full, "Surfaces", 3);
  bool any_compared = false;
  std::vector<eval::ThesisTableRow> compared;
  for (const SurfaceResult& r : results) {
    if (r.compared && r.compared->evaluation) {
      any_compared = true;
      compared.push_back(thesis_row(r.surface.reference, *r.compared->evaluation));
    }
  }
  if (any_compared) {
    out << "\n## This run, " << o.compare_method << " patches\n\n"
        << eval::thesis_table_markdown(compared, eval::ThesisTableLayout::Full, "Surfaces", 3);
  }
  if (!failures.empty()) out << "\n## Not reconstructed\n\n" << failures;
  return out.str();
}

nlohmann::json table_json(const std::vector<SurfaceResult>& results, const Table51Options& o) {
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json compared_rows = nlohmann::json::array();
  for (const SurfaceResult& r : results) {
    nlohmann::json row = table_row_json(r.surface.name, r.primary);
    row["probing"] = probing_json(r.probed);
    rows.push_back(row);
    if (r.compared) compared_rows.push_back(table_row_json(r.surface.name, *r.compared));
  }
  nlohmann::json table = {{"rows", rows},
                          {"experiment", "table-5.1"},
                          {"method", o.method},
                          {"settings", settings_json(o.settings)},
                          {"alignment", alignment_summary(rows, o.settings)}};
  if (o.compare_method != "none") table["rows_" + o.compare_method] = compared_rows;
  return table;
}

SurfaceResult run_surface(const SurfaceCase& surface, std::uint64_t seed, const Table51Options& o) {
  const ExperimentSettings& s = o.settings;
  SurfaceResult r;
  r.surface = surface;
  log_stage(surface.name + ": probing");
  r.probed = probe_surface(surface, s, seed);
  log_stage(surface.name + ": " + std::to_string(r.probed.contacts.contacts.size()) +
            " contacts; reconstruct and evaluate (" + o.method + ")");
  r.primary = reconstruct_and_evaluate(r.probed.truth, r.probed.contacts.contacts, o.method, s);
  if (o.compare_method != "none") {
    log_stage(surface.name + ": " + o.compare_method + " patches");
    r.compared =
        reconstruct_and_evaluate(r.probed.truth, r.probed.contacts.contacts, o.compare_method, s);
  }
  return r;
}

void stage_surface_files(ExperimentOutputs& outputs, const SurfaceResult& r,
                         const Table51Options& o) {
  const std::string& name = r.surface.name;
  if (r.primary.evaluation) {
    outputs.figure(
        name + "_c2m.png",
        "Surface " + r.surface.reference +
            ": cloud-to-mesh distance of the reconstruction to the truth",
        [&](const std::string& tmp) { write_distance_heatmap(tmp, *r.primary.evaluation); });
    outputs.file(name + "_reconstruction.stl",
                 [&](const std::string& tmp) { geom::write_mesh(tmp, *r.primary.reconstruction); });
  }
  if (o.keep_recordings) {
    outputs.file(name + "/recording.csv", [&](const std::string& tmp) {
      sense::write_recording_csv(tmp, r.probed.simulation.recording);
    });
  }
  if (!o.keep_recordings && !o.keep_truth) return;
  outputs.file(name + "/plan.json", [&](const std::string& tmp) {
    sense::write_grid_plan(tmp, r.probed.simulation.plan);
  });
  outputs.file(name + "/truth.stl",
               [&](const std::string& tmp) { geom::write_mesh(tmp, r.probed.truth); });
  if (r.primary.evaluation) {
    outputs.mesh_pair("Surface " + r.surface.reference, name + "_reconstruction.stl",
                      name + "/truth.stl");
  }
}

}  // namespace

ExperimentFiles run_table51(const Table51Options& o) {
  const std::vector<SurfaceCase> surfaces = selected_surfaces(o);
  std::vector<SurfaceResult> results;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    results.push_back(run_surface(surfaces[i], surface_seed(o.settings, i), o));
  }
  ExperimentOutputs outputs(o.settings.output);
  const nlohmann::json table = table_json(results, o);
  outputs.table("Table 5.1 in simulation (thesis beside)", "table.json", table, "table-5.1.md",
                markdown(results, o) + alignment_markdown(table["rows"]));
  for (const SurfaceResult& r : results) stage_surface_files(outputs, r, o);
  return outputs.commit();
}

Command add_table51_experiment(CLI::App& parent) {
  auto o = std::make_shared<Table51Options>();
  CLI::App* app =
      parent.add_subcommand("table-5.1",
                            "Thesis Table 5.1: probe the five synthetic surfaces in simulation, "
                            "reconstruct, evaluate against the truth");
  add_experiment_options(*app, o->settings);
  add_patch_method_option(*app, o->method);
  app->add_option("--compare-method", o->compare_method,
                  "a second patch method evaluated on the same contacts (none: skip)")
      ->check(CLI::IsMember(patch_method_names_or_none()))
      ->capture_default_str();
  app->add_option("--surfaces", o->surfaces, "which surfaces, e.g. 1,3")->capture_default_str();
  app->add_option("--surface2-offset", o->surface2_offset,
                  "module offset on surface 2 (mm; the thesis used 20)")
      ->capture_default_str();
  app->add_flag("--keep-recordings", o->keep_recordings,
                "also write RUN/surfaceN/{recording.csv, plan.json, truth.stl}");
  return experiment_with_seed_study(app, o, "table-5.1", run_table51);
}

}  // namespace tactile::cli
