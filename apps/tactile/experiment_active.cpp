// tactile experiment active: active probing against the grid (issue 21, doc/results.md
// "Active probing"). On each surface and seed the thesis grid is probed (Hermite patches
// on it give the target C/M), then the same number of approaches in three orders, each
// reconstructed by GPIS over the grid's footprint at checkpoints: grid (the thesis grid in
// its serpentine visiting order), random (a 3 x 3 seed, then random reachable candidates)
// and active (the seed, then the best GPIS posterior score, --criterion,
// sense::NextBestTouch). Writes
// RUN/active.json, RUN/active.md and a C/M-against-contacts plot per surface.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "active_probing_cli.hpp"
#include "eval_report.hpp"
#include "experiments.hpp"
#include "line_plot.hpp"
#include "report_util.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/grid_plan.hpp"

namespace tactile::cli {
namespace {

const std::array<const char*, 3> kStrategies = {"grid", "random", "active"};

struct ActiveCase {
  std::string name;  // surface1 .. surface5, mug
  geom::Mesh truth;
  sense::GridPlan plan;
  double module_offset_mm = 0.0;
  std::size_t index = 0;  // 0..4 the thesis surfaces, 5 the mug (surface_seed's index)
};

// The mug lying on its side (longest extent along x, smallest vertical), probed over the
// central half of its short side with the long side inset by the module's radius: the
// object and grid of `tactile experiment table-5.3 --objects mug`.
ActiveCase mug_case(const ExperimentSettings& s) {
  geom::ReferenceSurfaceOptions options;
  options.resolution_mm = s.resolution;
  ActiveCase c;
  c.name = "mug";
  c.index = 5;
  c.truth = sense::place_on_table(lay_down(geom::make_reference_surface("mug", options)));
  c.plan = object_plan(c.truth, s.spacing, 0.5);
  return c;
}

std::vector<ActiveCase> select_cases(const std::string& list, const ExperimentSettings& s) {
  std::vector<ActiveCase> out;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item == "mug") {
      out.push_back(mug_case(s));
      continue;
    }
    if (item.size() != 1 || item[0] < '1' || item[0] > '5') {
      throw InputError("--surfaces", "'" + item + "' is not a surface number 1..5 or mug");
    }
    const SurfaceCase surface = select_thesis_surfaces(item).front();
    geom::ReferenceSurfaceOptions options;
    options.resolution_mm = s.resolution;
    ActiveCase c;
    c.name = surface.name;
    c.index = static_cast<std::size_t>(surface.reference[0] - '1');
    c.module_offset_mm = surface.module_offset_mm;
    c.truth = sense::place_on_table(geom::make_reference_surface(surface.reference, options));
    c.plan = sense::centred_grid_plan(c.truth, s.spacing);
    out.push_back(std::move(c));
  }
  if (out.empty()) throw InputError("--surfaces", "no surface selected");
  return out;
}

std::vector<double> parse_fractions(const std::string& list) {
  std::vector<double> out;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    char* end = nullptr;
    const double f = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(f > 0.0 && f <= 1.0)) {
      throw InputError("--fractions", "'" + item + "' is not a fraction in (0, 1]");
    }
    out.push_back(f);
  }
  if (out.empty()) throw InputError("--fractions", "no checkpoint");
  return out;
}

struct CurvePoint {
  int contacts = 0;
  double cm_mm = NAN;  // mean unsigned C/M against the truth
};

// The active order's last reconstruction of the first seed: its posterior std at the
// vertices and its evaluation (the error map beside the sigma map).
struct SigmaAndError {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<double> sigma;
  eval::EvaluationResult evaluation;
};

struct SeedResult {
  std::optional<SigmaAndError> maps;
  double grid_cm_mm = NAN;  // Hermite on the full grid
  std::array<std::vector<CurvePoint>, 3> curves;
  std::vector<double> plan_ms;     // active, per chosen touch
  std::vector<int> plan_contacts;  // contacts in the model at that touch
  double refit_s = 0.0;
  double refit_max_s = 0.0;
  double extract_s = 0.0;
};

double c2m_mean(const eval::EvaluationResult& e) {
  const eval::DistanceStats* s = e.find_stats(eval::Metric::C2M);
  return s ? s->mean : NAN;
}

