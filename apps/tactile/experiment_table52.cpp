// tactile experiment table-5.2: the thesis' Table 5.2 and Figure 5.1 in simulation. A
// simulated Kinect v1 looks at each of the five synthetic surfaces placed as in table-5.1,
// the region of interest is isolated (crop above the table, outlier removal), the cloud is
// aligned to the truth and measured with libeval. The tactile side of Figure 5.1 is
// computed in the same run (the same seeds as table-5.1, hence the same numbers) or read
// from a table-5.1 run (--tactile RUN51/table.json). Writes RUN/table.json (with the
// settings), table-5.2.md, figure-5.1.png, and per surface a heat map and the isolated
// cloud with its distances (PLY scalar fields).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "bar_chart.hpp"
#include "eval_report.hpp"
#include "experiments.hpp"
#include "kinect_view.hpp"
#include "report_util.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::cli {
namespace {

// Table 5.2 of the thesis (Kinect vs ground truth), mean and std (mm).
const std::vector<std::vector<ThesisValue>> kThesisTable52 = {
    {{1.05, 0.92}, {0.12, 1.13}, {1.02, 0.94}, {0.01, 0.79}, {0.003, 0.85}, {0.001, 0.75}},
    {{0.98, 0.89}, {0.12, 1.02}, {0.99, 0.88}, {-0.009, 0.88}, {0.001, 0.87}, {-0.001, 0.5}},
    {{0.96, 0.82}, {0.15, 1.31}, {1.03, 0.91}, {0.013, 0.90}, {-0.001, 0.98}, {0.001, 0.61}},
    {{1.02, 0.8}, {0.17, 1.25}, {1.07, 0.94}, {-0.019, 0.98}, {0.005, 0.72}, {0.002, 0.93}},
    {{1.23, 0.97}, {0.21, 1.127}, {1.26, 1.07}, {0.01, 0.79}, {0.010, 0.85}, {-0.002, 0.75}},
};

struct SurfaceResult {
  SurfaceCase surface;
  KinectView view;
  SurfaceEvaluation kinect;
  nlohmann::json tactile;  // a table_row_json row, or null
};

// The rows of a table-5.1 table.json by name. Throws InputError(path, ...).
nlohmann::json read_tactile_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the file");
  nlohmann::json table;
  try {
    table = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, "not a JSON document");
  }
  if (!table.contains("rows") || !table["rows"].is_array()) {
    throw InputError(path, "has no \"rows\" array (a table-5.1 table.json is expected)");
  }
  if (table.contains("experiment") && table["experiment"] != "table-5.1") {
    throw InputError(
        path, "is not a table-5.1 table.json (experiment " + table["experiment"].dump() + ")");
  }
  nlohmann::json by_name = nlohmann::json::object();
  for (const nlohmann::json& row : table["rows"]) {
    if (row.contains("name") && row["name"].is_string())
      by_name[row["name"].get<std::string>()] = row;
  }
  return by_name;
}

double stat_of(const nlohmann::json& row, const char* metric, const char* stat) {
  if (row.is_object() && row.contains(metric) && row[metric].contains(stat) &&
      row[metric][stat].is_number()) {
    return row[metric][stat].get<double>();
  }
  return NAN;
}

// Figure 5.1: U C/M, S C/M, C/C per surface, tactile and Kinect side by side.
void write_figure51(const std::string& path, const std::vector<SurfaceResult>& results) {
  std::vector<std::string> groups;
  const char* metrics[] = {"c2m", "c2m_signed", "c2c"};
  const char* names[] = {"U C/M", "S C/M", "C/C"};
  std::vector<BarSeries> series;
  for (int m = 0; m < 3; ++m) {
    series.push_back({std::string("tactile ") + names[m], {}, {}});
    series.push_back({std::string("Kinect ") + names[m], {}, {}});
  }
  for (const SurfaceResult& r : results) {
    groups.push_back("Surface " + r.surface.reference);
    const nlohmann::json kinect = table_row_json(r.surface.name, r.kinect);
    for (int m = 0; m < 3; ++m) {
      series[2 * m].value.push_back(stat_of(r.tactile, metrics[m], "mean"));
      series[2 * m].error.push_back(stat_of(r.tactile, metrics[m], "std"));
      series[2 * m + 1].value.push_back(stat_of(kinect, metrics[m], "mean"));
      series[2 * m + 1].error.push_back(stat_of(kinect, metrics[m], "std"));
    }
  }
  BarChartOptions options;
  options.title = "Figure 5.1 in simulation: tactile vs Kinect (mean +- std)";
  options.y_label = "distance (mm)";
  write_bar_chart_png(path, groups, series, options);
}

