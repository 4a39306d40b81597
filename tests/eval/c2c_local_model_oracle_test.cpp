// C2C with a local model (and -MAX_DIST's clamping) against CloudCompare 2.11.3, run
// headless through shared/oracles/cloudcompare/cc_oracle.sh: `-C2C_DIST -MODEL LS KNN 6`
// must give the mean and population std of c2c_local_model_distances (LeastSquares, k = 6)
// within 1e-3 mm, and `-C2C_DIST -MAX_DIST d` those of MaxDistanceMode::Clamp.
// Coordinates are rounded to float first (CloudCompare stores float). Skips with a message
// when CloudCompare or the oracle script is absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tactile/eval/c2c_local_model.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/geom/mesh_io.hpp"

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const std::string kOracle = std::string(TACTILE_SHARED_DIR) + "/oracles/cloudcompare/cc_oracle.sh";
constexpr double kStatTolerance = 1e-3;  // mm, the tolerance on mean and std

double to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

double surface(double x, double y) { return 2.0 * std::sin(x / 10.0) * std::cos(y / 15.0); }

// Points uniformly in [0, 60]^2 on the surface, z offset by N(0, sigma), rounded to float.
std::vector<Vector3d> cloud(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 60.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vector3d> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    const double z = surface(x, y) + sigma * g(rng);
    points.emplace_back(to_float(x), to_float(y), to_float(z));
  }
  return points;
}

std::vector<double> read_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || line.rfind("//", 0) != 0) return {};
  std::istringstream header(line.substr(2));
  std::vector<std::string> names;
  for (std::string n; header >> n;) names.push_back(n);
  // By prefix: with a model CloudCompare names the column e.g.
  // C2C_absolute_distances[Least_Square_Plane][k=6].
  std::size_t column = names.size();
  for (std::size_t i = names.size(); i-- > 0;) {
    if (names[i].rfind(name, 0) == 0) column = i;
  }
  std::vector<double> values;
  if (column == names.size()) return values;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double v = 0;
    for (std::size_t i = 0; i <= column; ++i) row >> v;
    values.push_back(v);
  }
  return values;
}

class LocalModelOracle : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v CloudCompare >/dev/null 2>&1") != 0 || !fs::exists(kOracle)) {
      GTEST_SKIP() << "CloudCompare (Debian package cloudcompare) not on PATH or " << kOracle
                   << " absent: C2C local models not checked against CloudCompare";
    }
    dir_ = fs::temp_directory_path() / ("tactile_cc_local_model_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::future<int> oracle(const std::string& arguments, const std::string& log) const {
    const std::string command = "cd '" + dir_.string() + "' && bash '" + kOracle + "' " +
                                arguments + " >'" + log + "' 2>&1";
    return std::async(std::launch::async, [command] { return std::system(command.c_str()); });
  }
  fs::path dir_;
};