SeedResult run_seed(const ActiveCase& c, std::uint64_t seed, const ActiveOptions& o,
                    bool with_maps) {
  ExperimentSettings s = o.settings;
  s.seed = seed;
  const std::uint64_t probe_seed = surface_seed(s, c.index);
  SeedResult out;
  log_stage(c.name + ", seed " + std::to_string(seed) + ": grid");
  const ProbedSurface grid = probe_mesh(c.truth, c.plan, c.module_offset_mm, s, probe_seed);
  const int total = static_cast<int>(c.plan.points.size());
  const SurfaceEvaluation hermite =
      reconstruct_and_evaluate(c.truth, grid.contacts.contacts, "hermite", s);
  if (hermite.evaluation) out.grid_cm_mm = c2m_mean(*hermite.evaluation);

  ProbingArea area;
  area.lo = area.hi = c.plan.points.front().xy;
  for (const sense::GridPoint& p : c.plan.points) {
    area.lo = area.lo.cwiseMin(p.xy);
    area.hi = area.hi.cwiseMax(p.xy);
  }
  double z = 0.0;
  for (const geom::Contact& k : grid.contacts.contacts) z += k.position.z();
  z /= std::max<std::size_t>(1, grid.contacts.contacts.size());
  geom::GpisReconstructionOptions gpis;
  gpis.step = o.gpis_step_mm;
  gpis.sigma = false;
  gpis.nurbs = false;
  gpis.footprint_points = {{area.lo.x(), area.lo.y(), z},
                           {area.hi.x(), area.lo.y(), z},
                           {area.lo.x(), area.hi.y(), z},
                           {area.hi.x(), area.hi.y(), z}};
  const auto evaluate_gpis = [&](const geom::GpImplicitSurface& surface, bool maps = false) {
    try {
      geom::GpisReconstructionOptions options = gpis;
      options.sigma = maps;
      geom::GpisReconstruction r = geom::reconstruct_gpis(surface, options);
      eval::EvaluationResult e =
          evaluate_aligned(eval::Geometry(c.truth), eval::Geometry(r.mesh), s);
      const double cm = c2m_mean(e);
      if (maps)
        out.maps = SigmaAndError{std::move(r.mesh.vertices), std::move(r.sigma), std::move(e)};
      return cm;
    } catch (const InputError& e) {
      log_stage(c.name + ": GPIS failed: " + e.what());
      return static_cast<double>(NAN);
    }
  };
  const int seed_count = o.probing.seed_grid * o.probing.seed_grid;
  std::vector<int> checkpoints = {seed_count};
  for (double f : o.fractions) {
    checkpoints.push_back(
        std::clamp(static_cast<int>(std::ceil(f * total - 1e-9)), seed_count, total));
  }
  std::sort(checkpoints.begin(), checkpoints.end());
  checkpoints.erase(std::unique(checkpoints.begin(), checkpoints.end()), checkpoints.end());

  // Grid order: the first k approaches of the thesis grid as the arm visited them.
  std::optional<geom::GpHyperparameters> warm;
  for (int k : checkpoints) {
    std::vector<geom::Contact> first;
    for (int i = 0; i < k && i < static_cast<int>(grid.simulation.approaches.size()); ++i) {
      const sense::ApproachTruth& a = grid.simulation.approaches[static_cast<std::size_t>(i)];
      for (const geom::Contact& contact : grid.contacts.contacts) {
        if (contact.row == a.row && contact.col == a.col) first.push_back(contact);
      }
    }
    double cm = NAN;
    first = usable_contacts(first, o.probing.strict_flags);
    if (first.size() >= 3) {
      try {
        const geom::GpImplicitSurface surface = fit_gpis(first, warm, o.probing.fit_noise);
        warm = surface.gp().hyperparameters();
        cm = evaluate_gpis(surface);
      } catch (const InputError& e) {
        log_stage(c.name + ": GPIS failed: " + e.what());
      }
    }
    out.curves[0].push_back({k, cm});
  }
  // Random and active orders.
  for (int strategy = 1; strategy < 3; ++strategy) {
    log_stage(c.name + ", seed " + std::to_string(seed) + ": " + kStrategies[strategy]);
    ActiveProbingOptions probing = o.probing;
    probing.order = kStrategies[strategy];
    probing.order_seed = seed;
    probing.checkpoints = checkpoints;
    std::vector<CurvePoint>& curve = out.curves[strategy];
    const ActiveProbingRun run = run_active_probing(
        c.truth, area, c.module_offset_mm, total, simulation_options(s.noise, probe_seed), probing,
        [&](int approaches, const std::vector<geom::Contact>&,
            const geom::GpImplicitSurface& surface) {
          const bool maps = with_maps && strategy == 2 && approaches == total;
          curve.push_back({approaches, evaluate_gpis(surface, maps)});
        });
    if (strategy == 2) {
      for (std::size_t i = 0; i < run.plan_seconds.size(); ++i) {
        out.plan_ms.push_back(1000.0 * run.plan_seconds[i]);
        out.plan_contacts.push_back(seed_count + static_cast<int>(i));
      }
    }
    out.refit_s += run.refit_seconds;
    if (strategy == 2) out.refit_max_s = std::max(out.refit_max_s, run.refit_max_seconds);
    out.extract_s += run.extract_seconds;
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      sum += x;
      ++n;
    }
  }
  return n > 0 ? sum / n : NAN;
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double sum = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      sum += (x - m) * (x - m);
      ++n;
    }
  }
  return n > 1 ? std::sqrt(sum / (n - 1)) : 0.0;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