std::string markdown(const std::vector<SurfaceResult>& results, const Table52Options& o) {
  std::vector<eval::ThesisTableRow> kinect, thesis, tactile;
  std::string failures;
  double sum_kinect = 0, sum_tactile = 0;
  int paired = 0;
  for (const SurfaceResult& r : results) {
    const int number = r.surface.reference[0] - '0';
    thesis.push_back(thesis_values_row(r.surface.reference, kThesisTable52[number - 1]));
    if (r.kinect.evaluation) {
      kinect.push_back(thesis_row(r.surface.reference, *r.kinect.evaluation));
    } else {
      failures += "- " + r.surface.name + ": " + r.kinect.error + "\n";
    }
    const double t = stat_of(r.tactile, "c2m", "mean");
    if (r.kinect.evaluation && std::isfinite(t)) {
      sum_kinect += r.kinect.evaluation->stats(eval::Metric::C2M).mean;
      sum_tactile += t;
      ++paired;
    }
  }
  const KinectViewSettings& k = o.kinect;
  std::ostringstream out;
  out << "# Table 5.2 in simulation\n\n"
      << "Simulated Kinect v1 clouds of the five synthetic surfaces against the ground truth, "
      << "after alignment. Mean ± standard deviation (mm). Kinect " << k.distance_mm
      << " mm from the footprint centre, " << k.tilt_deg << "° from vertical, noise "
      << (k.noise ? "on" : "off") << "; crop above the table + " << k.table_clearance_mm
      << " mm, SOR " << k.sor_k << "/" << k.sor_std << "; seed " << o.settings.seed << ".\n\n"
      << "## This run (Kinect)\n\n"
      << eval::thesis_table_markdown(kinect, eval::ThesisTableLayout::Full, "Surfaces", 3) << "\n"
      << "## Thesis, Table 5.2\n\n"
      << eval::thesis_table_markdown(thesis, eval::ThesisTableLayout::Full, "Surfaces", 3);
  if (paired > 0) {
    out << "\nMean unsigned C/M over " << paired << " surfaces: tactile "
        << format_number(sum_tactile / paired) << " mm, Kinect "
        << format_number(sum_kinect / paired) << " mm (Kinect "
        << format_number(100.0 * (sum_kinect / sum_tactile - 1.0))
        << " % higher; the thesis reports about 60 %).\n";
  }
  if (!failures.empty()) out << "\n## Not evaluated\n\n" << failures;
  return out.str();
}

SurfaceResult run_surface(const SurfaceCase& surface, std::uint64_t seed,
                          const nlohmann::json& given, const Table52Options& o) {
  const ExperimentSettings& s = o.settings;
  SurfaceResult r;
  r.surface = surface;
  geom::ReferenceSurfaceOptions mesh_options;
  mesh_options.resolution_mm = s.resolution;
  const geom::Mesh truth =
      sense::place_on_table(geom::make_reference_surface(surface.reference, mesh_options));
  log_stage(surface.name + ": Kinect");
  r.view = simulate_kinect_view(truth, o.kinect, seed + 500);
  log_stage(surface.name + ": " + std::to_string(r.view.roi.cloud.size()) +
            " Kinect points; align and evaluate");
  r.kinect.method = "kinect";
  const eval::Geometry truth_geometry(truth), kinect_geometry(r.view.roi.cloud);
  r.kinect.evaluation = evaluate_aligned(truth_geometry, kinect_geometry, s);
  if (!is_oracle_alignment(s.align))
    r.kinect.oracle = evaluate_oracle(truth_geometry, kinect_geometry, s);
  if (!o.tactile_table.empty()) {
    r.tactile = given.contains(surface.name) ? given[surface.name] : nlohmann::json();
  } else if (!o.no_tactile) {
    log_stage(surface.name + ": probing (tactile side of Figure 5.1)");
    const ProbedSurface probed = probe_surface(surface, s, seed);
    r.tactile = table_row_json(
        surface.name,
        reconstruct_and_evaluate(probed.truth, probed.contacts.contacts, o.method, s));
  }
  return r;
}

