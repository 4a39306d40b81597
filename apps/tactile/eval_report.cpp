#include "eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "line_plot.hpp"
#include "report_util.hpp"
#include "tactile/eval/eval_shard.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/json_integer.hpp"

namespace tactile::cli {
namespace {

nlohmann::json chi2_json(const eval::ChiSquared& c) {
  return {{"value", c.value}, {"classes", c.classes}, {"degrees_of_freedom", c.degrees_of_freedom}};
}

eval::ChiSquared chi2_from_json(const nlohmann::json& j, const std::string& where) {
  eval::ChiSquared c;
  c.value = j.at("value").get<double>();
  c.classes = json_integer_at<int>(j, "classes", where);
  c.degrees_of_freedom = json_integer_at<int>(j, "degrees_of_freedom", where);
  return c;
}

nlohmann::json fits_json(const eval::DistributionFits& f) {
  return {
      {"count", f.count},
      {"gaussian",
       {{"mean", f.gaussian.mean}, {"std", f.gaussian.std}, {"chi2", chi2_json(f.gaussian.chi2)}}},
      {"weibull",
       {{"shape", f.weibull.shape},
        {"scale", f.weibull.scale},
        {"shift", f.weibull.shift},
        {"chi2", chi2_json(f.weibull.chi2)}}}};
}

eval::DistributionFits fits_from_json(const nlohmann::json& j, const std::string& where) {
  eval::DistributionFits f;
  f.count = json_integer_at<std::size_t>(j, "count", where);
  const nlohmann::json& g = j.at("gaussian");
  f.gaussian.mean = g.at("mean").get<double>();
  f.gaussian.std = g.at("std").get<double>();
  f.gaussian.chi2 = chi2_from_json(g.at("chi2"), where);
  const nlohmann::json& w = j.at("weibull");
  f.weibull.shape = w.at("shape").is_null() ? std::numeric_limits<double>::infinity()
                                            : w.at("shape").get<double>();
  f.weibull.scale = w.at("scale").get<double>();
  f.weibull.shift = w.at("shift").get<double>();
  f.weibull.chi2 = chi2_from_json(w.at("chi2"), where);
  return f;
}

// The table's view of one pair of a shard output: count, mean and std of each metric.
eval::ThesisTableRow thesis_row_from_json(const nlohmann::json& pair, const std::string& where) {
  eval::ThesisTableRow row;
  row.name = pair.at("name").get<std::string>();
  const nlohmann::json& metrics = pair.at("metrics");
  const auto take = [&metrics, &where](const char* metric, eval::DistanceStats& into) {
    if (!metrics.contains(metric)) return;
    const nlohmann::json& m = metrics[metric];
    into.count = json_integer_at<std::size_t>(m, "count", where);
    into.mean = m.at("mean").get<double>();
    into.std = m.at("std").get<double>();
  };
  take("c2m", row.c2m);
  take("c2m_signed", row.c2m_signed);
  take("c2c", row.c2c);
  take("c2c_x", row.c2c_x);
  take("c2c_y", row.c2c_y);
  take("c2c_z", row.c2c_z);
  return row;
}

}  // namespace

nlohmann::json evaluation_json(const eval::EvaluationResult& r, const std::string& reference,
                               const std::string& compared) {
  nlohmann::json matrix = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    matrix.push_back({r.alignment.matrix(i, 0), r.alignment.matrix(i, 1), r.alignment.matrix(i, 2),
                      r.alignment.matrix(i, 3)});
  }
  nlohmann::json j;
  j["inputs"] = {{"reference", reference},
                 {"compared", compared},
                 {"reference_is_mesh", r.reference_is_mesh},
                 {"compared_points", r.compared_count},
                 {"reference_points", r.reference_points}};
  j["alignment"] = {{"method", r.alignment.method},
                    {"rms_mm", r.alignment.rms_mm},
                    {"matrix", matrix},
                    {"scale", r.alignment.scale},
                    {"iterations", r.alignment.iterations},
                    {"converged", r.alignment.converged},
                    {"overlap", r.alignment.overlap},
                    {"residuals_mm", r.alignment.residuals_mm},
                    {"tied_hypotheses", r.alignment.tied_hypotheses}};
  if (r.alignment.tied_hypotheses > 0) j["alignment"]["tie_offset_mm"] = r.alignment.tie_offset_mm;
  if (!r.alignment.fallback.empty()) j["alignment"]["fallback"] = r.alignment.fallback;
  j["metrics"] = nlohmann::json::object();
  for (const auto& [metric, stats] : r.statistics) {
    j["metrics"][eval::to_string(metric)] = stats_json(stats);
  }
  if (!r.fits.empty()) {
    j["fits"] = nlohmann::json::object();
    for (const auto& [name, fits] : r.fits) j["fits"][name] = fits_json(fits);
  }
  if (r.hausdorff) {
    j["metrics"]["hausdorff"] = {{"ref_to_cmp", r.hausdorff->ref_to_cmp},
                                 {"cmp_to_ref", r.hausdorff->cmp_to_ref},
                                 {"symmetric", r.hausdorff->symmetric},
                                 {"mean_cmp_to_ref", r.hausdorff->mean_cmp_to_ref},
                                 {"rms_cmp_to_ref", r.hausdorff->rms_cmp_to_ref}};
  }
  if (r.octree) {
    j["thesis_octree"] = {{"c2c", r.octree->c2c},
                          {"c2m_unsigned", r.octree->c2m_unsigned},
                          {"c2m_signed", r.octree->c2m_signed},
                          {"level", r.octree->level},
                          {"cells", r.octree->cells},
                          {"note",
                           "thesis Eqs 4.20-4.22 (per-cell Hausdorff, averaged); not "
                           "CloudCompare's statistics, see doc/metrics.md"}};
  }
  j["warnings"] = r.warnings;
  j["timings_s"] = nlohmann::json::object();
  for (const auto& [step, seconds] : r.timings) j["timings_s"][step] = seconds;
  return j;
}

