// tactile eval: compared cloud/mesh vs reference mesh/cloud -> alignment, C2M, C2C,
// Hausdorff, thesis octree metrics; JSON, PLY with scalar fields, heat map, thesis table.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "commands.hpp"
#include "eval_report.hpp"
#include "progress_bar.hpp"
#include "report_util.hpp"
#include "tactile/eval/chunked_evaluation.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/eval_shard.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/eval/sigma_mask.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_extension.hpp"

namespace tactile::cli {
namespace {

struct EvalOptions {
  std::string reference;
  std::string compared;
  std::string manifest;
  std::string name;
  double scale = 1.0;
  double reference_scale = 1.0;
  std::size_t sample = 0;
  double density = 0.0;
  std::size_t reference_sample = 0;
  std::uint64_t seed = 1;
  std::string align = "none";
  double placement_sigma_mm = 3.0;
  double placement_sigma_deg = 2.0;
  std::string icp_kind = "plane";
  int icp_iterations = 50;
  double icp_rms_decrease = 1e-6;
  double icp_overlap = 1.0;
  std::size_t icp_sampling_limit = 0;
  bool icp_scale = false;
  std::string icp_loss = "l2";
  double icp_loss_scale = 1.0;
  std::string locks;
  std::string metrics;  // empty: kDefaultMetrics, or kChunkedMetrics with --chunk
  std::string sign = "robust";
  double max_distance = std::numeric_limits<double>::infinity();
  std::string max_distance_mode = "apart";
  bool unsigned_only = false;
  std::string split = "xyz";
  bool compared_vertices = false;
  std::optional<double> max_sigma;  // unset: no mask
  std::string sigma_field = "sigma";
  std::string c2c_model = "none";
  std::size_t c2c_neighbours = 6;
  double c2c_radius = 0.0;
  bool fit = false;
  std::string histogram;
  std::string shard;
  int threads = 0;
  std::optional<std::size_t> chunk;  // unset: the whole compared cloud at once
  std::string json;
  std::string ply;
  std::string png;
  std::string table;
  std::string layout = "full";
  bool quiet = false;
};

constexpr const char* kDefaultMetrics = "c2c,c2m,hausdorff,octree";
// Hausdorff and the octree metrics need the whole compared cloud at once.
constexpr const char* kChunkedMetrics = "c2c,c2m";

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

eval::EvaluationOptions evaluation_options(const EvalOptions& o) {
  eval::EvaluationOptions e;
  if (o.sample > 0 && o.density > 0)
    throw InputError("--sample", "give --sample or --density, not both");
  if (o.density > 0) {
    e.compared_sampling.count = 0;
    e.compared_sampling.density = o.density;
  } else if (o.sample > 0) {
    e.compared_sampling.count = o.sample;
  }
  if (o.reference_sample > 0) e.reference_sampling.count = o.reference_sample;
  e.compared_sampling.seed = o.seed;
  e.reference_sampling.seed = o.seed + 1;

  if (o.align.rfind("pairs:", 0) == 0 && o.align.size() > 6) {
    e.align = eval::AlignMethod::Pairs;
    e.pairs_file = o.align.substr(6);
    e.pairs_with_scale = o.icp_scale;
  } else if (o.align == "pairs") {
    throw InputError("--align", "pairs needs a file: pairs:FILE");
  } else {
    e.align = eval::parse_align_method(o.align);  // none, icp, auto, best, placement
  }
  e.placement.sigma_mm = o.placement_sigma_mm;
  e.placement.sigma_deg = o.placement_sigma_deg;
  e.placement.seed = o.seed;
  e.icp.kind = eval::parse_icp_kind(o.icp_kind);
  e.icp.max_iterations = o.icp_iterations;
  e.icp.rms_decrease = o.icp_rms_decrease;
  e.icp.final_overlap = o.icp_overlap;
  e.icp.sampling_limit = o.icp_sampling_limit;
  e.icp.adjust_scale = o.icp_scale;
  e.icp.loss = eval::parse_icp_loss(o.icp_loss);
  e.icp.loss_scale_mm = o.icp_loss_scale;
  e.icp.threads = o.threads;
  e.icp.seed = o.seed;
  for (const std::string& lock : split_list(o.locks)) {
    bool* flag = lock == "rx"   ? &e.icp.lock_rx
                 : lock == "ry" ? &e.icp.lock_ry
                 : lock == "rz" ? &e.icp.lock_rz
                 : lock == "tx" ? &e.icp.lock_tx
                 : lock == "ty" ? &e.icp.lock_ty
                 : lock == "tz" ? &e.icp.lock_tz
                                : nullptr;
    if (!flag) throw InputError("--lock", "'" + lock + "' is not one of rx, ry, rz, tx, ty, tz");
    *flag = true;
  }
  e.coarse.threads = o.threads;
  e.coarse.seed = o.seed;

  e.c2c = e.c2m = e.hausdorff = e.thesis_octree = false;
  const std::string metrics = !o.metrics.empty() ? o.metrics
                              : o.chunk          ? kChunkedMetrics
                                                 : kDefaultMetrics;
  for (const std::string& m : split_list(metrics)) {
    if (m == "c2c") {
      e.c2c = true;
    } else if (m == "c2m") {
      e.c2m = true;
    } else if (m == "hausdorff") {
      e.hausdorff = true;
    } else if (m == "octree") {
      e.thesis_octree = true;
    } else {
      throw InputError("--metrics", "'" + m + "' is not one of c2c, c2m, hausdorff, octree");
    }
  }
  e.sign = eval::parse_sign_rule(o.sign);
  e.max_distance = o.max_distance;
  e.max_distance_mode =
      o.max_distance_mode == "clamp" ? eval::MaxDistanceMode::Clamp : eval::MaxDistanceMode::Apart;
  e.c2m_unsigned_only = o.unsigned_only;
  e.c2c_split = o.split == "xy_z" ? eval::C2CSplit::XY_Z : eval::C2CSplit::XYZ;
  e.compared_vertices = o.compared_vertices;
  e.c2c_model.model = eval::parse_local_model(o.c2c_model);
  e.c2c_model.neighbours = o.c2c_neighbours;
  e.c2c_model.radius = o.c2c_radius;
  e.fit_distributions = o.fit;
  e.threads = o.threads;
  return e;
}

// Steps on stderr so that long runs show where they are.
eval::ProgressCallback progress_printer(bool quiet) {
  if (quiet) return {};
  return [](const std::string& step, double seconds) {
    std::fprintf(stderr, "  %-14s done at %7.2f s\n", step.c_str(), seconds);
  };
}

struct PairResult {
  std::string name;
  std::string reference;
  std::string compared;
  eval::EvaluationResult result;
  nlohmann::json sigma_mask;  // null without --max-sigma
};

// --max-sigma: the compared geometry reduced to where its sigma field is within the bound.
// A mesh's per-vertex fields are read from its file's vertex element (read_geometry keeps
// the mesh only); sigma is a length, so it is scaled with the coordinates (--scale).
eval::Geometry mask_compared(const eval::Geometry& compared, const std::string& path,
                             const EvalOptions& o, nlohmann::json* report_json) {
  if (compared.mesh && geom::lowercase_extension(path) != ".ply") {
    throw InputError(path, "no per-vertex field '" + o.sigma_field +
                               "' for --max-sigma (of the mesh formats, only PLY has such fields)");
  }
  const geom::PointCloud fields = compared.mesh ? eval::read_cloud(path) : geom::PointCloud{};
  const geom::PointCloud& source = compared.mesh ? fields : compared.cloud;
  const auto field = source.scalars.find(o.sigma_field);
  if (field == source.scalars.end()) {
    std::string names;
    for (const auto& entry : source.scalars) names += (names.empty() ? "" : ", ") + entry.first;
    throw InputError(path, "no per-vertex field '" + o.sigma_field + "' for --max-sigma (fields: " +
                               (names.empty() ? std::string("none") : names) + ")");
  }
  std::vector<double> sigma = field->second;
  for (double& v : sigma) v *= o.scale;
  eval::SigmaMaskReport report;
  eval::Geometry kept = eval::mask_by_sigma(compared, sigma, *o.max_sigma, path, &report);
  *report_json = {{"field", o.sigma_field},
                  {"max_sigma_mm", *o.max_sigma},
                  {"unit", compared.mesh ? "triangles" : "points"},
                  {"kept", report.kept},
                  {"total", report.total}};
  if (compared.mesh) {
    (*report_json)["kept_area_mm2"] = report.kept_area;
    (*report_json)["total_area_mm2"] = report.total_area;
  }
  if (!o.quiet) {
    char area[48] = "";
    if (compared.mesh)
      std::snprintf(area, sizeof area, ", %.1f %% of the area",
                    100.0 * report.kept_area / report.total_area);
    std::fprintf(stderr, "  sigma mask: %zu of %zu %s kept (sigma <= %g mm%s)\n", report.kept,
                 report.total, compared.mesh ? "triangles" : "points", *o.max_sigma, area);
  }
  return kept;
}

// What both ways of evaluating a pair share: the reference as read, the progress bar on
// the kernels (none with --quiet), the warnings on stderr.
eval::Geometry read_reference(const std::string& path, const EvalOptions& o) {
  eval::CloudReadOptions read;
  read.scale = o.reference_scale;
  return eval::read_geometry(path, read);
}

void show_progress(eval::EvaluationOptions& options, ProgressBar& bar, bool quiet) {
  if (quiet) return;
  options.kernel_progress = [&bar](const std::string& step, std::size_t done, std::size_t total) {
    bar.update(step, done, total);
  };
}

void print_warnings(const eval::EvaluationResult& result) {
  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "tactile: warning: %s\n", w.c_str());
}

// --chunk: the compared cloud streamed from its file; the distances PLY (when chunk_ply is
// not empty) is written on the way.
PairResult evaluate_pair_in_chunks(const std::string& name, const std::string& reference_path,
                                   const std::string& compared_path, const EvalOptions& o,
                                   const std::string& chunk_ply) {
  if (o.max_sigma) throw InputError("--max-sigma", "not with --chunk (it masks a cloud in memory)");
  eval::EvaluationOptions options = evaluation_options(o);
  eval::check_chunked_options(options, *o.chunk);  // before any file is read
  if (geom::lowercase_extension(compared_path) != ".ply")
    throw InputError(compared_path, "--chunk reads binary PLY clouds only");
  if (!o.quiet)
    std::fprintf(stderr, "%s: %s vs %s, %zu points a chunk\n", name.c_str(), compared_path.c_str(),
                 reference_path.c_str(), *o.chunk);
  ProgressBar bar;
  show_progress(options, bar, o.quiet);
  const eval::ChunkedInput input{compared_path, o.scale, *o.chunk, chunk_ply};
  PairResult pair{name, reference_path, compared_path,
                  eval::evaluate_in_chunks(read_reference(reference_path, o), input, options,
                                           progress_printer(o.quiet)),
                  nlohmann::json()};
  print_warnings(pair.result);
  return pair;
}

PairResult evaluate_pair(const std::string& name, const std::string& reference_path,
                         const std::string& compared_path, const EvalOptions& o,
                         const std::string& chunk_ply = "") {
  if (o.chunk) return evaluate_pair_in_chunks(name, reference_path, compared_path, o, chunk_ply);
  if (o.max_sigma && !(std::isfinite(*o.max_sigma) && *o.max_sigma >= 0))
    throw InputError("--max-sigma", "must be a finite number >= 0 (mm)");
  eval::CloudReadOptions compared_read;
  compared_read.scale = o.scale;
  if (!o.quiet)
    std::fprintf(stderr, "%s: %s vs %s\n", name.c_str(), compared_path.c_str(),
                 reference_path.c_str());
  eval::Geometry reference = read_reference(reference_path, o);
  eval::Geometry compared = eval::read_geometry(compared_path, compared_read);
  nlohmann::json sigma_mask;
  if (o.max_sigma) compared = mask_compared(compared, compared_path, o, &sigma_mask);
  eval::EvaluationOptions options = evaluation_options(o);
  ProgressBar bar;
  show_progress(options, bar, o.quiet);
  // Both moved in: the evaluation keeps the compared points without a copy (10M points:
  // 240 MB) and frees a reference mesh once it is indexed (2M triangles: 72 MB).
  PairResult pair{
      name, reference_path, compared_path,
      eval::evaluate(std::move(reference), std::move(compared), options, progress_printer(o.quiet)),
      sigma_mask};
  print_warnings(pair.result);
  return pair;
}

int run_single(const EvalOptions& o) {
  if (o.reference.empty() || o.compared.empty()) {
    throw InputError("eval", "give --reference and --compared, or --manifest");
  }
  if (o.chunk && !o.png.empty())
    throw InputError("--png", "not with --chunk (the map needs every point in memory)");
  const std::string name = o.name.empty() ? o.compared : o.name;
  geom::StagedOutputs outputs;
  std::optional<PairResult> evaluated;
  if (o.chunk && !o.ply.empty()) {  // the PLY is written while the chunks go by
    outputs.stage(o.ply, [&](const std::string& tmp) {
      evaluated = evaluate_pair(name, o.reference, o.compared, o, tmp);
    });
  } else {
    evaluated = evaluate_pair(name, o.reference, o.compared, o);
  }
  const PairResult& pair = *evaluated;
  nlohmann::json json = evaluation_json(pair.result, pair.reference, pair.compared);
  if (!pair.sigma_mask.is_null()) json["sigma_mask"] = pair.sigma_mask;

  if (!o.json.empty())
    outputs.stage(o.json, [&](const std::string& tmp) { write_json(tmp, json); });
  if (!o.ply.empty() && !o.chunk) {
    outputs.stage(o.ply,
                  [&](const std::string& tmp) { eval::write_distances_ply(tmp, pair.result); });
  }
  if (!o.png.empty()) {
    outputs.stage(o.png, [&](const std::string& tmp) { write_distance_heatmap(tmp, pair.result); });
  }
  if (!o.table.empty()) {
    const std::string table = batch_table({thesis_row(name, pair.result)},
                                          fit_rows(name, pair.result), o.layout, "Surfaces");
    outputs.stage(o.table, [&](const std::string& tmp) { write_text(tmp, table); });
  }
  if (!o.histogram.empty()) {
    outputs.stage(o.histogram,
                  [&](const std::string& tmp) { write_fit_histogram(tmp, pair.result); });
  }
  outputs.commit();
  print_evaluation(pair.result);
  return 0;
}

int run_manifest(const EvalOptions& o) {
  if (!o.histogram.empty()) throw InputError("--histogram", "for one pair only, not --manifest");
  const nlohmann::json manifest = read_manifest(o.manifest);
  const auto& pairs = manifest["pairs"];
  const eval::Shard shard = o.shard.empty() ? eval::Shard{} : eval::parse_shard(o.shard);
  const std::vector<std::size_t> selected = eval::shard_pairs(pairs.size(), shard);
  std::vector<eval::ThesisTableRow> rows;
  std::vector<eval::FitTableRow> fits;
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t n = 0; n < selected.size(); ++n) {
    const std::size_t i = selected[n];
    const auto& p = pairs[i];
    if (!o.quiet) std::fprintf(stderr, "[%zu/%zu] ", n + 1, selected.size());
    const std::string name = p.value("name", p["compared"].get<std::string>());
    const PairResult pair = evaluate_pair(name, resolve(o.manifest, p["reference"]),
                                          resolve(o.manifest, p["compared"]), o);
    rows.push_back(thesis_row(name, pair.result));
    for (eval::FitTableRow& f : fit_rows(name, pair.result)) fits.push_back(std::move(f));
    nlohmann::json j = evaluation_json(pair.result, pair.reference, pair.compared);
    j["name"] = name;
    j["index"] = i;
    if (!pair.sigma_mask.is_null()) j["sigma_mask"] = pair.sigma_mask;
    all.push_back(j);
  }
  const std::string layout = manifest.value("layout", o.layout);
  const std::string first_column = manifest.value("first_column", std::string("Surfaces"));
  const std::string table = batch_table(rows, fits, layout, first_column);
  nlohmann::json document{{"pairs", all}};
  if (!o.shard.empty()) {
    // What `tactile eval merge` needs to rebuild the serial outputs.
    document["shard"] = shard_json(shard);
    document["manifest_pairs"] = pairs.size();
    document["layout"] = layout;
    document["first_column"] = first_column;
    document["fit"] = o.fit;
  }
  geom::StagedOutputs outputs;
  if (!o.table.empty())
    outputs.stage(o.table, [&](const std::string& tmp) { write_text(tmp, table); });
  if (!o.json.empty()) {
    outputs.stage(o.json, [&](const std::string& tmp) { write_json(tmp, document); });
  }
  outputs.commit();
  std::fputs(table.c_str(), stdout);
  return 0;
}

