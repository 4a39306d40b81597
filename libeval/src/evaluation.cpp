#include "tactile/eval/evaluation.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "cloud_io_common.hpp"
#include "evaluation_steps.hpp"
#include "tactile/eval/c2c.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/eval/point_pair_alignment.hpp"
#include "tactile/eval/unit_mismatch.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::own_points;
using detail::StepTimer;

// The cloud a geometry stands for: its own points, or samples of its mesh.
geom::PointCloud as_cloud(const Geometry& g, const SamplingOptions& sampling,
                          bool mesh_vertices = false) {
  if (g.mesh && mesh_vertices) {
    geom::PointCloud vertices;
    vertices.points = g.mesh->vertices;
    return vertices;
  }
  if (g.mesh) return sample_mesh(*g.mesh, sampling);
  return own_points(g);
}

// The same for a geometry the evaluation owns: a cloud is moved, not copied.
geom::PointCloud as_cloud(Geometry&& g, const SamplingOptions& sampling, bool mesh_vertices) {
  if (g.mesh) return as_cloud(static_cast<const Geometry&>(g), sampling, mesh_vertices);
  own_points(g);  // the check
  return std::move(g.cloud);
}

AlignmentResult align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                      const EvaluationOptions& options) {
  switch (options.align) {
    case AlignMethod::None: {
      AlignmentResult none;
      none.method = "none";
      none.converged = true;
      return none;
    }
    case AlignMethod::Pairs: {
      std::vector<Eigen::Vector3d> from, to;
      for (const auto& [c, r] : read_point_pairs(options.pairs_file)) {
        from.push_back(c);
        to.push_back(r);
      }
      return align_point_pairs(from, to, options.pairs_with_scale);
    }
    case AlignMethod::Icp:
      return icp(compared.points, reference, options.initial_pose, options.icp);
    case AlignMethod::Auto:
      return auto_align(compared, reference, options.coarse, options.icp);
    case AlignMethod::Best: {
      // Automatic alignment first; ICP from the given start replaces it only when its RMS
      // is strictly lower (the rule of the Table 5.1 experiments).
      AlignmentResult best = auto_align(compared, reference, options.coarse, options.icp);
      AlignmentResult from_start =
          icp(compared.points, reference, options.initial_pose, options.icp);
      if (from_start.rms_mm < best.rms_mm) best = std::move(from_start);
      return best;
    }
    case AlignMethod::Placement:
      return placement_align(compared, reference, options.initial_pose, options.placement,
                             options.coarse, options.icp);
  }
  throw Error("evaluation", "unknown alignment method");
}

// One metric for the statistics: a field of the result, or a component of the C2C
// offsets (read in place; the horizontal one is derived inside its task).
struct StatsJob {
  static constexpr int kHorizontal = 3;
  Metric metric;
  const std::vector<double>* field = nullptr;  // or, when null:
  int component = -1;                          // of c2c_delta: 0-2, or kHorizontal
  const std::vector<std::uint8_t>* valid = nullptr;
};

// Appends the statistics of `jobs` in their order. Each is several passes over all points
// on one thread, so the metrics run side by side (a C2C split into X/Y/Z has four).
void add_stats(EvaluationResult& result, const std::vector<StatsJob>& jobs, int threads) {
  std::vector<DistanceStats> stats(jobs.size());
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
      const StatsJob& job = jobs[i];
      if (job.field != nullptr) {
        stats[i] = compute_stats(*job.field, *job.valid);
        return;
      }
      const DistanceField& f = result.field;
      if (job.component == StatsJob::kHorizontal) {
        stats[i] = compute_stats(c2c_horizontal(f), *job.valid);
        return;
      }
      // A component of the offsets, read in place (stride 3): no 8-byte copy a point.
      stats[i] = compute_stats(detail::coordinates(f.c2c_delta, job.component), 3,
                               f.c2c_delta.size(), *job.valid);
    });
  });
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    result.statistics.emplace_back(jobs[i].metric, std::move(stats[i]));
  }
}

// C2C and its components as `split` asks.
std::vector<StatsJob> c2c_stats_jobs(const DistanceField& f, C2CSplit split) {
  std::vector<StatsJob> jobs = {{Metric::C2C, &f.c2c, -1, &f.c2c_valid}};
  if (split == C2CSplit::XY_Z) {
    jobs.push_back({Metric::C2CXY, nullptr, StatsJob::kHorizontal, &f.c2c_valid});
    jobs.push_back({Metric::C2CZ, nullptr, 2, &f.c2c_valid});
  } else {
    const Metric metrics[] = {Metric::C2CX, Metric::C2CY, Metric::C2CZ};
    for (int k = 0; k < 3; ++k) jobs.push_back({metrics[k], nullptr, k, &f.c2c_valid});
  }
  return jobs;
}

// CloudCompare's -MAX_DIST: points beyond max_distance (flagged invalid by the kernels)
// take the value max_distance and count in the statistics.
void clamp_beyond(std::vector<double>& values, std::vector<std::uint8_t>& valid, double d) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!valid[i]) {
      values[i] = d;
      valid[i] = 1;
    }
  }
}