eval::ThesisTableRow thesis_row(const std::string& name, const eval::EvaluationResult& r) {
  eval::ThesisTableRow row;
  row.name = name;
  const auto take = [&r](eval::Metric metric, eval::DistanceStats& into) {
    if (const eval::DistanceStats* s = r.find_stats(metric)) into = *s;
  };
  take(eval::Metric::C2M, row.c2m);
  take(eval::Metric::C2MSigned, row.c2m_signed);
  take(eval::Metric::C2C, row.c2c);
  take(eval::Metric::C2CX, row.c2c_x);
  take(eval::Metric::C2CY, row.c2c_y);
  take(eval::Metric::C2CZ, row.c2c_z);
  return row;
}

eval::ThesisTableLayout table_layout(const std::string& name) {
  return eval::parse_thesis_table_layout(name, "layout");
}

std::vector<eval::FitTableRow> fit_rows(const std::string& name, const eval::EvaluationResult& r) {
  std::vector<eval::FitTableRow> rows;
  for (const auto& [metric, fits] : r.fits) rows.push_back({name, metric, fits});
  return rows;
}

std::string batch_table(const std::vector<eval::ThesisTableRow>& rows,
                        const std::vector<eval::FitTableRow>& fits, const std::string& layout,
                        const std::string& first_column) {
  std::string table = eval::thesis_table_markdown(rows, table_layout(layout), first_column);
  if (!fits.empty()) table += "\n" + eval::fit_table_markdown(fits, first_column);
  return table;
}

void write_fit_histogram(const std::string& path, const eval::EvaluationResult& r) {
  const char* metric = r.find_fits("c2m_signed") ? "c2m_signed"
                       : r.find_fits("c2m")      ? "c2m"
                                                 : "c2c";
  const eval::DistributionFits* fits = r.find_fits(metric);
  const eval::DistanceStats* stats = r.find_stats(metric);
  if (!fits || !stats) throw InputError(path, "a histogram needs the c2m or c2c metric");
  const eval::Histogram& h = stats->histogram;
  const double width = (h.max - h.min) / static_cast<double>(h.counts.size());
  PlotSeries bars{"histogram (density)", {}, {}}, gauss{"Gaussian fit", {}, {}},
      weibull{"Weibull fit", {}, {}};
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    const double x = h.min + (static_cast<double>(b) + 0.5) * width;
    bars.x.push_back(x);
    bars.y.push_back(width > 0 ? static_cast<double>(h.counts[b]) /
                                     (static_cast<double>(stats->count) * width)
                               : 0.0);
  }
  const int samples = 200;
  for (int i = 0; i <= samples; ++i) {
    const double x = h.min + (h.max - h.min) * i / samples;
    gauss.x.push_back(x);
    gauss.y.push_back(fits->gaussian.pdf(x));
    const double w = fits->weibull.pdf(x);
    weibull.x.push_back(x);
    weibull.y.push_back(std::isfinite(w) ? w : std::numeric_limits<double>::quiet_NaN());
  }
  LinePlotOptions options;
  options.title = std::string(metric) + " distribution with fitted curves";
  options.x_label = std::string(metric) + " (mm)";
  options.y_label = "density (1/mm)";
  write_line_plot_png(path, {bars, gauss, weibull}, options);
}

