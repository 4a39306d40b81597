// tactile experiment sensitivity: reconstruction error against grid spacing and against
// orientation noise, on simulated probing of the thesis surfaces. Writes
// RUN/sensitivity.json, RUN/sensitivity.md and two PNG plots.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "eval_report.hpp"
#include "experiments.hpp"
#include "line_plot.hpp"
#include "report_util.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli {
namespace {

std::vector<double> parse_list(const std::string& text, const std::string& option, double min) {
  std::vector<double> out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v) || v < min) {
      throw InputError(option, "'" + item + "' is not a number >= " + format_number(min));
    }
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option, "empty list");
  return out;
}

std::vector<SurfaceCase> pick(const std::string& text) {
  const std::vector<SurfaceCase> all = thesis_surfaces();
  std::vector<SurfaceCase> out;
  for (double v : parse_list(text, "--surfaces", 1)) {
    const int k = static_cast<int>(v);
    if (k != v || k > 5) throw InputError("--surfaces", "surfaces are 1..5");
    out.push_back(all[static_cast<std::size_t>(k - 1)]);
  }
  return out;
}

// Each contact normal tilted by a Gaussian angle (std sigma) about a random horizontal
// axis: orientation errors per contact, which the MARG's noise averaged over a hold does
// not produce (settling, hysteresis of the compliant body, miscalibration).
std::vector<geom::Contact> tilt_normals(std::vector<geom::Contact> contacts, double sigma_rad,
                                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> angle(0.0, sigma_rad);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * M_PI);
  for (geom::Contact& c : contacts) {
    const double a = angle(rng);
    const double h = heading(rng);
    const Eigen::Vector3d axis(std::cos(h), std::sin(h), 0.0);
    c.normal = Eigen::AngleAxisd(a, axis) * c.normal;
    c.orientation.reset();
  }
  return contacts;
}

double mean_of(const SurfaceEvaluation& e, eval::Metric metric) {
  if (!e.evaluation) return NAN;
  const eval::DistanceStats* s = e.evaluation->find_stats(metric);
  return s ? s->mean : NAN;
}

}  // namespace

