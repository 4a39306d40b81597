// ICP, 100k compared points against a 100k-point reference: tactile::eval::icp
// (point-to-point) side by side with pcl::IterativeClosestPoint in the same process, with
// the same data, the same start, the same iteration count and no early stop for either,
// so that both do the same work; the final RMS of both is measured the same way.
//
// Data: two independent, seeded, area-weighted samples of thesis surface 5 (200 x 160 mm
// egg crate solid), the compared one moved by 3 degrees and 2.7 mm. Both ICPs end on the
// sampling floor (~half the point spacing), so their final RMS must agree.
//
// Counters: tactile_ms, pcl_ms, speedup = pcl_ms / tactile_ms, tactile_rms_mm and
// pcl_rms_mm (RMS distance of every moved compared point to its nearest reference point,
// computed by one routine for both results).
// GCC 12 reports -Warray-bounds inside Eigen's SSE code as instantiated by PCL's
// registration templates (a false positive in third-party code).
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "tactile/eval/icp.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace {

using tactile::eval::IcpOptions;

constexpr std::size_t kPoints = 100000;
constexpr int kIterations = 30;

std::vector<Eigen::Vector3d> sample_points(const tactile::geom::Mesh& mesh, std::size_t count,
                                           std::uint64_t seed) {
  tactile::eval::SamplingOptions o;
  o.count = count;
  o.seed = seed;
  o.normals = false;
  return tactile::eval::sample_mesh(mesh, o).points;
}

struct Workload {
  tactile::geom::PointCloud reference;
  std::vector<Eigen::Vector3d> compared;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_reference{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_compared{new pcl::PointCloud<pcl::PointXYZ>};
};

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3d>& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3d& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  return cloud;
}

const Workload& workload() {
  static const Workload shared = [] {
    Workload w;
    const tactile::geom::Mesh mesh = tactile::geom::make_reference_surface("5");
    w.reference.points = sample_points(mesh, kPoints, 1);
    const Eigen::Matrix4d offset = tactile::eval::make_transform(
        Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized())
            .toRotationMatrix(),
        Eigen::Vector3d(2.0, -1.5, 1.0));
    w.compared = tactile::eval::transform_points(offset.inverse(), sample_points(mesh, kPoints, 2));
    w.pcl_reference = to_pcl(w.reference.points);
    w.pcl_compared = to_pcl(w.compared);
    return w;
  }();
  return shared;
}

// The same measure for both results: nearest-neighbour RMS over all compared points
// moved by m as given (PCL's float matrix included), through tactile's ICP with zero
// iterations (its evaluation pass only).
double final_rms(const Eigen::Matrix4d& m) {
  IcpOptions o;
  o.kind = IcpOptions::PointToPoint;
  o.max_iterations = 0;
  return tactile::eval::icp(tactile::eval::transform_points(m, workload().compared),
                            workload().reference, Eigen::Matrix4d::Identity(), o)
      .rms_mm;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Matrix4d run_tactile(IcpOptions::Kind kind, int threads) {
  IcpOptions o;
  o.kind = kind;
  o.max_iterations = kIterations;
  o.rms_decrease = 0.0;  // no early stop: exactly as many iterations as PCL below
  o.threads = threads;
  return tactile::eval::icp(workload().compared, workload().reference, Eigen::Matrix4d::Identity(),
                            o)
      .matrix;
}

Eigen::Matrix4d run_pcl() {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> reg;
  reg.setInputSource(workload().pcl_compared);
  reg.setInputTarget(workload().pcl_reference);
  reg.setMaximumIterations(kIterations);
  // No early stop either (PCL's defaults would stop on tiny transform changes).
  reg.setTransformationEpsilon(1e-30);
  reg.setTransformationRotationEpsilon(1.0);
  reg.setEuclideanFitnessEpsilon(-1.0);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  reg.align(aligned);
  return reg.getFinalTransformation().cast<double>();
}

// Both in one benchmark, alternating, so that they see the same machine load.
void BM_IcpPointToPoint_TactileVsPcl_100k(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  workload();
  double tactile_s = 0.0, pcl_s = 0.0;
  Eigen::Matrix4d ours = Eigen::Matrix4d::Identity(), theirs = Eigen::Matrix4d::Identity();
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    ours = run_tactile(IcpOptions::PointToPoint, threads);
    tactile_s += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    theirs = run_pcl();
    pcl_s += seconds_since(t0);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["tactile_ms"] = 1e3 * tactile_s / n;
  state.counters["pcl_ms"] = 1e3 * pcl_s / n;
  state.counters["speedup"] = pcl_s / tactile_s;
  state.counters["tactile_rms_mm"] = final_rms(ours);
  state.counters["pcl_rms_mm"] = final_rms(theirs);
  state.counters["initial_rms_mm"] = final_rms(Eigen::Matrix4d::Identity());
}
BENCHMARK(BM_IcpPointToPoint_TactileVsPcl_100k)
    ->Arg(0)  // all cores
    ->Arg(1)  // one thread, as PCL
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// Point-to-plane for reference (PCL's point-to-plane ICP is a different class; not
// compared here). Includes the normal estimation of the reference.
void BM_IcpPointToPlane_Tactile_100k(benchmark::State& state) {
  workload();
  Eigen::Matrix4d ours = Eigen::Matrix4d::Identity();
  for (auto _ : state) ours = run_tactile(IcpOptions::PointToPlane, 0);
  state.counters["tactile_rms_mm"] = final_rms(ours);
}
BENCHMARK(BM_IcpPointToPlane_Tactile_100k)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace
