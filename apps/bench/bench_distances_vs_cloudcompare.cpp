// Whole command, side by side with CloudCompare in the same run: read the files, compute,
// summarise, write the per-point result, on the 1M-point / 199,712-triangle workload of
// shared/oracles/cloudcompare/bench.sh (written once to a temporary folder as binary PLY,
// float coordinates so that both tools read the same numbers). libeval writes a binary
// PLY with the scalar fields; CloudCompare (cc_oracle.sh) its ASCII export. The
// CloudCompare benchmarks skip when the oracle script or CloudCompare is missing. Both
// sides run as separate processes (see kChildCommand).
// Run: tactile_bench --benchmark_filter=WholeCommand --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/geom/mesh_io.hpp"

#ifndef TACTILE_SHARED_DIR
#define TACTILE_SHARED_DIR ""
#endif

namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Vector3d to_float(const Vector3d& v) { return v.cast<float>().cast<double>(); }

// gen_testdata.py heightfield --n 317 (unit square, amplitude 0.05) and two 1M-point
// samples of it, the compared one with N(0, 0.001) offsets along the normals.
struct Workload {
  fs::path dir;
  std::string mesh, compared, reference;
  ~Workload() {
    std::error_code ignored;
    if (!dir.empty()) fs::remove_all(dir, ignored);
  }
};

std::vector<Vector3d> sample(const tactile::geom::Mesh& m, int count, double sigma, unsigned seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const Eigen::Vector3i& t : m.triangles) {
    total +=
        0.5 *
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> offset(0.0, sigma);
  std::vector<Vector3d> points;
  for (int k = 0; k < count; ++k) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), uniform(rng) * total);
    const std::size_t t = std::min<std::size_t>(it - cumulative.begin(), cumulative.size() - 1);
    double u = uniform(rng), v = uniform(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Vector3d& a = m.vertices[m.triangles[t][0]];
    const Vector3d& b = m.vertices[m.triangles[t][1]];
    const Vector3d& c = m.vertices[m.triangles[t][2]];
    points.push_back(
        to_float(a + u * (b - a) + v * (c - a) + offset(rng) * (b - a).cross(c - a).normalized()));
  }
  return points;
}

const Workload& workload() {
  static const Workload w = [] {
    Workload out;
    out.dir = fs::temp_directory_path() / ("tactile_bench_distances_" + std::to_string(getpid()));
    fs::create_directories(out.dir);
    const int n = 317;
    tactile::geom::Mesh mesh;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1);
        mesh.vertices.push_back(
            to_float(Vector3d(x, y, 0.05 * std::sin(4 * kPi * x) * std::cos(4 * kPi * y))));
      }
    }
    for (int j = 0; j + 1 < n; ++j) {
      for (int i = 0; i + 1 < n; ++i) {
        const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
        mesh.triangles.emplace_back(a, b, d);
        mesh.triangles.emplace_back(a, d, c);
      }
    }
    out.mesh = (out.dir / "hf200k.ply").string();
    out.compared = (out.dir / "cmp1M.ply").string();
    out.reference = (out.dir / "ref1M.ply").string();
    tactile::geom::write_mesh(out.mesh, mesh);
    tactile::geom::PointCloud cloud;
    cloud.points = sample(mesh, 1000000, 0.001, 11);
    tactile::eval::write_cloud_ply(out.compared, cloud);
    cloud.points = sample(mesh, 1000000, 0.0, 12);
    tactile::eval::write_cloud_ply(out.reference, cloud);
    return out;
  }();
  return w;
}

std::string oracle() {
  const std::string script = std::string(TACTILE_SHARED_DIR) + "/oracles/cloudcompare/cc_oracle.sh";
  if (!fs::exists(script) || std::system("command -v CloudCompare > /dev/null 2>&1") != 0) {
    return "";
  }
  return script;
}

