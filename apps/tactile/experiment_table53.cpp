// tactile experiment table-5.3: the thesis' Table 5.3 in simulation. The four everyday
// objects (mug, shampoo bottle, hair comb, aerosol can) lie on the table (smallest extent
// vertical, longest along the arm's x), the simulated arm probes the top of each (a grid
// over the central half of the short side, inset by the module's radius along the long
// side), a simulated Kinect looks at it. The thesis had no ground truth for the objects and
// compared tactile with Kinect; here both are also measured against the truth. Writes
// RUN/table.json, RUN/table-5.3.md and heat maps (doc/results.md discusses the full run).
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>

#include "eval_report.hpp"
#include "experiments.hpp"
#include "kinect_view.hpp"
#include "report_util.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::cli {
namespace {

struct ObjectCase {
  std::string name;      // geom reference name
  std::string title;     // the thesis' row name
  ThesisValue cells[4];  // Table 5.3: C/C, C/C (X), (Y), (Z), tactile vs visual
};

const ObjectCase kObjects[] = {
    {"mug", "Mug", {{1.4, 1.24}, {0.3, 0.8}, {0.9, 1.1}, {0.3, 0.9}}},
    {"shampoo", "Shampoo bottle", {{1.5, 1.4}, {0.9, 1.1}, {0.7, 1.07}, {1.0, 0.6}}},
    {"comb", "Hair comb", {{1.56, 1.37}, {0.5, 0.90}, {1.3, 0.98}, {0.6, 1.15}}},
    {"aerosol", "Aerosol deodorant", {{1.27, 1.35}, {0.8, 0.6}, {0.8, 0.8}, {0.7, 1.17}}},
};

std::vector<ObjectCase> selected_objects(const std::string& list) {
  std::vector<ObjectCase> out;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto it = std::find_if(std::begin(kObjects), std::end(kObjects),
                                 [&](const ObjectCase& c) { return c.name == item; });
    if (it == std::end(kObjects)) {
      throw InputError("--objects", "'" + item + "' is not one of mug, shampoo, comb, aerosol");
    }
    out.push_back(*it);
  }
  if (out.empty()) throw InputError("--objects", "no object selected");
  return out;
}

struct ObjectResult {
  ObjectCase object;
  ProbedSurface probed;
  KinectView view;
  SurfaceEvaluation tactile_truth;
  SurfaceEvaluation kinect_truth;
  SurfaceEvaluation tactile_kinect;
};

std::string markdown(const std::vector<ObjectResult>& results, const Table53Options& o) {
  std::vector<eval::ThesisTableRow> tk, thesis, tt, kt;
  std::string failures;
  for (const ObjectResult& r : results) {
    thesis.push_back(thesis_values_row(
        r.object.title,
        std::vector<ThesisValue>(std::begin(r.object.cells), std::end(r.object.cells))));
    if (r.tactile_kinect.evaluation)
      tk.push_back(thesis_row(r.object.title, *r.tactile_kinect.evaluation));
    if (r.tactile_truth.evaluation) {
      tt.push_back(thesis_row(r.object.title, *r.tactile_truth.evaluation));
    } else {
      failures += "- " + r.object.name + ": " + r.tactile_truth.error + "\n";
    }
    kt.push_back(thesis_row(r.object.title, *r.kinect_truth.evaluation));
  }
  std::ostringstream out;
  out << "# Table 5.3 in simulation\n\n"
      << "The four everyday objects lying on the table: tactile reconstructions (" << o.method
      << " patches, " << o.settings.spacing << " mm grid over the central "
      << format_number(100 * o.probe_fraction) << " % of the short side) and simulated Kinect "
      << "clouds (" << o.kinect.distance_mm << " mm, " << o.kinect.tilt_deg
      << "° from vertical). Mean ± standard deviation (mm), seed " << o.settings.seed << ".\n\n"
      << "## This run: tactile vs Kinect (the thesis' comparison)\n\n"
      << eval::thesis_table_markdown(tk, eval::ThesisTableLayout::CloudOnly, "Objects", 3) << "\n"
      << "## Thesis, Table 5.3 (tactile vs visual)\n\n"
      << eval::thesis_table_markdown(thesis, eval::ThesisTableLayout::CloudOnly, "Objects", 3)
      << "\n## This run: tactile vs ground truth\n\n"
      << eval::thesis_table_markdown(tt, eval::ThesisTableLayout::Full, "Objects", 3) << "\n"
      << "## This run: Kinect vs ground truth\n\n"
      << eval::thesis_table_markdown(kt, eval::ThesisTableLayout::Full, "Objects", 3);
  if (!failures.empty()) out << "\n## Not reconstructed\n\n" << failures;
  return out.str();
}

nlohmann::json probing_summary(const ProbedSurface& p) {
  return {{"grid", {{"rows", p.simulation.plan.rows}, {"cols", p.simulation.plan.cols}}},
          {"contacts", p.contacts.contacts.size()},
          {"missing", p.contacts.missing.size()}};
}