// The values a metric name stands for (for the distribution fits).
std::vector<double> metric_values(const EvaluationResult& r, const std::string& name) {
  const DistanceField& f = r.field;
  if (name == "c2m") return f.c2m;
  if (name == "c2m_signed") return f.c2m_signed;
  if (name == "c2c") return f.c2c;
  if (name == "c2c_xy") return c2c_horizontal(f);
  if (name == "c2c_x") return c2c_component(f, 0);
  if (name == "c2c_y") return c2c_component(f, 1);
  return c2c_component(f, 2);
}

}  // namespace

namespace detail {

const geom::PointCloud& own_points(const Geometry& g) {
  if (g.cloud.empty()) throw InputError("evaluation", "a cloud without points");
  return g.cloud;
}

namespace {

// options.kernel_progress under `step`, as a kernel's progress callback (empty when none).
std::function<void(std::size_t, std::size_t)> kernel_progress(const EvaluationOptions& options,
                                                              const std::string& step) {
  if (!options.kernel_progress) return {};
  return [&options, step](std::size_t done, std::size_t total) {
    options.kernel_progress(step, done, total);
  };
}

}  // namespace

C2MOptions c2m_options(const EvaluationOptions& options, const std::string& step) {
  C2MOptions c2m;
  c2m.sign = options.c2m_unsigned_only ? SignRule::CloudCompare : options.sign;
  c2m.max_distance = options.max_distance;
  c2m.threads = options.threads;
  c2m.progress = kernel_progress(options, step);
  return c2m;
}

C2COptions c2c_options(const EvaluationOptions& options, const std::string& step) {
  C2COptions c2c;
  c2c.max_distance = options.max_distance;
  c2c.threads = options.threads;
  c2c.progress = kernel_progress(options, step);
  return c2c;
}

void clamp_c2m(DistanceField& field, const EvaluationOptions& options) {
  if (options.max_distance_mode != MaxDistanceMode::Clamp) return;
  std::vector<std::uint8_t> valid = field.c2m_valid;
  clamp_beyond(field.c2m_signed, valid, options.max_distance);
  clamp_beyond(field.c2m, field.c2m_valid, options.max_distance);
}

void clamp_c2c(DistanceField& field, const EvaluationOptions& options) {
  if (options.max_distance_mode != MaxDistanceMode::Clamp) return;
  clamp_beyond(field.c2c, field.c2c_valid, options.max_distance);
}

void finish_c2m(EvaluationResult& result, const EvaluationOptions& options) {
  clamp_c2m(result.field, options);
  const DistanceField& f = result.field;
  std::vector<StatsJob> jobs = {{Metric::C2M, &f.c2m, -1, &f.c2m_valid}};
  if (!options.c2m_unsigned_only) {
    jobs.push_back({Metric::C2MSigned, &f.c2m_signed, -1, &f.c2m_valid});
  }
  add_stats(result, jobs, options.threads);
  if (options.c2m_unsigned_only) {
    result.field.c2m_signed.clear();
    result.field.c2m_signed.shrink_to_fit();
  }
}

void finish_c2c(EvaluationResult& result, const EvaluationOptions& options) {
  clamp_c2c(result.field, options);
  add_stats(result, c2c_stats_jobs(result.field, options.c2c_split), options.threads);
}

void add_distribution_fits(EvaluationResult& result) {
  for (const auto& [metric, stats] : result.statistics) {
    if (stats.count < 2) continue;
    const std::string name = to_string(metric);
    const std::vector<std::uint8_t>& valid =
        name.rfind("c2m", 0) == 0 ? result.field.c2m_valid : result.field.c2c_valid;
    result.fits.emplace_back(name, fit_distributions(metric_values(result, name), valid));
  }
}

}  // namespace detail

const DistributionFits* EvaluationResult::find_fits(const std::string& name) const {
  for (const auto& [n, f] : fits) {
    if (n == name) return &f;
  }
  return nullptr;
}

const DistanceStats* EvaluationResult::find_stats(Metric metric) const {
  for (const auto& [m, s] : statistics) {
    if (m == metric) return &s;
  }
  return nullptr;
}

const DistanceStats& EvaluationResult::stats(Metric metric) const {
  if (const DistanceStats* s = find_stats(metric)) return *s;
  std::string computed;
  for (const auto& entry : statistics) {
    computed += (computed.empty() ? "" : ", ") + std::string(to_string(entry.first));
  }
  std::string reason = std::string("metric '") + to_string(metric) + "' was not computed (" +
                       (computed.empty() ? std::string("none was") : "computed: " + computed) + ")";
  if ((metric == Metric::C2M || metric == Metric::C2MSigned) && !reference_is_mesh) {
    reason += "; C2M needs a mesh reference";
  }
  throw Error("evaluation", reason);
}

const DistanceStats* EvaluationResult::find_stats(const std::string& name) const {
  return find_stats(parse_metric(name));
}