ExperimentFiles run_sensitivity(const SensitivityOptions& o) {
  const ExperimentSettings& base = o.settings;
  const std::vector<SurfaceCase> surfaces = pick(o.surfaces);
  const std::vector<double> spacings = parse_list(o.spacings, "--spacings", 1.0);
  const std::vector<double> tilts = parse_list(o.tilts, "--tilts", 0.0);
  nlohmann::json by_spacing = nlohmann::json::array();
  nlohmann::json by_tilt = nlohmann::json::array();
  std::vector<PlotSeries> spacing_plot;
  std::vector<PlotSeries> tilt_plot;
  std::ostringstream md;
  md << "# Sensitivity of the simulated tactile reconstruction\n\n"
     << "Mean unsigned C2M (mm) after alignment (" << base.align << "), " << o.method
     << " patches, noise profile '" << base.noise.profile << "', seed " << base.seed << ".\n\n";
  std::ostringstream spacing_md;
  std::ostringstream tilt_md;
  spacing_md << "| surface |";
  for (double s : spacings) spacing_md << " " << format_number(s) << " mm |";
  spacing_md << "\n|---|";
  for (std::size_t i = 0; i < spacings.size(); ++i) spacing_md << "---|";
  spacing_md << "\n";
  tilt_md << "| surface |";
  for (double t : tilts) tilt_md << " " << format_number(t) << "° |";
  tilt_md << "\n|---|";
  for (std::size_t i = 0; i < tilts.size(); ++i) tilt_md << "---|";
  tilt_md << "\n";

  std::size_t index = 0;
  for (const SurfaceCase& surface : surfaces) {
    PlotSeries sp{surface.name, {}, {}};
    spacing_md << "| " << surface.name << " |";
    std::vector<geom::Contact> at_default;
    geom::Mesh truth;
    for (double spacing : spacings) {
      ExperimentSettings s = base;
      s.spacing = spacing;
      log_stage(surface.name + " at " + format_number(spacing) + " mm");
      SurfaceEvaluation e;
      try {
        const ProbedSurface probed = probe_surface(surface, s, surface_seed(base, index));
        e = reconstruct_and_evaluate(probed.truth, probed.contacts.contacts, o.method, s);
        if (spacing == base.spacing) {
          at_default = probed.contacts.contacts;
          truth = probed.truth;
        }
      } catch (const InputError& err) {
        e.error = err.what();  // e.g. fewer than 2 points per side at a coarse spacing
      }
      nlohmann::json row = table_row_json(surface.name, e);
      row["spacing_mm"] = spacing;
      by_spacing.push_back(row);
      sp.x.push_back(spacing);
      sp.y.push_back(mean_of(e, eval::Metric::C2M));
      spacing_md << " " << (std::isnan(sp.y.back()) ? "n/a" : format_number(sp.y.back())) << " |";
    }
    spacing_md << "\n";
    spacing_plot.push_back(sp);

    if (at_default.empty()) {
      ExperimentSettings s = base;
      const ProbedSurface probed = probe_surface(surface, s, surface_seed(base, index));
      at_default = probed.contacts.contacts;
      truth = probed.truth;
    }
    PlotSeries tp{surface.name, {}, {}};
    tilt_md << "| " << surface.name << " |";
    for (double tilt : tilts) {
      log_stage(surface.name + " with " + format_number(tilt) + " deg normal noise");
      const SurfaceEvaluation e = reconstruct_and_evaluate(
          truth, tilt_normals(at_default, tilt * M_PI / 180.0, base.seed + 77 * index), o.method,
          base);
      nlohmann::json row = table_row_json(surface.name, e);
      row["normal_noise_deg"] = tilt;
      by_tilt.push_back(row);
      tp.x.push_back(tilt);
      tp.y.push_back(mean_of(e, eval::Metric::C2M));
      tilt_md << " " << (std::isnan(tp.y.back()) ? "n/a" : format_number(tp.y.back())) << " |";
    }
    tilt_md << "\n";
    tilt_plot.push_back(tp);
    ++index;
  }
  md << "## Against grid spacing\n\n"
     << spacing_md.str() << "\n## Against orientation noise at " << format_number(base.spacing)
     << " mm spacing\n\nEach contact normal tilted by a Gaussian angle of the given standard "
        "deviation about a random horizontal axis.\n\n"
     << tilt_md.str();

  const nlohmann::json json = {{"experiment", "sensitivity"},
                               {"method", o.method},
                               {"settings", settings_json(base)},
                               {"spacing", by_spacing},
                               {"orientation_noise", by_tilt}};
  ExperimentOutputs outputs(base.output);
  outputs.table("Sensitivity: grid spacing and orientation noise", "sensitivity.json", json,
                "sensitivity.md", md.str());
  outputs.figure("sensitivity_spacing.png", "Mean C2M against the grid spacing",
                 [&](const std::string& tmp) {
                   write_line_plot_png(tmp, spacing_plot,
                                       {"Reconstruction error vs grid spacing", "grid spacing (mm)",
                                        "mean C2M (mm)", 900, 600});
                 });
  outputs.figure("sensitivity_orientation.png",
                 "Mean C2M against the orientation noise of the normals",
                 [&](const std::string& tmp) {
                   write_line_plot_png(tmp, tilt_plot,
                                       {"Reconstruction error vs orientation noise",
                                        "normal noise (deg, std)", "mean C2M (mm)", 900, 600});
                 });
  return outputs.commit();
}

Command add_sensitivity_experiment(CLI::App& parent) {
  auto o = std::make_shared<SensitivityOptions>();
  CLI::App* app = parent.add_subcommand(
      "sensitivity", "Reconstruction error against grid spacing and orientation noise");
  add_experiment_options(*app, o->settings);
  add_patch_method_option(*app, o->method);
  app->add_option("--surfaces", o->surfaces, "which surfaces, e.g. 1,3,5")->capture_default_str();
  app->add_option("--spacings", o->spacings, "grid spacings (mm)")->capture_default_str();
  app->add_option("--tilts", o->tilts, "normal noise levels (degrees, std)")->capture_default_str();
  return {app, [o] { return print_experiment_result(run_sensitivity(*o)); }};
}

}  // namespace tactile::cli
