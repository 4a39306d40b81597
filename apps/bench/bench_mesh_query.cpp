// MeshQuery throughput on the metrology workload: closest points of 100k points near a
// ~200k-triangle sphere (1 and 2 threads), and 100k vertical rays (probing simulator).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "tactile/geom/mesh_query.hpp"
#include "tactile/geom/uv_sphere.hpp"

namespace {

using Eigen::Vector3d;
using tactile::geom::Mesh;
using tactile::geom::MeshQuery;
using tactile::geom::uv_sphere;

constexpr double kRadius = 50.0;  // mm
constexpr int kQueries = 100000;

const Mesh& sphere_mesh() {
  static const Mesh mesh = uv_sphere(kRadius, 448, 224);
  return mesh;
}

const MeshQuery& sphere_query() {
  static const MeshQuery query(sphere_mesh());
  return query;
}

// Points within +-2 mm of the sphere, like a scanned cloud around its reference mesh.
const std::vector<Vector3d>& points_near_sphere() {
  static const std::vector<Vector3d> points = [] {
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> offset(-2.0, 2.0);
    std::vector<Vector3d> p;
    for (int i = 0; i < kQueries; ++i) {
      const Vector3d u = Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      p.push_back((kRadius + offset(rng)) * u);
    }
    return p;
  }();
  return points;
}

void BM_MeshQueryBuild(benchmark::State& state) {
  const Mesh& mesh = sphere_mesh();
  for (auto _ : state) {
    MeshQuery query(mesh);
    benchmark::DoNotOptimize(query);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
}
BENCHMARK(BM_MeshQueryBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ClosestPoints(benchmark::State& state) {
  const MeshQuery& query = sphere_query();
  const std::vector<Vector3d>& points = points_near_sphere();
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto result = query.closest_points(points, std::numeric_limits<double>::infinity(), threads);
    benchmark::DoNotOptimize(result.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_ClosestPoints)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Vertical rays from above onto the sphere, origins uniform over its disc, as the probing
// simulator casts them; batched (all threads) and one by one (one thread).
struct VerticalRays {
  std::vector<Vector3d> origins;
  std::vector<Vector3d> directions;
};

const VerticalRays& vertical_rays() {
  static const VerticalRays rays = [] {
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> xy(-kRadius, kRadius);
    VerticalRays r;
    while (static_cast<int>(r.origins.size()) < kQueries) {
      const double x = xy(rng), y = xy(rng);
      if (x * x + y * y >= kRadius * kRadius) continue;
      r.origins.emplace_back(x, y, 2 * kRadius);
      r.directions.emplace_back(0, 0, -1);
    }
    return r;
  }();
  return rays;
}

void BM_CastRaysBatched(benchmark::State& state) {
  const MeshQuery& query = sphere_query();
  const VerticalRays& rays = vertical_rays();
  for (auto _ : state) {
    auto hits = query.cast_rays(rays.origins, rays.directions);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.origins.size()));
}
BENCHMARK(BM_CastRaysBatched)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CastRaySerial(benchmark::State& state) {
  const MeshQuery& query = sphere_query();
  const VerticalRays& rays = vertical_rays();
  for (auto _ : state) {
    for (std::size_t i = 0; i < rays.origins.size(); ++i) {
      benchmark::DoNotOptimize(query.cast_ray(rays.origins[i], rays.directions[i]));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.origins.size()));
}
BENCHMARK(BM_CastRaySerial)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