struct CaseSummary {
  std::string name;
  int grid_contacts = 0;
  double grid_cm_mm = NAN;
  std::array<std::vector<int>, 3> counts;
  std::array<std::vector<double>, 3> mean_cm;
  std::array<std::vector<double>, 3> std_cm;
  std::array<std::vector<std::vector<double>>, 3> per_seed;
  std::array<std::optional<int>, 3> to_match;
};

CaseSummary summarise(const ActiveCase& c, const std::vector<SeedResult>& seeds) {
  CaseSummary s;
  s.name = c.name;
  s.grid_contacts = static_cast<int>(c.plan.points.size());
  std::vector<double> grid_cm;
  for (const SeedResult& r : seeds) grid_cm.push_back(r.grid_cm_mm);
  s.grid_cm_mm = mean_of(grid_cm);
  for (int k = 0; k < 3; ++k) {
    // Checkpoints are the same for every seed (a strategy that ran out of reachable
    // candidates early has fewer: the shortest list counts).
    std::size_t points = seeds.front().curves[k].size();
    for (const SeedResult& r : seeds) points = std::min(points, r.curves[k].size());
    for (std::size_t i = 0; i < points; ++i) {
      std::vector<double> values;
      for (const SeedResult& r : seeds) values.push_back(r.curves[k][i].cm_mm);
      s.counts[k].push_back(seeds.front().curves[k][i].contacts);
      s.mean_cm[k].push_back(mean_of(values));
      s.std_cm[k].push_back(std_of(values));
      s.per_seed[k].push_back(values);
      if (!s.to_match[k] && s.mean_cm[k].back() <= s.grid_cm_mm) {
        s.to_match[k] = s.counts[k].back();
      }
    }
  }
  return s;
}