nlohmann::json table_json(const std::vector<SurfaceResult>& results, const Table52Options& o) {
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json tactile_rows = nlohmann::json::array();
  for (const SurfaceResult& r : results) {
    nlohmann::json row = table_row_json(r.surface.name, r.kinect);
    row["kinect"] = kinect_view_json(r.view);
    rows.push_back(row);
    if (!r.tactile.is_null()) tactile_rows.push_back(r.tactile);
  }
  const KinectViewSettings& k = o.kinect;
  nlohmann::json settings = settings_json(o.settings);
  settings["method"] = o.method;
  settings["tactile_from"] = o.tactile_table.empty() ? "this run" : o.tactile_table;
  settings["kinect"] = {{"distance_mm", k.distance_mm},
                        {"tilt_deg", k.tilt_deg},
                        {"noise", k.noise},
                        {"max_incidence_deg", k.max_incidence_deg},
                        {"table_clearance_mm", k.table_clearance_mm},
                        {"crop_margin_mm", k.crop_margin_mm},
                        {"remove_plane_mm", k.remove_plane_mm},
                        {"sor", {k.sor_k, k.sor_std}}};
  return {{"rows", rows},
          {"rows_tactile", tactile_rows},
          {"experiment", "table-5.2"},
          {"settings", settings},
          {"alignment", alignment_summary(rows, o.settings)}};
}

}  // namespace

ExperimentFiles run_table52(const Table52Options& o) {
  const std::vector<SurfaceCase> surfaces = select_thesis_surfaces(o.surfaces);
  const nlohmann::json given =
      o.tactile_table.empty() ? nlohmann::json() : read_tactile_rows(o.tactile_table);
  std::vector<SurfaceResult> results;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    // table-5.1's seed of this surface
    results.push_back(run_surface(surfaces[i], surface_seed(o.settings, i), given, o));
  }
  ExperimentOutputs outputs(o.settings.output);
  const nlohmann::json table = table_json(results, o);
  outputs.table("Table 5.2 in simulation: Kinect vs truth (thesis beside)", "table.json", table,
                "table-5.2.md", markdown(results, o) + alignment_markdown(table["rows"]));
  outputs.figure("figure-5.1.png", "Figure 5.1: tactile and Kinect mean distances",
                 [&](const std::string& tmp) { write_figure51(tmp, results); });
  for (const SurfaceResult& r : results) {
    outputs.figure(
        r.surface.name + "_kinect_c2m.png",
        r.surface.name + ": cloud-to-mesh distance of the Kinect cloud",
        [&](const std::string& tmp) { write_distance_heatmap(tmp, *r.kinect.evaluation); });
    outputs.file(r.surface.name + "_kinect.ply", [&](const std::string& tmp) {
      eval::write_cloud_ply(tmp, eval::distances_as_cloud(*r.kinect.evaluation));
    });
  }
  return outputs.commit();
}

Command add_table52_experiment(CLI::App& parent) {
  auto o = std::make_shared<Table52Options>();
  CLI::App* app = parent.add_subcommand(
      "table-5.2",
      "Thesis Table 5.2 and Figure 5.1: simulated Kinect clouds of the five surfaces vs the "
      "truth, next to the tactile reconstructions");
  add_experiment_options(*app, o->settings);
  add_kinect_view_options(*app, o->kinect);
  add_patch_method_option(*app, o->method);
  app->add_option("--surfaces", o->surfaces, "which surfaces, e.g. 1,3")->capture_default_str();
  app->add_option("--tactile", o->tactile_table,
                  "tactile side from a table-5.1 run's table.json instead of probing here");
  app->add_flag("--no-tactile", o->no_tactile, "Kinect only (Figure 5.1 without tactile bars)");
  return experiment_with_seed_study(app, o, "table-5.2", run_table52);
}

}  // namespace tactile::cli