// The libeval side of each command, as `tactile eval` would run it.
void c2m_command(const std::string& mesh_path, const std::string& cloud_path,
                 const std::string& out_path) {
  tactile::geom::PointCloud cloud = tactile::eval::read_cloud(cloud_path);
  const tactile::geom::Mesh mesh = tactile::geom::read_mesh(mesh_path);
  tactile::eval::C2MOptions options;
  options.sign = tactile::eval::SignRule::CloudCompare;
  tactile::eval::DistanceField field;
  tactile::eval::c2m_distances(cloud.points, mesh, options, field);
  const auto stats = tactile::eval::compute_stats(field.c2m_signed, field.c2m_valid);
  benchmark::DoNotOptimize(stats);
  cloud.scalars["c2m_signed"] = std::move(field.c2m_signed);
  tactile::eval::write_cloud_ply(out_path, cloud);
}

void c2c_command(const std::string& reference_path, const std::string& cloud_path,
                 const std::string& out_path) {
  tactile::geom::PointCloud cloud = tactile::eval::read_cloud(cloud_path);
  const tactile::geom::PointCloud reference = tactile::eval::read_cloud(reference_path);
  tactile::eval::DistanceField field;
  tactile::eval::c2c_distances(cloud.points, reference.points, {}, field);
  const auto stats = tactile::eval::compute_stats(field.c2c, field.c2c_valid);
  benchmark::DoNotOptimize(stats);
  for (int axis = 0; axis < 3; ++axis) {
    cloud.scalars[std::string("c2c_") + "xyz"[axis]] = tactile::eval::c2c_component(field, axis);
  }
  cloud.scalars["c2c"] = std::move(field.c2c);
  tactile::eval::write_cloud_ply(out_path, cloud);
}

// CloudCompare runs as a fresh process, whose memory is all new (expensive to fault in on
// these machines), so libeval's side runs as one too: this binary re-executed with
// TACTILE_BENCH_COMMAND="c2m|c2c REF CMP OUT" does that one command before main() and exits.
const bool kChildCommand = [] {
  const char* command = std::getenv("TACTILE_BENCH_COMMAND");
  if (!command) return false;
  char what[8], reference[4096], compared[4096], out[4096];
  if (std::sscanf(command, "%7s %4095s %4095s %4095s", what, reference, compared, out) != 4) {
    std::_Exit(2);
  }
  if (std::string(what) == "c2m") c2m_command(reference, compared, out);
  if (std::string(what) == "c2c") c2c_command(reference, compared, out);
  std::_Exit(0);
}();

void run_self(benchmark::State& state, const std::string& command) {
  // Resolved here: inside std::system's shell, /proc/self is the shell.
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string line = "TACTILE_BENCH_COMMAND='" + command + "' " + self;
  for (auto _ : state) {
    if (std::system(line.c_str()) != 0) state.SkipWithError("the child command failed");
  }
}

void BM_WholeCommand_C2M_libeval(benchmark::State& state) {
  const Workload& w = workload();
  run_self(state, "c2m " + w.mesh + " " + w.compared + " " + (w.dir / "ours_c2m.ply").string());
}
BENCHMARK(BM_WholeCommand_C2M_libeval)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WholeCommand_C2M_CloudCompare(benchmark::State& state) {
  const Workload& w = workload();
  const std::string script = oracle();
  if (script.empty()) {
    state.SkipWithError("CloudCompare or shared/oracles/cloudcompare/cc_oracle.sh missing");
    return;
  }
  const std::string command = script + " c2m " + w.mesh + " " + w.compared + " " +
                              (w.dir / "cc_c2m.asc").string() + " > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) state.SkipWithError("cc_oracle.sh c2m failed");
  }
}
BENCHMARK(BM_WholeCommand_C2M_CloudCompare)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_WholeCommand_C2C_libeval(benchmark::State& state) {
  const Workload& w = workload();
  run_self(state,
           "c2c " + w.reference + " " + w.compared + " " + (w.dir / "ours_c2c.ply").string());
}
BENCHMARK(BM_WholeCommand_C2C_libeval)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WholeCommand_C2C_CloudCompare(benchmark::State& state) {
  const Workload& w = workload();
  const std::string script = oracle();
  if (script.empty()) {
    state.SkipWithError("CloudCompare or shared/oracles/cloudcompare/cc_oracle.sh missing");
    return;
  }
  const std::string command = script + " c2c " + w.reference + " " + w.compared + " " +
                              (w.dir / "cc_c2c.asc").string() + " -SPLIT_XYZ > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) state.SkipWithError("cc_oracle.sh c2c failed");
  }
}
BENCHMARK(BM_WholeCommand_C2C_CloudCompare)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
