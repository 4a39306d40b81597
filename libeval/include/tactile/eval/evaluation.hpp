#pragma once
// One evaluation of a compared cloud or mesh against a reference mesh or cloud, the way
// the thesis used CloudCompare (Section 4.1.8), in one call: sample meshes, align, measure
// C2M / C2C / Hausdorff / the thesis' octree metrics, summarise. `tactile eval` is a thin
// command-line wrapper around it.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tactile/eval/c2c_local_model.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/coarse_alignment.hpp"
#include "tactile/eval/distance_field.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/distribution_fit.hpp"
#include "tactile/eval/hausdorff.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/eval/octree_metrics.hpp"
#include "tactile/eval/placement_alignment.hpp"
#include "tactile/eval/rigid_transform.hpp"

namespace tactile::eval {

enum class AlignMethod {
  None,   // the compared data as given
  Pairs,  // point pairs from EvaluationOptions::pairs_file
  Icp,    // ICP from EvaluationOptions::initial_pose
  Auto,   // coarse_alignment + ICP (auto_align), no start pose needed
  // Both Auto and Icp (from initial_pose), the lower ICP RMS kept (Auto on a tie): the rule
  // of the thesis experiments (Table 5.1), where a periodic surface such as 5 can trap the
  // coarse stage a period away while a known start (the simulation's frame, or the
  // thesis' manual point pairs) cannot.
  Best,
  // ICP from initial_pose perturbed by EvaluationOptions::placement (what a user who knows
  // roughly where the object stands can do), falling back to Auto when the result
  // contradicts that uncertainty (placement_alignment.hpp).
  Placement,
};

// "none", "pairs", "icp", "auto", "best", "placement" <-> AlignMethod. parse_align_method
// throws InputError(where, "unknown alignment method 'X' (valid: none, pairs, ...)").
AlignMethod parse_align_method(const std::string& name, const std::string& where = "--align");
const char* to_string(AlignMethod method);
std::vector<std::string> align_method_names();

// The statistics an evaluation computes: unsigned and signed C2M, and C2C with its
// components (dx, dy, dz of compared - nearest; or, with C2CSplit::XY_Z, the horizontal
// length |(dx, dy)| as C2CXY and dz).
enum class Metric { C2M, C2MSigned, C2C, C2CX, C2CY, C2CXY, C2CZ };

// "c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_xy", "c2c_z" <-> Metric (the JSON keys and the
// scalar-field names of distances_as_cloud). parse_metric throws InputError(where,
// "unknown metric 'X' (valid: ...)").
Metric parse_metric(const std::string& name, const std::string& where = "metric");
const char* to_string(Metric metric);
// Every metric, in the order above (the order of the thesis' tables).
const std::vector<Metric>& all_metrics();

// How C2C deltas are split: CloudCompare's -SPLIT_XYZ (c2c_x, c2c_y, c2c_z) or 2.13's
// -SPLIT_XY_Z (c2c_xy = horizontal length sqrt(dx^2 + dy^2), c2c_z = vertical component).
enum class C2CSplit { XYZ, XY_Z };

// What max_distance does to farther points. Apart (ours): they get valid = 0 and are
// counted apart, outside every statistic. Clamp (CloudCompare's -MAX_DIST): their distance
// becomes max_distance (+max_distance for signed C2M, zero C2C components) and they stay
// in the statistics. See doc/metrics.md.
enum class MaxDistanceMode { Apart, Clamp };

struct EvaluationOptions {
  // Meshes become clouds by area-uniform sampling (seeded): the compared side when it is
  // a mesh, and the reference side for C2C, Hausdorff and alignment when it is a mesh.
  SamplingOptions compared_sampling{100000, 0.0, 1, true};
  SamplingOptions reference_sampling{200000, 0.0, 2, true};

  AlignMethod align = AlignMethod::None;
  std::string pairs_file;         // AlignMethod::Pairs: compared/reference point pairs
  bool pairs_with_scale = false;  // similarity instead of rigid
  IcpOptions icp;                 // AlignMethod::Icp, and the fine stage of Auto and Best
  CoarseOptions coarse;           // AlignMethod::Auto and Best
  // Start of ICP (compared -> reference) for AlignMethod::Icp and Best's ICP arm: e.g. the
  // pose a simulation or point pairs give. Identity: the data's own frame.
  Eigen::Matrix4d initial_pose = Eigen::Matrix4d::Identity();
  // AlignMethod::Placement: initial_pose is the nominal placement, known within this.
  PlacementUncertainty placement;