nlohmann::json to_match_json(const std::optional<int>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string cell(double mean, double std) {
  if (!std::isfinite(mean)) return "n/a";
  return format_number(mean) + " ± " + format_number(std);
}

std::string markdown(const std::vector<CaseSummary>& cases, const ActiveOptions& o,
                     const nlohmann::json& timing, const std::vector<std::uint64_t>& seeds) {
  std::ostringstream md;
  md << "# Active probing against the grid\n\n"
     << "Unsigned C/M (mm, mean over " << seeds.size() << " seed(s)) of GPIS reconstructions "
     << "against the truth, by the number of approaches, for three orders: grid (the thesis "
     << "grid as the arm visits it), random (a " << o.probing.seed_grid << " x "
     << o.probing.seed_grid << " seed, then random reachable candidates) and active (the seed, "
     << "then "
     << (o.probing.criterion == "integrated"
             ? "the largest expected reduction of the GPIS variance over the footprint by a "
               "touch's value and normal"
         : o.probing.criterion == "integrated-value"
             ? "the largest expected reduction of the GPIS variance over the footprint by a "
               "touch's value"
             : "the largest GPIS posterior variance")
     << "). Target: Hermite patches on the full grid. "
     << "\"to match\": the first checkpoint whose mean C/M is at most the target's (n/a: none "
     << "within the grid's count). Grid spacing " << o.settings.spacing << " mm, noise profile '"
     << o.settings.noise.profile << "'.\n\n"
     << "| surface | grid contacts | Hermite, full grid | GPIS, full grid | active to match | "
        "random to match | active at 60 % | random at 60 % |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const CaseSummary& c : cases) {
    const auto at = [&](int k, double fraction) {
      const int want = static_cast<int>(std::ceil(fraction * c.grid_contacts - 1e-9));
      for (std::size_t i = 0; i < c.counts[k].size(); ++i) {
        if (c.counts[k][i] == want) return cell(c.mean_cm[k][i], c.std_cm[k][i]);
      }
      return std::string("n/a");
    };
    const auto match = [](const std::optional<int>& v) {
      return v ? std::to_string(*v) : std::string("n/a");
    };
    md << "| " << c.name << " | " << c.grid_contacts << " | " << format_number(c.grid_cm_mm)
       << " | " << at(0, 1.0) << " | " << match(c.to_match[2]) << " | " << match(c.to_match[1])
       << " | " << at(2, 0.6) << " | " << at(1, 0.6) << " |\n";
  }
  for (const CaseSummary& c : cases) {
    md << "\n## " << c.name << ": C/M (mm) against approaches\n\n"
       << "| approaches | grid | random | active |\n| --- | --- | --- | --- |\n";
    std::vector<int> counts;
    for (int k = 0; k < 3; ++k) counts.insert(counts.end(), c.counts[k].begin(), c.counts[k].end());
    std::sort(counts.begin(), counts.end());
    counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
    for (int n : counts) {
      md << "| " << n;
      for (int k = 0; k < 3; ++k) {
        std::string value = "";
        for (std::size_t i = 0; i < c.counts[k].size(); ++i) {
          if (c.counts[k][i] == n) value = cell(c.mean_cm[k][i], c.std_cm[k][i]);
        }
        md << " | " << value;
      }
      md << " |\n";
    }
  }
  md << "\nPlanning time per active touch (GP update + choice): mean "
     << format_number(timing.value("plan_ms_mean", NAN)) << " ms, max "
     << format_number(timing.value("plan_ms_max", NAN)) << " ms";
  if (timing.contains("plan_ms_90_to_100_contacts")) {
    md << ", " << format_number(timing["plan_ms_90_to_100_contacts"].get<double>())
       << " ms with 90-100 contacts in the model";
  }
  md << "; hyperparameter refits (warm-started marginal likelihood, when the contacts grew by "
     << format_number(o.probing.refit_growth) << "x and at the checkpoints) "
     << format_number(timing.value("refit_s", NAN)) << " s in all, the longest of the active "
     << "order " << format_number(timing.value("refit_ms_max_active", NAN)) << " ms; run "
     << format_number(timing.value("run_s", NAN)) << " s.\n\n"
     << "active_SURFACE_sigma.png and active_SURFACE_error.png: the GPIS posterior std and "
        "the signed C2M error of the active order's last reconstruction (first seed), side "
        "by side in the report.\n";
  return md.str();
}

}  // namespace