ObjectResult run_object(const ObjectCase& object, const Table53Options& o, std::uint64_t seed) {
  const ExperimentSettings& s = o.settings;
  ObjectResult r;
  r.object = object;
  geom::ReferenceSurfaceOptions mesh_options;
  mesh_options.resolution_mm = s.resolution;
  const geom::Mesh truth =
      sense::place_on_table(lay_down(geom::make_reference_surface(object.name, mesh_options)));
  log_stage(object.name + ": probing");
  r.probed = probe_mesh(truth, object_plan(truth, s.spacing, o.probe_fraction), 0.0, s, seed);
  log_stage(object.name + ": " + std::to_string(r.probed.contacts.contacts.size()) +
            " contacts; reconstruct and evaluate");
  r.tactile_truth = reconstruct_and_evaluate(truth, r.probed.contacts.contacts, o.method, s);
  log_stage(object.name + ": Kinect");
  r.view = simulate_kinect_view(truth, o.kinect, seed + 500);
  const eval::Geometry truth_geometry(truth);
  const eval::Geometry kinect_geometry(r.view.roi.cloud);
  r.kinect_truth.method = "kinect";
  r.kinect_truth.evaluation = evaluate_aligned(truth_geometry, kinect_geometry, s);
  if (!is_oracle_alignment(s.align)) {
    r.kinect_truth.oracle = evaluate_oracle(truth_geometry, kinect_geometry, s);
  }
  r.tactile_kinect.method = o.method;
  if (r.tactile_truth.reconstruction) {
    log_stage(object.name + ": tactile vs Kinect");
    r.tactile_kinect.evaluation =
        evaluate_aligned(kinect_geometry, eval::Geometry(*r.tactile_truth.reconstruction), s);
  } else {
    r.tactile_kinect.error = r.tactile_truth.error;
  }
  return r;
}

nlohmann::json table_json(const std::vector<ObjectResult>& results, const Table53Options& o) {
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json tactile_rows = nlohmann::json::array();
  nlohmann::json kinect_rows = nlohmann::json::array();
  for (const ObjectResult& r : results) {
    rows.push_back(table_row_json(r.object.name, r.tactile_kinect));
    nlohmann::json tactile = table_row_json(r.object.name, r.tactile_truth);
    tactile["probing"] = probing_summary(r.probed);
    tactile_rows.push_back(tactile);
    nlohmann::json kinect = table_row_json(r.object.name, r.kinect_truth);
    kinect["kinect"] = kinect_view_json(r.view);
    kinect_rows.push_back(kinect);
  }
  nlohmann::json settings = settings_json(o.settings);
  settings["method"] = o.method;
  settings["probe_fraction"] = o.probe_fraction;
  settings["kinect_distance_mm"] = o.kinect.distance_mm;
  settings["kinect_tilt_deg"] = o.kinect.tilt_deg;
  settings["kinect_noise"] = o.kinect.noise;
  return {{"rows", rows},
          {"rows_tactile_truth", tactile_rows},
          {"rows_kinect_truth", kinect_rows},
          {"experiment", "table-5.3"},
          {"rows_are", "tactile reconstruction vs Kinect cloud (C/C only)"},
          {"settings", settings},
          {"alignment", alignment_summary(rows, o.settings)},
          {"alignment_tactile_truth", alignment_summary(tactile_rows, o.settings)},
          {"alignment_kinect_truth", alignment_summary(kinect_rows, o.settings)}};
}

void stage_object_files(ExperimentOutputs& outputs, const ObjectResult& r) {
  const std::string& name = r.object.name;
  outputs.figure(
      name + "_kinect_c2m.png", name + ": Kinect cloud vs truth",
      [&](const std::string& tmp) { write_distance_heatmap(tmp, *r.kinect_truth.evaluation); });
  if (r.tactile_truth.evaluation) {
    outputs.figure(
        name + "_tactile_c2m.png", name + ": tactile reconstruction vs truth",
        [&](const std::string& tmp) { write_distance_heatmap(tmp, *r.tactile_truth.evaluation); });
    outputs.file(name + "_reconstruction.stl", [&](const std::string& tmp) {
      geom::write_mesh(tmp, *r.tactile_truth.reconstruction);
    });
    outputs.mesh_pair(r.object.title, name + "_reconstruction.stl", name + "_truth.stl");
  }
  outputs.file(name + "_truth.stl",
               [&](const std::string& tmp) { geom::write_mesh(tmp, r.probed.truth); });
}

}  // namespace

ExperimentFiles run_table53(const Table53Options& o) {
  if (!(o.probe_fraction > 0 && o.probe_fraction <= 1)) {
    throw InputError("--probe-fraction", "must be in (0, 1]");
  }
  const std::vector<ObjectCase> objects = selected_objects(o.objects);
  std::vector<ObjectResult> results;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    results.push_back(run_object(objects[i], o, surface_seed(o.settings, i)));
  }
  ExperimentOutputs outputs(o.settings.output);
  const nlohmann::json table = table_json(results, o);
  outputs.table("Table 5.3 in simulation: tactile vs Kinect (thesis beside)", "table.json", table,
                "table-5.3.md",
                markdown(results, o) + alignment_markdown(table["rows_tactile_truth"]));
  for (const ObjectResult& r : results) stage_object_files(outputs, r);
  return outputs.commit();
}

Command add_table53_experiment(CLI::App& parent) {
  auto o = std::make_shared<Table53Options>();
  CLI::App* app = parent.add_subcommand(
      "table-5.3",
      "Thesis Table 5.3: the four everyday objects, tactile vs simulated Kinect (and both vs "
      "the truth)");
  add_experiment_options(*app, o->settings);
  add_kinect_view_options(*app, o->kinect);
  add_patch_method_option(*app, o->method);
  app->add_option("--objects", o->objects, "which objects, e.g. mug,comb")->capture_default_str();
  app->add_option("--probe-fraction", o->probe_fraction,
                  "part of the lying object's short side the grid covers (0..1]")
      ->capture_default_str();
  return experiment_with_seed_study(app, o, "table-5.3", run_table53);
}

}  // namespace tactile::cli