  bool c2m = true;  // needs a mesh reference (skipped with a note otherwise)
  bool c2c = true;
  bool hausdorff = true;
  bool thesis_octree = true;
  SignRule sign = SignRule::Robust;
  double max_distance = std::numeric_limits<double>::infinity();
  MaxDistanceMode max_distance_mode = MaxDistanceMode::Apart;
  bool c2m_unsigned_only = false;  // CloudCompare 2.13 -UNSIGNED: no c2m_signed at all
  C2CSplit c2c_split = C2CSplit::XYZ;
  LocalModelOptions c2c_model;  // C2C local surface model (none by default)
  // A compared MESH is measured by its own vertices instead of area-uniform samples
  // (CloudCompare's mesh-vs-mesh C2M/C2C); a compared cloud is unaffected.
  bool compared_vertices = false;
  bool fit_distributions = false;  // Gaussian and Weibull fits of every metric
  int threads = 0;
  // Progress inside a long step ("c2m"): points done of all points; on the calling thread.
  std::function<void(const std::string& step, std::size_t done, std::size_t total)> kernel_progress;
};

// A step of the evaluation finished: its name, and seconds since the start.
using ProgressCallback = std::function<void(const std::string& step, double seconds)>;

struct EvaluationResult {
  AlignmentResult alignment;                     // identity with method "none" when not aligned
  std::vector<Eigen::Vector3d> compared_points;  // after alignment, reference frame
  std::size_t compared_count = 0;    // points compared (evaluate_in_chunks keeps none of them)
  std::size_t reference_points = 0;  // points of the reference cloud used
  bool reference_is_mesh = false;
  DistanceField field;
  // Statistics of the metrics computed, in the order computed (C2M needs a mesh
  // reference; options.c2m / options.c2c / options.c2c_split choose).
  std::vector<std::pair<Metric, DistanceStats>> statistics;
  // Fitted distributions by metric name (options.fit_distributions), same order as
  // statistics.
  std::vector<std::pair<std::string, DistributionFits>> fits;
  std::optional<HausdorffResult> hausdorff;
  std::optional<ThesisOctreeMetrics> octree;
  std::vector<std::string> warnings;  // e.g. a likely unit mismatch, skipped metrics
  std::vector<std::pair<std::string, double>> timings;  // step -> seconds

  // The statistics of `metric`. Throws tactile::Error("evaluation", "metric 'c2m' was not
  // computed (computed: c2c, ...)") when the options or the data left it out.
  const DistanceStats& stats(Metric metric) const;
  // The same, or nullptr when not computed.
  const DistanceStats* find_stats(Metric metric) const;
  bool has(Metric metric) const { return find_stats(metric) != nullptr; }
  // By name (the CLI's and JSON's keys, parse_metric): nullptr when not computed; throws
  // InputError("metric", ...) for a name that is no metric.
  const DistanceStats* find_stats(const std::string& name) const;
  const DistributionFits* find_fits(const std::string& name) const;
};

// Throws InputError for unusable input (empty clouds, meshes without triangles, fewer than
// three point pairs, ...). `compared` is taken by value: pass std::move(cloud) and a large
// cloud's points become result.compared_points without a copy (10M points: 240 MB).
EvaluationResult evaluate(const Geometry& reference, Geometry compared,
                          const EvaluationOptions& options, const ProgressCallback& progress = {});
// The same for a reference the evaluation may own: pass std::move(reference) and a
// reference mesh (with the copy of its vertices that Geometry keeps) is freed as soon as
// its index is built, before the distances are computed (2M triangles: 72 MB less at the
// peak). A reference cloud is kept as it is: C2C searches it in place.
EvaluationResult evaluate(Geometry&& reference, Geometry compared, const EvaluationOptions& options,
                          const ProgressCallback& progress = {});

// The compared points with their distances as scalar fields (c2m_signed, c2m, c2c, c2c_x,
// c2c_y, c2c_z), for write_cloud_ply (CloudCompare opens them as scalar fields).
geom::PointCloud distances_as_cloud(const EvaluationResult& result);

// Writes write_cloud_ply(path, distances_as_cloud(result), binary)'s file, byte for byte,
// from the result's arrays in place: no copy of the points or the fields (what
// `tactile eval --ply` uses). Atomic; throws InputError(path, ...) for an empty result.
void write_distances_ply(const std::string& path, const EvaluationResult& result,
                         bool binary = true);

}  // namespace tactile::eval