ExperimentFiles run_active(const ActiveOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.seeds < 1) throw InputError("--seeds", "at least 1 seed");
  if (!(o.gpis_step_mm > 0.0)) throw InputError("--gpis-step", "must be > 0");
  const std::vector<ActiveCase> cases = select_cases(o.surfaces, o.settings);
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < o.seeds; ++k)
    seeds.push_back(o.settings.seed + static_cast<std::uint64_t>(k));
  std::vector<CaseSummary> summaries;
  std::vector<std::optional<SigmaAndError>> maps;
  std::vector<double> plan_ms, plan_ms_100;
  double refit_s = 0.0, refit_max_s = 0.0, extract_s = 0.0;
  for (const ActiveCase& c : cases) {
    std::vector<SeedResult> results;
    for (std::uint64_t seed : seeds) {
      results.push_back(run_seed(c, seed, o, seed == seeds.front()));
      const SeedResult& r = results.back();
      for (std::size_t i = 0; i < r.plan_ms.size(); ++i) {
        plan_ms.push_back(r.plan_ms[i]);
        if (r.plan_contacts[i] >= 90 && r.plan_contacts[i] <= 100)
          plan_ms_100.push_back(r.plan_ms[i]);
      }
      refit_s += r.refit_s;
      refit_max_s = std::max(refit_max_s, r.refit_max_s);
      extract_s += r.extract_s;
    }
    summaries.push_back(summarise(c, results));
    maps.push_back(std::move(results.front().maps));
  }
  nlohmann::json timing = {{"plan_ms_mean", number_or_null(mean_of(plan_ms))},
                           {"plan_ms_max", plan_ms.empty() ? nlohmann::json(nullptr)
                                                           : nlohmann::json(*std::max_element(
                                                                 plan_ms.begin(), plan_ms.end()))},
                           {"touches_planned", plan_ms.size()},
                           {"refit_s", refit_s},
                           {"refit_ms_max_active", 1000.0 * refit_max_s},
                           {"extract_s", extract_s}};
  if (!plan_ms_100.empty()) timing["plan_ms_90_to_100_contacts"] = mean_of(plan_ms_100);

  nlohmann::json surfaces = nlohmann::json::object();
  nlohmann::json curves = nlohmann::json::object();
  for (const CaseSummary& c : summaries) {
    surfaces[c.name] = {{"grid_contacts", c.grid_contacts},
                        {"grid_cm_mm", number_or_null(c.grid_cm_mm)},
                        {"active_contacts_to_match", to_match_json(c.to_match[2])},
                        {"random_contacts_to_match", to_match_json(c.to_match[1])}};
    for (int k = 0; k < 3; ++k) {
      nlohmann::json points = nlohmann::json::array();
      for (std::size_t i = 0; i < c.counts[k].size(); ++i) {
        nlohmann::json per_seed = nlohmann::json::array();
        for (double v : c.per_seed[k][i]) per_seed.push_back(number_or_null(v));
        points.push_back({{"contacts", c.counts[k][i]},
                          {"cm_mm", number_or_null(c.mean_cm[k][i])},
                          {"cm_std_mm", number_or_null(c.std_cm[k][i])},
                          {"per_seed_cm_mm", per_seed}});
      }
      curves[c.name][kStrategies[k]] = points;
    }
  }
  const double run_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing["run_s"] = run_s;
  nlohmann::json settings = settings_json(o.settings);
  settings["criterion"] = o.probing.criterion;
  settings["gpis_noise"] = o.probing.fit_noise ? "fit" : "given";
  settings["seed_grid"] = o.probing.seed_grid;
  settings["candidate_step_mm"] = o.probing.candidate_step_mm;
  settings["max_tilt_deg"] = o.probing.max_tilt_deg;
  settings["gpis_step_mm"] = o.gpis_step_mm;
  settings["fractions"] = o.fractions;
  settings["strict_flags"] = o.probing.strict_flags;
  const nlohmann::json json = {{"experiment", "active"}, {"surfaces", surfaces},
                               {"curves", curves},       {"seeds", seeds},
                               {"settings", settings},   {"timing", timing}};
  ExperimentOutputs outputs(o.settings.output);
  outputs.table("Active probing against the grid", "active.json", json, "active.md",
                markdown(summaries, o, timing, seeds));
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const CaseSummary& c = summaries[i];
    if (maps[i]) {
      const SigmaAndError& m = *maps[i];
      outputs.figure("active_" + c.name + "_sigma.png",
                     c.name + ": GPIS posterior std (mm) after " + std::to_string(c.grid_contacts) +
                         " active touches, seed " + std::to_string(seeds.front()),
                     [&m](const std::string& tmp) {
                       eval::HeatmapOptions heat;
                       heat.title = "GPIS posterior std (mm), top view";
                       heat.diverging = false;
                       eval::write_heatmap_png(tmp, m.vertices, m.sigma, {}, heat);
                     });
      outputs.figure("active_" + c.name + "_error.png",
                     c.name + ": its signed C2M error against the truth (beside the std)",
                     [&m](const std::string& tmp) { write_distance_heatmap(tmp, m.evaluation); });
    }
    std::vector<PlotSeries> series;
    for (int k = 0; k < 3; ++k) {
      PlotSeries p;
      p.label = std::string(kStrategies[k]) + " (GPIS)";
      for (std::size_t j = 0; j < c.counts[k].size(); ++j) {
        p.x.push_back(c.counts[k][j]);
        p.y.push_back(c.mean_cm[k][j]);
      }
      series.push_back(p);
    }
    const double first = o.probing.seed_grid * o.probing.seed_grid;
    series.push_back(
        {"Hermite, full grid", {first, double(c.grid_contacts)}, {c.grid_cm_mm, c.grid_cm_mm}});
    LinePlotOptions plot;
    plot.title = c.name + ": C/M against approaches";
    plot.x_label = "approaches";
    plot.y_label = "mean unsigned C/M (mm)";
    outputs.figure(
        "active_" + c.name + ".png",
        c.name + ": C/M against the number of approaches, grid, random and active",
        [&, series, plot](const std::string& tmp) { write_line_plot_png(tmp, series, plot); });
  }
  return outputs.commit();
}