MergedShards merge_shard_outputs(const std::vector<std::string>& parts) {
  std::vector<eval::Shard> shards;
  std::vector<std::size_t> indices;
  std::vector<std::pair<std::size_t, nlohmann::json>> pairs;
  std::size_t total = 0;
  std::string layout, first_column;
  bool fit = false;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    std::ifstream in(part);
    if (!in) throw InputError(part, "cannot open shard output");
    nlohmann::json j;
    try {
      in >> j;
      shards.push_back(shard_from_json(j.at("shard"), part));
      const std::size_t n = json_integer_at<std::size_t>(j, "manifest_pairs", part);
      const std::string l = j.at("layout").get<std::string>();
      const std::string f = j.at("first_column").get<std::string>();
      const bool with_fit = j.at("fit").get<bool>();
      if (k == 0) {
        total = n;
        layout = l;
        first_column = f;
        fit = with_fit;
      } else if (n != total || l != layout || f != first_column || with_fit != fit) {
        throw InputError(part, "from another manifest or other options than " + parts[0]);
      }
      for (const nlohmann::json& p : j.at("pairs")) {
        indices.push_back(json_integer_at<std::size_t>(p, "index", part));
        pairs.emplace_back(indices.back(), p);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(part, std::string("not a shard output of tactile eval: ") + e.what());
    }
  }
  eval::check_shard_set(shards, indices, total, parts.front());
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  MergedShards merged;
  merged.json = nlohmann::json{{"pairs", nlohmann::json::array()}};
  std::vector<eval::ThesisTableRow> rows;
  std::vector<eval::FitTableRow> fit_table;
  for (auto& [index, p] : pairs) {
    try {
      const std::string where = parts.front() + " (pair " + std::to_string(index) + ")";
      rows.push_back(thesis_row_from_json(p, where));
      if (p.contains("fits")) {
        // JSON objects come back sorted by key: take the metrics in evaluate()'s order.
        for (const char* metric :
             {"c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_xy", "c2c_z"}) {
          if (p["fits"].contains(metric)) {
            fit_table.push_back(
                {rows.back().name, metric, fits_from_json(p["fits"][metric], where)});
          }
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(parts.front(), "pair " + std::to_string(index) + ": " + e.what());
    }
    merged.json["pairs"].push_back(std::move(p));
  }
  merged.table = batch_table(rows, fit_table, layout, first_column);
  return merged;
}

void write_distance_heatmap(const std::string& path, const eval::EvaluationResult& r) {
  eval::HeatmapOptions options;
  if (!r.field.c2m_signed.empty()) {
    options.title = "signed C2M distance (mm), top view";
    eval::write_heatmap_png(path, r.compared_points, r.field.c2m_signed, r.field.c2m_valid,
                            options);
  } else if (!r.field.c2m.empty()) {
    options.title = "unsigned C2M distance (mm), top view";
    eval::write_heatmap_png(path, r.compared_points, r.field.c2m, r.field.c2m_valid, options);
  } else if (!r.field.c2c_delta.empty()) {
    options.title = "C2C z component (mm), top view";
    eval::write_heatmap_png(path, r.compared_points, eval::c2c_component(r.field, 2),
                            r.field.c2c_valid, options);
  } else {
    throw InputError(path, "a heat map needs the c2m or c2c metric");
  }
}

void print_evaluation(const eval::EvaluationResult& r) {
  std::printf("alignment: %s, rms %.4f mm\n", r.alignment.method.c_str(), r.alignment.rms_mm);
  if (!r.alignment.fallback.empty()) {
    std::printf("  placement rejected: %s\n", r.alignment.fallback.c_str());
  }
  if (r.alignment.tied_hypotheses > 0) {
    std::printf(
        "  ambiguous: %d other hypothesis(es) fit within 5 %% at a pose %.3g mm away (a periodic "
        "or symmetric shape; give a start: --align placement or pairs:FILE)\n",
        r.alignment.tied_hypotheses, r.alignment.tie_offset_mm);
  }
  std::printf("%-11s %9s %9s %9s %9s %9s %9s\n", "metric (mm)", "mean", "std", "rms", "max", "p95",
              "count");
  for (const auto& [metric, s] : r.statistics) {
    std::printf("%-11s %9.4f %9.4f %9.4f %9.4f %9.4f %9zu\n", eval::to_string(metric), s.mean,
                s.std, s.rms, s.max, s.p95, s.count);
    if (s.invalid > 0) std::printf("%-11s %zu points beyond --max-distance\n", "", s.invalid);
  }
  for (const auto& [name, f] : r.fits) {
    std::printf(
        "fit %-7s Gaussian mu %.4f sigma %.4f chi2 %.2f (%d dof); Weibull k %.4f "
        "lambda %.4f shift %.4f chi2 %.2f (%d dof)\n",
        name.c_str(), f.gaussian.mean, f.gaussian.std, f.gaussian.chi2.value,
        f.gaussian.chi2.degrees_of_freedom, f.weibull.shape, f.weibull.scale, f.weibull.shift,
        f.weibull.chi2.value, f.weibull.chi2.degrees_of_freedom);
  }
  if (r.hausdorff) {
    std::printf("hausdorff: ref->cmp %.4f, cmp->ref %.4f, symmetric %.4f mm\n",
                r.hausdorff->ref_to_cmp, r.hausdorff->cmp_to_ref, r.hausdorff->symmetric);
  }
  if (r.octree) {
    std::printf(
        "thesis octree (Eqs 4.20-4.22, level %d, %zu cells): C/C %.4f, uC/M %.4f, sC/M %.4f mm\n",
        r.octree->level, r.octree->cells, r.octree->c2c, r.octree->c2m_unsigned,
        r.octree->c2m_signed);
  }
}

}  // namespace tactile::cli
