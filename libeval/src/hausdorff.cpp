#include "tactile/eval/hausdorff.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

void require_points(const std::vector<Vector3d>& points, const char* what) {
  if (points.empty()) throw InputError("hausdorff", std::string(what) + " is empty");
}

void require_threads(int threads) {
  if (threads < 0) throw InputError("hausdorff", "threads is negative");
}

// Largest distance from each query to the nearest point of `to`.
double directed_to_cloud(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to,
                         int threads) {
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  const NearestNeighbors tree = arena.execute([&] { return NearestNeighbors(to); });
  double worst = 0.0;
  for (const NearestNeighbors::Neighbor& m :
       tree.nearest(from, std::numeric_limits<double>::infinity(), threads)) {
    worst = std::max(worst, m.squared_distance);
  }
  return std::sqrt(worst);
}

// Completes a result from the per-point compared -> reference distances.
HausdorffResult finish(const std::vector<double>& cmp_to_ref, double ref_to_cmp) {
  const DistanceStats stats = compute_stats(cmp_to_ref, {}, 1);
  HausdorffResult r;
  r.cmp_to_ref = stats.max;
  r.ref_to_cmp = ref_to_cmp;
  r.symmetric = std::max(r.cmp_to_ref, r.ref_to_cmp);
  r.mean_cmp_to_ref = stats.mean;
  r.rms_cmp_to_ref = stats.rms;
  return r;
}

std::vector<double> distances_to_mesh(const std::vector<Vector3d>& points, const geom::Mesh& mesh,
                                      int threads) {
  C2MOptions options;
  options.threads = threads;
  DistanceField field;
  c2m_distances(points, mesh, options, field);
  return field.c2m;
}

}  // namespace

HausdorffResult hausdorff_distance(const std::vector<Vector3d>& compared,
                                   const std::vector<Vector3d>& reference, int threads) {
  require_points(compared, "the compared cloud");
  require_points(reference, "the reference cloud");
  require_threads(threads);
  C2COptions options;
  options.threads = threads;
  DistanceField field;
  c2c_distances(compared, reference, options, field);
  return finish(field.c2c, directed_to_cloud(reference, compared, threads));
}

HausdorffResult hausdorff_distance(const std::vector<Vector3d>& compared,
                                   const geom::Mesh& reference,
                                   const std::vector<Vector3d>& reference_samples, int threads) {
  require_points(compared, "the compared cloud");
  require_points(reference_samples, "the reference samples");
  require_threads(threads);
  return finish(distances_to_mesh(compared, reference, threads),
                directed_to_cloud(reference_samples, compared, threads));
}

HausdorffResult hausdorff_distance(const geom::Mesh& compared,
                                   const std::vector<Vector3d>& compared_samples,
                                   const geom::Mesh& reference,
                                   const std::vector<Vector3d>& reference_samples, int threads) {
  require_points(compared_samples, "the compared samples");
  require_points(reference_samples, "the reference samples");
  require_threads(threads);
  const std::vector<double> ref_to_cmp = distances_to_mesh(reference_samples, compared, threads);
  return finish(distances_to_mesh(compared_samples, reference, threads),
                *std::max_element(ref_to_cmp.begin(), ref_to_cmp.end()));
}

}  // namespace tactile::eval