struct MergeOptions {
  std::vector<std::string> parts;
  std::string json;
  std::string table;
};

int run_merge(const MergeOptions& o) {
  const MergedShards merged = merge_shard_outputs(o.parts);
  geom::StagedOutputs outputs;
  if (!o.table.empty())
    outputs.stage(o.table, [&](const std::string& tmp) { write_text(tmp, merged.table); });
  if (!o.json.empty()) {
    outputs.stage(o.json, [&](const std::string& tmp) { write_json(tmp, merged.json); });
  }
  outputs.commit();
  std::fputs(merged.table.c_str(), stdout);
  return 0;
}

}  // namespace

Command add_eval_command(CLI::App& parent) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* app = parent.add_subcommand(
      "eval", "Compare a cloud or mesh with a reference: alignment, C2M, C2C, Hausdorff, tables");
  app->add_option("--reference", o->reference,
                  "reference mesh (STL/PLY/OBJ) or cloud (PLY/PCD/XYZ)");
  app->add_option("--compared", o->compared, "compared cloud (PLY/PCD/XYZ) or mesh (sampled)");
  app->add_option("--manifest", o->manifest,
                  "JSON {\"pairs\": [{\"name\", \"reference\", \"compared\"}], \"layout\": "
                  "\"full\"|\"cloud\"}: evaluate every pair into one table");
  app->add_option("--name", o->name, "row name in the table (default: the compared file)");
  app->add_option("--scale", o->scale, "multiply the compared coordinates (1000: metres -> mm)")
      ->check(CLI::PositiveNumber);
  app->add_option("--reference-scale", o->reference_scale, "multiply the reference coordinates")
      ->check(CLI::PositiveNumber);
  app->add_option("--sample", o->sample, "points sampled on a compared mesh (default 100000)");
  app->add_option("--density", o->density, "or: points per mm^2 on a compared mesh")
      ->check(CLI::PositiveNumber);
  app->add_option("--reference-sample", o->reference_sample,
                  "points sampled on a reference mesh for C2C/alignment (default 200000)");
  app->add_option("--seed", o->seed, "seed of all sampling (reproducible)");
  app->add_option("--align", o->align,
                  "none | pairs:FILE | icp | auto (coarse + ICP) | best (auto or icp, the lower "
                  "ICP RMS) | placement (ICP from the data's frame known within "
                  "--placement-sigma-*, auto when that fails)");
  app->add_option("--placement-sigma-mm", o->placement_sigma_mm,
                  "placement: std of the position per axis (mm)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app->add_option("--placement-sigma-deg", o->placement_sigma_deg,
                  "placement: std of the orientation (degrees)")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  app->add_option("--icp-kind", o->icp_kind, "point | plane")
      ->check(CLI::IsMember(eval::icp_kind_names()));
  app->add_option("--icp-iterations", o->icp_iterations, "maximum ICP iterations")
      ->check(CLI::PositiveNumber);
  app->add_option("--icp-rms-decrease", o->icp_rms_decrease,
                  "stop when the RMS decreases by less (mm)");
  app->add_option("--icp-overlap", o->icp_overlap, "final overlap: fraction of closest pairs kept")
      ->check(CLI::Range(0.01, 1.0));
  app->add_option("--icp-sampling-limit", o->icp_sampling_limit,
                  "random subset of compared points for ICP (0 = all, no subsampling bias)");
  app->add_flag("--icp-scale", o->icp_scale, "estimate a scale too (ICP and point pairs)");
  app->add_option("--icp-loss", o->icp_loss, "l2 | huber | tukey")
      ->check(CLI::IsMember(eval::icp_loss_names()));
  app->add_option("--icp-loss-scale", o->icp_loss_scale, "robust loss scale (mm)")
      ->check(CLI::PositiveNumber);
  app->add_option("--lock", o->locks, "comma list of locked parameters: rx,ry,rz,tx,ty,tz");
  app->add_option("--metrics", o->metrics,
                  std::string("comma list of c2c, c2m, hausdorff, octree (default: ") +
                      kDefaultMetrics + "; with --chunk: " + kChunkedMetrics + ")");
  app->add_option("--sign", o->sign, "C2M sign rule: robust (pseudo-normals) | cloudcompare")
      ->check(CLI::IsMember(eval::sign_rule_names()));
  app->add_option("--max-distance", o->max_distance,
                  "points farther than this (mm): reported apart, or clamped (see next)")
      ->check(CLI::PositiveNumber);
  app->add_option("--max-distance-mode", o->max_distance_mode,
                  "apart (ours: left out of the statistics, counted) | clamp (CloudCompare's "
                  "-MAX_DIST: distance set to --max-distance, kept in the statistics)")
      ->check(CLI::IsMember({"apart", "clamp"}));
  app->add_flag("--unsigned", o->unsigned_only,
                "C2M unsigned only (CloudCompare 2.13 -UNSIGNED): no signed field");
  app->add_option("--split", o->split,
                  "C2C components: xyz (c2c_x, c2c_y, c2c_z) | xy_z (c2c_xy horizontal, c2c_z)")
      ->check(CLI::IsMember({"xyz", "xy_z"}));
  app->add_flag("--compared-vertices", o->compared_vertices,
                "a compared mesh is measured by its vertices, not sampled");
  app->add_option("--max-sigma", o->max_sigma,
                  "evaluate only where the compared geometry's sigma field is <= this (mm): a "
                  "mesh keeps the triangles whose three vertices are within it (GPIS "
                  "reconstructions store sigma per vertex)");
  app->add_option("--sigma-field", o->sigma_field,
                  "the per-vertex field --max-sigma reads (PLY scalar_<name>)")
      ->capture_default_str();
  app->add_option("--c2c-model", o->c2c_model,
                  "C2C local model of the reference: none | ls (plane) | tri (Delaunay) | hf "
                  "(quadric height function)")
      ->check(CLI::IsMember({"none", "ls", "tri", "hf"}));
  auto* neighbours = app->add_option("--c2c-neighbours", o->c2c_neighbours,
                                     "local model from the k nearest reference points (default 6)")
                         ->check(CLI::PositiveNumber);
  app->add_option("--c2c-radius", o->c2c_radius,
                  "or: from the reference points within this radius (mm)")
      ->check(CLI::PositiveNumber)
      ->excludes(neighbours);
  app->add_flag("--fit", o->fit,
                "fit Gaussian and Weibull distributions (parameters, chi-squared) to each metric");
  app->add_option(
      "--histogram", o->histogram,
      "write a histogram of the main metric with the fitted curves (PNG; implies --fit)");
  app->add_option("--shard", o->shard,
                  "with --manifest: evaluate pairs K-1, K-1+N, ... only (K/N, 1-based); join the "
                  "--json outputs with `tactile eval merge`");
  app->add_option("--chunk", o->chunk,
                  "stream the compared cloud (binary PLY) this many points at a time, for clouds "
                  "too large to hold: c2m and c2c only, no alignment; same numbers and files "
                  "(doc/metrics.md)");
  app->add_option("--threads", o->threads, "worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--json", o->json, "write everything as JSON");
  app->add_option("--ply", o->ply, "write the compared points with distance scalar fields (PLY)");
  app->add_option("--png", o->png, "write a top-view heat map of the signed distance (PNG)");
  app->add_option("--table", o->table, "write a Markdown table in the thesis layout");
  app->add_option("--layout", o->layout,
                  "table layout: full (Tables 5.1/5.2/5.4) | cloud (Table 5.3)")
      ->check(CLI::IsMember(eval::thesis_table_layout_names()));
  app->add_flag("-q,--quiet", o->quiet, "no progress on stderr");

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app->add_subcommand(
      "merge", "Join the --json outputs of `eval --manifest M --shard K/N` (all N shards)");
  merge->add_option("parts", m->parts, "the shard JSON files, any order")->required();
  merge->add_option("--json", m->json, "write the merged JSON (as the serial run's --json)");
  merge->add_option("--table", m->table, "write the merged table (as the serial run's --table)");
  return {app, [o, m, merge] {
            if (merge->parsed()) return run_merge(*m);
            if (!o->histogram.empty()) o->fit = true;
            if (!o->shard.empty() && o->manifest.empty())
              throw InputError("--shard", "needs --manifest");
            return o->manifest.empty() ? run_single(*o) : run_manifest(*o);
          }};
}

}  // namespace tactile::cli