Command add_active_experiment(CLI::App& parent) {
  auto o = std::make_shared<ActiveOptions>();
  o->settings.eval_samples = 5000;
  CLI::App* app = parent.add_subcommand(
      "active",
      "Active probing (from the GPIS posterior) against grid and random orders: C/M against "
      "the number of contacts on the thesis surfaces and the mug");
  add_experiment_options(*app, o->settings);
  app->add_option("--surfaces", o->surfaces, "which surfaces: 1..5 and mug, e.g. 1,mug")
      ->capture_default_str();
  app->add_option("--seeds", o->seeds, "number of seeds (--seed, --seed + 1, ...)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto fractions = std::make_shared<std::string>("0.4,0.5,0.6,0.8,1");
  app->add_option("--fractions", *fractions,
                  "checkpoints as fractions of the grid's contact count (the seed is one too)")
      ->capture_default_str();
  app->add_option("--criterion", o->probing.criterion,
                  std::string("the active order's choice: ") + kCriterionHelp)
      ->capture_default_str();
  app->add_option("--seed-grid", o->probing.seed_grid, "seed: N x N over the grid's footprint")
      ->check(CLI::Range(2, 10))
      ->capture_default_str();
  app->add_option("--candidate-step", o->probing.candidate_step_mm,
                  "candidate approach points: lattice step over the footprint (mm)")
      ->check(CLI::Range(1.0, 50.0))
      ->capture_default_str();
  app->add_option("--max-tilt", o->probing.max_tilt_deg,
                  "reachable: the tool within this many degrees of straight down")
      ->check(CLI::Range(0.0, 35.0))
      ->capture_default_str();
  app->add_option("--gpis-step", o->gpis_step_mm, "GPIS lattice step of the reconstructions (mm)")
      ->check(CLI::Range(0.25, 10.0))
      ->capture_default_str();
  auto noise = std::make_shared<std::string>(o->probing.fit_noise ? "fit" : "given");
  app->add_option("--gpis-noise", *noise,
                  "the GP's two noise levels: fitted by marginal likelihood or the defaults, "
                  "as given (doc/probing.md \"Active probing\")")
      ->check(CLI::IsMember({"given", "fit"}))
      ->capture_default_str();
  app->add_flag("--strict-flags", o->probing.strict_flags,
                "GPIS drops every flagged contact (default: arm-touched-first is ignored, "
                "doc/probing.md \"Active probing\")");
  app->add_flag("--quick", o->quick,
                "CI size: surface 1, 1 seed, checkpoints 0.6 and 1, 2000 evaluation samples");
  return {app, [o, fractions, noise] {
            o->fractions = parse_fractions(*fractions);
            o->probing.fit_noise = *noise == "fit";
            touch_criterion(o->probing.criterion);  // refused before any probing
            if (o->quick) {
              o->surfaces = "1";
              o->seeds = 1;
              o->fractions = {0.6, 1.0};
              o->settings.eval_samples = 2000;
            }
            return print_experiment_result(run_active(*o));
          }};
}

}  // namespace tactile::cli