TEST_F(LocalModelOracle, LeastSquaresKnn6AndMaxDistMatchCloudCompare) {
  const std::vector<Vector3d> reference = cloud(20000, 0.0, 1);
  const std::vector<Vector3d> compared = cloud(4000, 0.15, 2);
  geom::PointCloud r, c;
  r.points = reference;
  c.points = compared;
  write_cloud_ply(path("ref.ply"), r);
  write_cloud_ply(path("cmp.ply"), c);
  const double max_distance = 0.2;
  std::future<int> ls = oracle("c2c ref.ply cmp.ply ls.asc -MODEL LS KNN 6", path("ls.log"));
  std::future<int> clamp = oracle("c2c ref.ply cmp.ply max.asc -MAX_DIST 0.2", path("max.log"));

  const NearestNeighbors tree(reference);
  LocalModelOptions lm;
  lm.model = LocalModel::LeastSquares;
  lm.neighbours = 6;
  DistanceField ours;
  c2c_local_model_distances(compared, tree, lm, C2COptions{}, ours);
  const DistanceStats mine = compute_stats(ours.c2c, ours.c2c_valid);

  EvaluationOptions o;
  o.c2m = o.hausdorff = o.thesis_octree = false;
  o.max_distance = max_distance;
  o.max_distance_mode = MaxDistanceMode::Clamp;
  Geometry rg, cg;
  rg.cloud = r;
  cg.cloud = c;
  const EvaluationResult clamped = evaluate(rg, cg, o);

  ASSERT_EQ(ls.get(), 0) << "see " << path("ls.log");
  ASSERT_EQ(clamp.get(), 0) << "see " << path("max.log");
  const DistanceStats theirs = compute_stats(read_column(path("ls.asc"), "C2C_absolute_distances"));
  ASSERT_EQ(theirs.count, compared.size());
  EXPECT_NEAR(mine.mean, theirs.mean, kStatTolerance);
  EXPECT_NEAR(mine.std, theirs.std, kStatTolerance);
  // The model matters here: plain C2C is clearly larger (the nearest-sample floor).
  DistanceField plain;
  c2c_distances(compared, tree, C2COptions{}, plain);
  EXPECT_GT(compute_stats(plain.c2c).mean, theirs.mean + 0.01);
  std::cout << "LS KNN 6: ours " << mine.mean << " ± " << mine.std << ", CloudCompare "
            << theirs.mean << " ± " << theirs.std << " mm; plain C2C "
            << compute_stats(plain.c2c).mean << " mm\n";

  const DistanceStats cc_max =
      compute_stats(read_column(path("max.asc"), "C2C_absolute_distances"));
  ASSERT_EQ(cc_max.count, compared.size());
  EXPECT_NEAR(clamped.find_stats("c2c")->mean, cc_max.mean, kStatTolerance);
  EXPECT_NEAR(clamped.find_stats("c2c")->std, cc_max.std, kStatTolerance);
  EXPECT_NEAR(cc_max.max, max_distance, 1e-6);
}

// A grid mesh of z = surface(x, y) + offset on [0, 60]^2, n x n vertices, float coordinates.
geom::Mesh grid_mesh(int n, double offset, double phase) {
  geom::Mesh m;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = 60.0 * i / (n - 1), y = 60.0 * j / (n - 1);
      m.vertices.emplace_back(to_float(x), to_float(y), to_float(surface(x + phase, y) + offset));
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      m.triangles.emplace_back(a, a + 1, a + n + 1);
      m.triangles.emplace_back(a, a + n + 1, a + n);
    }
  }
  return m;
}

// CloudCompare's log line "Mean distance = M / std deviation = S".
bool read_logged_stats(const std::string& log, double& mean, double& std) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find("Mean distance = ");
    if (at == std::string::npos) continue;
    return std::sscanf(line.c_str() + at, "Mean distance = %lf / std deviation = %lf", &mean,
                       &std) == 2;
  }
  return false;
}

// Mesh against mesh: CloudCompare measures the first loaded mesh by its vertices, as
// --compared-vertices does. Its log prints 6 decimals.
TEST_F(LocalModelOracle, ComparedMeshVerticesMatchCloudCompare) {
  const geom::Mesh reference = grid_mesh(41, 0.0, 0.0);
  const geom::Mesh compared = grid_mesh(23, 0.3, 1.7);
  geom::write_mesh(path("ref_mesh.ply"), reference);
  geom::write_mesh(path("cmp_mesh.ply"), compared);
  std::future<int> run = oracle("c2m cmp_mesh.ply ref_mesh.ply unused.asc", path("m.log"));
  EvaluationOptions o;
  o.c2c = o.hausdorff = o.thesis_octree = false;
  o.sign = SignRule::CloudCompare;
  o.compared_vertices = true;
  Geometry rg, cg;
  rg.mesh = reference;
  cg.mesh = compared;
  const EvaluationResult ours = evaluate(rg, cg, o);
  // The run itself fails at the end: -SAVE_CLOUDS finds no cloud to save (2.11.3 logs
  // "Will use the first mesh vertices as compared cloud" and the statistics first).
  run.get();
  double mean = 0, std = 0;
  ASSERT_TRUE(read_logged_stats(path("m.log"), mean, std)) << "see " << path("m.log");
  EXPECT_EQ(ours.compared_points.size(), compared.vertices.size());
  EXPECT_NEAR(ours.find_stats("c2m_signed")->mean, mean, kStatTolerance);
  EXPECT_NEAR(ours.find_stats("c2m_signed")->std, std, kStatTolerance);
}

}  // namespace
}  // namespace tactile::eval
