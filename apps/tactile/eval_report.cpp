#include "eval_report.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report_util.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli {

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
                 {"compared_points", r.compared_points.size()},
                 {"reference_points", r.reference_points}};
  j["alignment"] = {{"method", r.alignment.method},
                    {"rms_mm", r.alignment.rms_mm},
                    {"matrix", matrix},
                    {"scale", r.alignment.scale},
                    {"iterations", r.alignment.iterations},
                    {"converged", r.alignment.converged},
                    {"overlap", r.alignment.overlap},
                    {"residuals_mm", r.alignment.residuals_mm}};
  j["metrics"] = nlohmann::json::object();
  for (const auto& [metric, stats] : r.statistics) {
    j["metrics"][eval::to_string(metric)] = stats_json(stats);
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

void write_distance_heatmap(const std::string& path, const eval::EvaluationResult& r) {
  eval::HeatmapOptions options;
  if (!r.field.c2m_signed.empty()) {
    options.title = "signed C2M distance (mm), top view";
    eval::write_heatmap_png(path, r.compared_points, r.field.c2m_signed, r.field.c2m_valid,
                            options);
  } else if (!r.field.c2c_delta.empty()) {
    options.title = "C2C z component (mm), top view";
    eval::write_heatmap_png(path, r.compared_points, eval::c2c_component(r.field, 2),
                            r.field.c2c_valid, options);
  } else {
    throw InputError(path, "a heat map needs the c2m or c2c metric");
  }
}

void write_text(const std::string& path, const std::string& text) {
  geom::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

void print_evaluation(const eval::EvaluationResult& r) {
  std::printf("alignment: %s, rms %.4f mm\n", r.alignment.method.c_str(), r.alignment.rms_mm);
  std::printf("%-11s %9s %9s %9s %9s %9s %9s\n", "metric (mm)", "mean", "std", "rms", "max", "p95",
              "count");
  for (const auto& [metric, s] : r.statistics) {
    std::printf("%-11s %9.4f %9.4f %9.4f %9.4f %9.4f %9zu\n", eval::to_string(metric), s.mean,
                s.std, s.rms, s.max, s.p95, s.count);
    if (s.invalid > 0) std::printf("%-11s %zu points beyond --max-distance\n", "", s.invalid);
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

nlohmann::json read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open manifest");
  nlohmann::json manifest;
  try {
    in >> manifest;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!manifest.is_object() || !manifest.contains("pairs") || !manifest["pairs"].is_array() ||
      manifest["pairs"].empty()) {
    throw InputError(path, "expected {\"pairs\": [{\"reference\": ..., \"compared\": ...}, ...]}");
  }
  for (const char* key : {"layout", "first_column"}) {
    if (manifest.contains(key) && !manifest[key].is_string()) {
      throw InputError(path, std::string("\"") + key + "\" must be a string");
    }
  }
  for (std::size_t i = 0; i < manifest["pairs"].size(); ++i) {
    const auto& p = manifest["pairs"][i];
    for (const char* key : {"reference", "compared"}) {
      if (!p.is_object() || !p.contains(key) || !p[key].is_string()) {
        throw InputError(path, "pair " + std::to_string(i + 1) + " needs a string \"" + key + "\"");
      }
    }
    if (p.contains("name") && !p["name"].is_string()) {
      throw InputError(path, "pair " + std::to_string(i + 1) + ": \"name\" must be a string");
    }
  }
  return manifest;
}

std::string resolve(const std::string& manifest_path, const nlohmann::json& path) {
  const std::filesystem::path p(path.get<std::string>());
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(manifest_path).parent_path() / p).string();
}

}  // namespace tactile::cli