namespace {

// `release_reference` (may be empty) is called once the reference is no longer needed when
// it is a mesh: after sampling and indexing, before the distances.
EvaluationResult evaluate_geometry(const Geometry& reference, Geometry compared,
                                   const EvaluationOptions& options,
                                   const ProgressCallback& progress,
                                   const std::function<void()>& release_reference) {
  EvaluationResult result;
  StepTimer timer(result, progress);
  result.reference_is_mesh = reference.mesh.has_value();

  geom::PointCloud compared_cloud =
      as_cloud(std::move(compared), options.compared_sampling, options.compared_vertices);
  // A reference mesh is sampled only for what needs reference points: C2C, Hausdorff
  // (mesh -> compared), the octree metrics and alignment. C2M alone uses the mesh itself.
  const bool needs_reference_points = !reference.mesh || options.c2c || options.hausdorff ||
                                      options.thesis_octree || options.align != AlignMethod::None;
  // A reference cloud is used in place (10M points: 240 MB not copied); a mesh is sampled.
  const geom::PointCloud sampled_reference = reference.mesh && needs_reference_points
                                                 ? as_cloud(reference, options.reference_sampling)
                                                 : geom::PointCloud{};
  const geom::PointCloud& reference_cloud =
      reference.mesh ? sampled_reference : own_points(reference);
  result.reference_points = reference_cloud.size();
  const auto warning = reference.mesh ? unit_mismatch_warning(geom::bounding_box(*reference.mesh),
                                                              bounding_box(compared_cloud))
                                      : unit_mismatch_warning(reference_cloud, compared_cloud);
  if (warning) result.warnings.push_back(*warning);
  timer.done("sampling");

  result.alignment = align(compared_cloud, reference_cloud, options);
  result.compared_points = options.align == AlignMethod::None
                               ? std::move(compared_cloud.points)  // identity: no copy
                               : transform_points(result.alignment.matrix, compared_cloud.points);
  result.compared_count = result.compared_points.size();
  timer.done("alignment");

  const std::vector<Eigen::Vector3d>& points = result.compared_points;
  // One index of the reference mesh serves C2M, Hausdorff and the octree metrics.
  std::optional<C2MReference> mesh_index;
  if (reference.mesh && (options.c2m || options.hausdorff || options.thesis_octree)) {
    // Pseudo-normals (about 40 bytes a triangle) only for the robust sign of C2M and for
    // the octree metrics (which sign robustly); Hausdorff needs none.
    const bool robust_sign =
        options.c2m && !options.c2m_unsigned_only && options.sign == SignRule::Robust;
    mesh_index.emplace(*reference.mesh, robust_sign || options.thesis_octree
                                            ? PseudoNormals::Build
                                            : PseudoNormals::Never);
  }
  // From here on a mesh reference is used through mesh_index and sampled_reference only.
  if (result.reference_is_mesh && release_reference) release_reference();
  if (options.c2m && mesh_index) {
    c2m_distances(points, *mesh_index, detail::c2m_options(options), result.field);
    detail::finish_c2m(result, options);
    timer.done("c2m");
  } else if (options.c2m) {
    result.warnings.push_back("C2M skipped: the reference is a cloud, not a mesh");
  }
  if (options.c2c) {
    const C2COptions c2c = detail::c2c_options(options);
    if (options.c2c_model.model == LocalModel::None) {
      c2c_distances(points, reference_cloud.points, c2c, result.field);
    } else {
      const NearestNeighbors tree(reference_cloud.points);
      c2c_local_model_distances(points, tree, options.c2c_model, c2c, result.field);
    }
    detail::finish_c2c(result, options);
    timer.done("c2c");
  }
  if (options.hausdorff) {
    // compared -> reference reuses the C2M distances when there is no max distance (the
    // Hausdorff distance must see every point).
    const bool reuse = !result.field.c2m.empty() && !std::isfinite(options.max_distance);
    result.hausdorff =
        reuse ? hausdorff_from_distances(points, result.field.c2m, result.field.c2m_valid,
                                         reference_cloud.points, options.threads)
        : mesh_index
            ? hausdorff_distance(points, *mesh_index, reference_cloud.points, options.threads)
            : hausdorff_distance(points, reference_cloud.points, options.threads);
    timer.done("hausdorff");
  }
  if (options.thesis_octree) {
    ThesisOctreeOptions octree;
    octree.threads = options.threads;
    result.octree = mesh_index
                        ? thesis_octree_metrics(points, *mesh_index, reference_cloud.points, octree)
                        : thesis_octree_metrics(points, reference_cloud.points,
                                                reference_cloud.normals, octree);
    timer.done("thesis_octree");
  }
  if (options.fit_distributions) {
    detail::add_distribution_fits(result);
    timer.done("fits");
  }
  return result;
}

}  // namespace

EvaluationResult evaluate(const Geometry& reference, Geometry compared,
                          const EvaluationOptions& options, const ProgressCallback& progress) {
  return evaluate_geometry(reference, std::move(compared), options, progress, {});
}

EvaluationResult evaluate(Geometry&& reference, Geometry compared, const EvaluationOptions& options,
                          const ProgressCallback& progress) {
  return evaluate_geometry(reference, std::move(compared), options, progress,
                           [&reference] { reference = Geometry(); });
}

}  // namespace tactile::eval
