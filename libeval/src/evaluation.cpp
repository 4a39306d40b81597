#include "tactile/eval/evaluation.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include "tactile/eval/c2c.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/eval/point_pair_alignment.hpp"
#include "tactile/eval/unit_mismatch.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Clock = std::chrono::steady_clock;

// Records each finished step in the result and tells the caller.
class StepTimer {
 public:
  StepTimer(EvaluationResult& result, const ProgressCallback& progress)
      : result_(result), progress_(progress), start_(Clock::now()), last_(start_) {}
  void done(const std::string& step) {
    const Clock::time_point now = Clock::now();
    result_.timings.emplace_back(step, std::chrono::duration<double>(now - last_).count());
    last_ = now;
    if (progress_) progress_(step, std::chrono::duration<double>(now - start_).count());
  }

 private:
  EvaluationResult& result_;
  const ProgressCallback& progress_;
  Clock::time_point start_;
  Clock::time_point last_;
};

// The cloud a geometry stands for: its own points, or samples of its mesh.
geom::PointCloud as_cloud(const Geometry& g, const SamplingOptions& sampling) {
  if (g.mesh) return sample_mesh(*g.mesh, sampling);
  if (g.cloud.empty()) throw InputError("evaluation", "a cloud without points");
  return g.cloud;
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
  }
  throw Error("evaluation", "unknown alignment method");
}

void add_stats(EvaluationResult& result, Metric metric, const std::vector<double>& v,
               const std::vector<std::uint8_t>& valid) {
  result.statistics.emplace_back(metric, compute_stats(v, valid));
}

void c2c_component_stats(EvaluationResult& result) {
  const DistanceField& f = result.field;
  const Metric metrics[] = {Metric::C2CX, Metric::C2CY, Metric::C2CZ};
  for (int k = 0; k < 3; ++k) add_stats(result, metrics[k], c2c_component(f, k), f.c2c_valid);
}

}  // namespace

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

EvaluationResult evaluate(const Geometry& reference, const Geometry& compared,
                          const EvaluationOptions& options, const ProgressCallback& progress) {
  EvaluationResult result;
  StepTimer timer(result, progress);
  result.reference_is_mesh = reference.mesh.has_value();

  geom::PointCloud compared_cloud = as_cloud(compared, options.compared_sampling);
  // A reference mesh is sampled only for what needs reference points: C2C, Hausdorff
  // (mesh -> compared), the octree metrics and alignment. C2M alone uses the mesh itself.
  const bool needs_reference_points = !reference.mesh || options.c2c || options.hausdorff ||
                                      options.thesis_octree || options.align != AlignMethod::None;
  const geom::PointCloud reference_cloud =
      needs_reference_points ? as_cloud(reference, options.reference_sampling) : geom::PointCloud{};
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
  timer.done("alignment");

  const std::vector<Eigen::Vector3d>& points = result.compared_points;
  // One index of the reference mesh serves C2M, Hausdorff and the octree metrics.
  std::optional<C2MReference> mesh_index;
  if (reference.mesh && (options.c2m || options.hausdorff || options.thesis_octree)) {
    mesh_index.emplace(*reference.mesh);
  }
  if (options.c2m && mesh_index) {
    C2MOptions c2m;
    c2m.sign = options.sign;
    c2m.max_distance = options.max_distance;
    c2m.threads = options.threads;
    c2m_distances(points, *mesh_index, c2m, result.field);
    add_stats(result, Metric::C2M, result.field.c2m, result.field.c2m_valid);
    add_stats(result, Metric::C2MSigned, result.field.c2m_signed, result.field.c2m_valid);
    timer.done("c2m");
  } else if (options.c2m) {
    result.warnings.push_back("C2M skipped: the reference is a cloud, not a mesh");
  }
  if (options.c2c) {
    C2COptions c2c;
    c2c.max_distance = options.max_distance;
    c2c.threads = options.threads;
    c2c_distances(points, reference_cloud.points, c2c, result.field);
    add_stats(result, Metric::C2C, result.field.c2c, result.field.c2c_valid);
    c2c_component_stats(result);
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
  return result;
}

geom::PointCloud distances_as_cloud(const EvaluationResult& result) {
  geom::PointCloud cloud;
  cloud.points = result.compared_points;
  const DistanceField& f = result.field;
  // Points without a valid match carry NaN here: CloudCompare shows them as "no value".
  const auto masked = [](const std::vector<double>& v, const std::vector<std::uint8_t>& valid) {
    std::vector<double> out(v);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!valid[i]) out[i] = std::numeric_limits<double>::quiet_NaN();
    }
    return out;
  };
  if (!f.c2m.empty()) {
    cloud.scalars["c2m_signed"] = masked(f.c2m_signed, f.c2m_valid);
    cloud.scalars["c2m"] = masked(f.c2m, f.c2m_valid);
  }
  if (!f.c2c.empty()) {
    cloud.scalars["c2c"] = masked(f.c2c, f.c2c_valid);
    const Metric metrics[] = {Metric::C2CX, Metric::C2CY, Metric::C2CZ};
    for (int k = 0; k < 3; ++k) {
      cloud.scalars[to_string(metrics[k])] = masked(c2c_component(f, k), f.c2c_valid);
    }
  }
  return cloud;
}

}  // namespace tactile::eval
