// libeval distances on the CloudCompare benchmark workload (shared/oracles/cloudcompare/
// bench.sh): C2M of 1M points against a 199,712-triangle height field (and a 199,808-triangle
// sphere), C2C of 1M points against 1M points with split components, 1 and 2 threads. The
// timings include preparing the reference (MeshQuery + pseudo-normals, or the k-d tree), as
// a command must; file I/O is not included.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/geom/uv_sphere.hpp"

namespace {

using Eigen::Vector3d;
using tactile::eval::C2COptions;
using tactile::eval::C2MOptions;
using tactile::eval::DistanceField;
using tactile::geom::Mesh;
using tactile::geom::uv_sphere;

constexpr double kPi = 3.14159265358979323846;
constexpr int kPoints = 1000000;

// gen_testdata.py's height field scaled to mm: a 100 mm square, z = 5 sin(4 pi x / 100)
// cos(4 pi y / 100), an n x n vertex grid (317 gives 199,712 triangles).
Mesh height_field(int n) {
  Mesh m;
  const double size = 100.0, amplitude = 5.0, frequency = 2.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = size * i / (n - 1), y = size * j / (n - 1);
      m.vertices.emplace_back(x, y,
                              amplitude * std::sin(2 * kPi * frequency * x / size) *
                                  std::cos(2 * kPi * frequency * y / size));
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  }
  return m;
}

// Uniform area-weighted samples, each moved by N(0, sigma) along its triangle's normal
// (gen_testdata.py sample), in a random order like a file written by another tool.
std::vector<Vector3d> sample(const Mesh& mesh, int count, double sigma, unsigned seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    total += 0.5 * (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                       .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                       .norm();
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> offset(0.0, sigma);
  std::vector<Vector3d> points;
  points.reserve(count);
  for (int k = 0; k < count; ++k) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), uniform(rng) * total);
    const std::size_t t = std::min<std::size_t>(it - cumulative.begin(), cumulative.size() - 1);
    double u = uniform(rng), v = uniform(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Vector3d& a = mesh.vertices[mesh.triangles[t][0]];
    const Vector3d& b = mesh.vertices[mesh.triangles[t][1]];
    const Vector3d& c = mesh.vertices[mesh.triangles[t][2]];
    points.push_back(a + u * (b - a) + v * (c - a) +
                     offset(rng) * tactile::geom::triangle_normal(mesh, t));
  }
  return points;
}

const Mesh& height_field_mesh() {
  static const Mesh mesh = height_field(317);
  return mesh;
}

const Mesh& sphere_mesh() {
  static const Mesh mesh = uv_sphere(50.0, 448, 224);
  return mesh;
}

const std::vector<Vector3d>& compared_near_height_field() {
  static const std::vector<Vector3d> points = sample(height_field_mesh(), kPoints, 0.1, 11);
  return points;
}

const std::vector<Vector3d>& reference_on_height_field() {
  static const std::vector<Vector3d> points = sample(height_field_mesh(), kPoints, 0.0, 12);
  return points;
}

const std::vector<Vector3d>& compared_near_sphere() {
  static const std::vector<Vector3d> points = sample(sphere_mesh(), kPoints, 0.1, 13);
  return points;
}

void run_c2m(benchmark::State& state, const Mesh& mesh, const std::vector<Vector3d>& points) {
  C2MOptions options;
  options.threads = static_cast<int>(state.range(0));
  DistanceField field;
  for (auto _ : state) {
    tactile::eval::c2m_distances(points, mesh, options, field);
    benchmark::DoNotOptimize(field.c2m_signed.data());
  }
  const auto stats = tactile::eval::compute_stats(field.c2m_signed, field.c2m_valid);
  state.counters["mean_mm"] = stats.mean;
  state.counters["std_mm"] = stats.std;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}

void BM_C2M_HeightField(benchmark::State& state) {
  run_c2m(state, height_field_mesh(), compared_near_height_field());
}
BENCHMARK(BM_C2M_HeightField)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_C2M_Sphere(benchmark::State& state) {
  run_c2m(state, sphere_mesh(), compared_near_sphere());
}
BENCHMARK(BM_C2M_Sphere)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_C2C_SplitXYZ(benchmark::State& state) {
  const std::vector<Vector3d>& compared = compared_near_height_field();
  const std::vector<Vector3d>& reference = reference_on_height_field();
  C2COptions options;
  options.threads = static_cast<int>(state.range(0));
  DistanceField field;
  for (auto _ : state) {
    tactile::eval::c2c_distances(compared, reference, options, field);
    benchmark::DoNotOptimize(field.c2c_delta.data());
  }
  const auto stats = tactile::eval::compute_stats(field.c2c, field.c2c_valid);
  state.counters["mean_mm"] = stats.mean;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(compared.size()));
}
BENCHMARK(BM_C2C_SplitXYZ)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Stats1M(benchmark::State& state) {
  std::vector<double> values(kPoints);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (double& v : values) v = gauss(rng);
  for (auto _ : state) benchmark::DoNotOptimize(tactile::eval::compute_stats(values));
}
BENCHMARK(BM_Stats1M)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

namespace {

void BM_KdTreeBuild1M(benchmark::State& state) {
  const std::vector<Vector3d>& reference = reference_on_height_field();
  for (auto _ : state) {
    tactile::eval::NearestNeighbors tree(reference);
    benchmark::DoNotOptimize(tree);
  }
}
BENCHMARK(BM_KdTreeBuild1M)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_KdTreeQuery1M(benchmark::State& state) {
  static const tactile::eval::NearestNeighbors tree(reference_on_height_field());
  const std::vector<Vector3d>& compared = compared_near_height_field();
  for (auto _ : state) {
    auto r = tree.nearest(compared, std::numeric_limits<double>::infinity(), 1);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_KdTreeQuery1M)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_C2MPrepare(benchmark::State& state) {
  for (auto _ : state) {
    tactile::eval::C2MReference reference(height_field_mesh());
    benchmark::DoNotOptimize(reference);
  }
}
BENCHMARK(BM_C2MPrepare)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
