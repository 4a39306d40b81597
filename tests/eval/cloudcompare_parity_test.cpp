// Parity of libeval's C2C and C2M distances with CloudCompare 2.11.3, run headless through
// shared/oracles/cloudcompare/cc_oracle.sh. Each test writes a reference and a compared
// data set, runs CloudCompare's C2M (signed, plus |d|) and C2C (split X/Y/Z) on them, reads
// its per-point ASCII export and compares, per point and as mean / population std, with
// c2m_distances (SignRule::CloudCompare) and c2c_distances. Results: doc/parity.md.
//
// Every coordinate is rounded to float before it is written or measured: CloudCompare
// stores coordinates as float, so both sides then measure exactly the same geometry and the
// differences left are CloudCompare's float distances and its 8-decimal export.
//
// Skips when CloudCompare or the oracle script is absent. The oracle calls of a test run
// concurrently (CloudCompare spends most of its ~2.5 s per call starting up, idle).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "distance_test_meshes.hpp"
#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/geom/closest_point_on_triangle.hpp"
#ifdef TACTILE_HAVE_SENSE
#include "tactile/sense/depth_image_io.hpp"
#endif
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using geom::Mesh;

const std::string kOracle = std::string(TACTILE_SHARED_DIR) + "/oracles/cloudcompare/cc_oracle.sh";
const std::string kSharedData = std::string(TACTILE_SHARED_DIR) + "/data";

// Tolerance of the issue for means and stds (mm).
constexpr double kStatTolerance = 1e-3;
// Per point: CloudCompare's float distances (relative 6e-8) and 8-decimal export.
constexpr double kPointTolerance = 1e-5;
// Distances below this are "on the surface": their sign is not compared.
constexpr double kSignEpsilon = 1e-6;

bool cloudcompare_available() {
  return std::system("command -v CloudCompare >/dev/null 2>&1") == 0 && fs::exists(kOracle);
}

// The nearest float to x, through a volatile float: GCC 12.2 at -O2/-O3 miscompiles the plain
// `v[0] = (float)v[0]; v[1] = (float)v[1];` (its SLP vectoriser drops the double -> float ->
// double round trip of the pair, see doc/parity.md), and Eigen's cast<float>() too.
double round_to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

Vector3d to_float(const Vector3d& p) {
  return Vector3d(round_to_float(p.x()), round_to_float(p.y()), round_to_float(p.z()));
}

std::vector<Vector3d> to_float(std::vector<Vector3d> points) {
  for (Vector3d& p : points) p = to_float(p);
  return points;
}

Mesh to_float(Mesh mesh) {
  mesh.vertices = to_float(std::move(mesh.vertices));
  mesh.normals.clear();
  return mesh;
}

// Area-weighted uniform samples of `mesh`, each moved by N(0, sigma) mm along a uniformly
// random direction (so points land on both sides of the surface and off its normals).
std::vector<Vector3d> noisy_samples(const Mesh& mesh, std::size_t count, double sigma,
                                    std::uint64_t seed) {
  SamplingOptions options;
  options.count = count;
  options.seed = seed;
  options.normals = false;
  std::vector<Vector3d> points = sample_mesh(mesh, options).points;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (Vector3d& p : points) {
    Vector3d direction(gauss(rng), gauss(rng), gauss(rng));
    direction.normalize();
    p += sigma * gauss(rng) * direction;
  }
  return to_float(std::move(points));
}

std::vector<Vector3d> samples(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  return noisy_samples(mesh, count, 0.0, seed);
}

// Height field like the oracle's gen_testdata.py, in mm: z = 5 sin(4 pi x / 100)
// cos(4 pi y / 100) on [0, 100]^2, an n x n grid, counter-clockwise from +z.
Mesh height_field(int n) {
  const double pi = 3.14159265358979323846;
  Mesh m;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = 100.0 * i / (n - 1), y = 100.0 * j / (n - 1);
      m.vertices.emplace_back(x, y, 5.0 * std::sin(4 * pi * x / 100) * std::cos(4 * pi * y / 100));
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

// One column set of a CloudCompare ASCII export ("//X Y Z name ..." header line).
struct AscTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  const std::vector<double>& column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error("no column " + name);
    return columns[it - names.begin()];
  }
};

AscTable read_asc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  AscTable table;
  std::string line;
  std::getline(in, line);
  if (line.rfind("//", 0) != 0) throw std::runtime_error("no header in " + path);
  std::istringstream header(line.substr(2));
  for (std::string name; header >> name;) table.names.push_back(name);
  table.columns.resize(table.names.size());
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (auto& column : table.columns) {
      double v;
      if (!(row >> v)) throw std::runtime_error("short row in " + path);
      column.push_back(v);
    }
  }
  return table;
}

// Population mean and std in double, two-pass (the values CloudCompare exported).
std::pair<double, double> mean_std(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / v.size();
  double sq = 0;
  for (double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / v.size())};
}

// One metric of one pair: ours against CloudCompare's.
struct MetricParity {
  std::string metric;
  std::size_t count = 0;
  double mean_ours = 0, mean_cc = 0, std_ours = 0, std_cc = 0;
  // CloudCompare's statistics with the excluded points given our values (equal to mean_cc,
  // std_cc when nothing is excluded): what remains once its tie breaks are undone.
  double mean_cc_ties_undone = 0, std_cc_ties_undone = 0;
  std::size_t excluded = 0;
  double max_point_difference = 0;  // over the points not in `excluded`
};

// `excluded` (empty or one flag per point) leaves points out of the per-point maximum only
// (the signed C2M of points where CloudCompare broke a distance tie differently).
MetricParity compare_metric(const std::string& metric, const std::vector<double>& ours,
                            const std::vector<double>& cc, const std::vector<bool>& excluded = {}) {
  MetricParity r;
  r.metric = metric;
  r.count = ours.size();
  const DistanceStats stats = compute_stats(ours);
  r.mean_ours = stats.mean;
  r.std_ours = stats.std;
  std::tie(r.mean_cc, r.std_cc) = mean_std(cc);
  std::vector<double> undone = cc;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (!excluded.empty() && excluded[i]) {
      undone[i] = ours[i];
      ++r.excluded;
      continue;
    }
    r.max_point_difference = std::max(r.max_point_difference, std::abs(ours[i] - cc[i]));
  }
  std::tie(r.mean_cc_ties_undone, r.std_cc_ties_undone) = mean_std(undone);
  return r;
}

void print(const std::string& pair, const MetricParity& r) {
  std::cout << std::scientific << std::setprecision(2) << "[parity] | " << pair << " | " << r.metric
            << " | " << r.count << " | " << std::fixed << std::setprecision(6) << r.mean_cc << " ± "
            << r.std_cc << " | " << std::scientific << std::setprecision(1)
            << std::abs(r.mean_ours - r.mean_cc) << " | " << std::abs(r.std_ours - r.std_cc)
            << " | " << r.max_point_difference << " |";
  if (r.excluded > 0) {
    std::cout << " " << r.excluded << " tie points left out of the per-point max; with their "
              << "ties undone |dmean| " << std::abs(r.mean_ours - r.mean_cc_ties_undone)
              << ", |dstd| " << std::abs(r.std_ours - r.std_cc_ties_undone);
  }
  std::cout << std::defaultfloat << "\n";
}

// Means and stds within 1e-3 mm: as CloudCompare printed them, or (raw = false, where the
// test documents that CloudCompare's tie breaks move the signed mean) once its tie breaks
// are undone. Per-point values within kPointTolerance.
void expect_stats_agree(const MetricParity& r, bool raw = true) {
  EXPECT_NEAR(r.mean_ours, r.mean_cc_ties_undone, kStatTolerance) << r.metric;
  EXPECT_NEAR(r.std_ours, r.std_cc_ties_undone, kStatTolerance) << r.metric;
  if (raw) {
    EXPECT_NEAR(r.mean_ours, r.mean_cc, kStatTolerance) << r.metric;
    EXPECT_NEAR(r.std_ours, r.std_cc, kStatTolerance) << r.metric;
  }
  EXPECT_LE(r.max_point_difference, kPointTolerance) << r.metric;
}

int sign_of(double d) { return std::abs(d) < kSignEpsilon ? 0 : (d > 0 ? 1 : -1); }

// True when some triangle as close to p as the closest one (up to CloudCompare's float
// distances: relative 1e-6) gives p the sign `sign` by CloudCompare's rule, i.e. when
// CloudCompare's sign is its rule applied to another triangle of a distance tie. Brute
// force over all triangles (used on the few points whose signs differ).
bool sign_of_a_tied_triangle(const Mesh& mesh, const Vector3d& p, int sign) {
  std::vector<std::pair<double, int>> candidates;  // (distance, sign by that triangle)
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const geom::TrianglePoint c = geom::closest_point_on_triangle(
        p, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]);
    const double d = (p - c.point).norm();
    nearest = std::min(nearest, d);
    candidates.emplace_back(d, (p - c.point).dot(geom::triangle_normal(mesh, t)) >= 0 ? 1 : -1);
  }
  for (const auto& [d, s] : candidates) {
    if (d <= nearest * (1 + 1e-6) + 1e-9 && s == sign) return true;
  }
  return false;
}

// How CloudCompare's C2M signs compare with our two rules.
struct SignParity {
  std::size_t points = 0;
  std::size_t cc_vs_cloudcompare_rule = 0;     // CC's sign != our CloudCompare rule's
  std::size_t explained_by_ties = 0;           // ... of which CC kept another tied triangle
  std::size_t cc_vs_robust = 0;                // CC's sign != our Robust rule's
  std::size_t rules_differ = 0;                // our two rules differ
  std::size_t rules_differ_inside_a_face = 0;  // ... where the closest point is in a face
  std::vector<bool> tie_broken_differently;    // per point
};

SignParity compare_signs(const Mesh& mesh, const std::vector<Vector3d>& compared,
                         const std::vector<double>& cc, const DistanceField& cloudcompare_rule,
                         const DistanceField& robust, const C2MReference& reference) {
  SignParity r;
  r.points = compared.size();
  r.tie_broken_differently.assign(compared.size(), false);
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const int theirs = sign_of(cc[i]);
    const int ours_cc = sign_of(cloudcompare_rule.c2m_signed[i]);
    const int ours_robust = sign_of(robust.c2m_signed[i]);
    r.cc_vs_robust += theirs != ours_robust;
    if (ours_cc != ours_robust) {
      ++r.rules_differ;
      const geom::ClosestPoint closest = reference.query().closest_point(compared[i]);
      r.rules_differ_inside_a_face += closest.feature == geom::TriangleFeature::Face;
    }
    if (theirs != ours_cc) {
      ++r.cc_vs_cloudcompare_rule;
      if (theirs != 0 && sign_of_a_tied_triangle(mesh, compared[i], theirs)) {
        ++r.explained_by_ties;
        r.tie_broken_differently[i] = true;
      }
    }
  }
  return r;
}

class CloudCompareParity : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!cloudcompare_available()) {
      GTEST_SKIP() << "CloudCompare (Debian package cloudcompare) not on PATH or " << kOracle
                   << " absent: parity with CloudCompare not checked";
    }
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->name());
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() /
           ("tactile_cc_parity_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs `cc_oracle.sh <arguments>` (log to <log>), asynchronously.
  std::future<int> oracle(const std::string& arguments, const std::string& log,
                          const std::string& env = "") const {
    const std::string command = "cd '" + dir_.string() + "' && " + env + " bash '" + kOracle +
                                "' " + arguments + " >'" + log + "' 2>&1";
    return std::async(std::launch::async, [command] { return std::system(command.c_str()); });
  }

  void write_cloud(const std::string& name, const std::vector<Vector3d>& points) const {
    geom::PointCloud cloud;
    cloud.points = points;
    write_cloud_ply(path(name), cloud);
  }

  // Checks that CloudCompare exported the compared points in our order.
  static void expect_same_order(const AscTable& table, const std::vector<Vector3d>& points) {
    ASSERT_EQ(table.column("X").size(), points.size());
    double worst = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vector3d cc(table.column("X")[i], table.column("Y")[i], table.column("Z")[i]);
      worst = std::max(worst, (cc - points[i]).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 1e-6) << "CloudCompare's export is not in the compared cloud's order";
  }

  struct PairResult {
    std::vector<MetricParity> metrics;  // c2m_signed, c2m, c2c, c2c_x, c2c_y, c2c_z
    SignParity signs;
  };

  // Runs both oracle commands on (mesh, compared) and (reference cloud, compared), computes
  // ours, compares. An empty mesh skips C2M; an empty reference cloud skips C2C.
  PairResult run_pair(const std::string& pair, const Mesh& mesh,
                      const std::vector<Vector3d>& reference_cloud,
                      const std::vector<Vector3d>& compared) {
    PairResult result;
    write_cloud("compared.ply", compared);
    std::future<int> c2m_run, c2c_run;
    if (!mesh.empty()) {
      geom::write_mesh(path("mesh.ply"), mesh);
      c2m_run = oracle("c2m mesh.ply compared.ply c2m.asc", "c2m.log", "UNSIGNED=1");
    }
    if (!reference_cloud.empty()) {
      write_cloud("reference.ply", reference_cloud);
      c2c_run = oracle("c2c reference.ply compared.ply c2c.asc -SPLIT_XYZ", "c2c.log");
    }

    // Ours, while CloudCompare runs.
    DistanceField cc_rule, robust, c2c;
    std::unique_ptr<C2MReference> reference;
    if (!mesh.empty()) {
      reference = std::make_unique<C2MReference>(mesh);
      C2MOptions options;
      options.sign = SignRule::CloudCompare;
      c2m_distances(compared, *reference, options, cc_rule);
      options.sign = SignRule::Robust;
      c2m_distances(compared, *reference, options, robust);
    }
    if (!reference_cloud.empty()) c2c_distances(compared, reference_cloud, {}, c2c);

    if (c2m_run.valid()) {
      EXPECT_EQ(c2m_run.get(), 0) << "CloudCompare C2M failed, see " << path("c2m.log");
      const AscTable table = read_asc(path("c2m.asc"));
      expect_same_order(table, compared);
      const std::vector<double>& signed_cc = table.column("C2M_signed_distances");
      const std::vector<double>& unsigned_cc = table.column("sqrt(pow2(C2M_signed_distances))");
      result.signs = compare_signs(mesh, compared, signed_cc, cc_rule, robust, *reference);
      result.metrics.push_back(compare_metric("c2m_signed", cc_rule.c2m_signed, signed_cc,
                                              result.signs.tie_broken_differently));
      result.metrics.push_back(compare_metric("c2m", cc_rule.c2m, unsigned_cc));
    }
    if (c2c_run.valid()) {
      EXPECT_EQ(c2c_run.get(), 0) << "CloudCompare C2C failed, see " << path("c2c.log");
      const AscTable table = read_asc(path("c2c.asc"));
      expect_same_order(table, compared);
      result.metrics.push_back(
          compare_metric("c2c", c2c.c2c, table.column("C2C_absolute_distances")));
      const char* axes[] = {"X", "Y", "Z"};
      for (int axis = 0; axis < 3; ++axis) {
        result.metrics.push_back(compare_metric(
            std::string("c2c_") + static_cast<char>('x' + axis), c2c_component(c2c, axis),
            table.column(std::string("C2C_absolute_distances_(") + axes[axis] + ")")));
      }
    }
    for (const MetricParity& r : result.metrics) print(pair, r);
    if (!mesh.empty()) {
      const SignParity& g = result.signs;
      std::cout << "[parity] " << pair << ": of " << g.points << " points, CloudCompare's sign "
                << "differs from our CloudCompare rule at " << g.cc_vs_cloudcompare_rule << " ("
                << g.explained_by_ties << " distance ties it broke differently), from Robust at "
                << g.cc_vs_robust << "; our two rules differ at " << g.rules_differ << "\n";
    }
    return result;
  }

  // The common expectations: statistics within 1e-3 mm; every per-point value within
  // kPointTolerance except the signed C2M of points where CloudCompare broke a distance tie
  // differently; CloudCompare's sign equal to our CloudCompare rule's everywhere else; our
  // two rules differing only where the closest point is on an edge or vertex.
  static void expect_parity(const PairResult& result, bool raw_statistics = true) {
    for (const MetricParity& r : result.metrics) expect_stats_agree(r, raw_statistics);
    EXPECT_EQ(result.signs.cc_vs_cloudcompare_rule, result.signs.explained_by_ties)
        << "CloudCompare signs that no tied triangle explains";
    EXPECT_EQ(result.signs.rules_differ_inside_a_face, 0u);
  }

  PairResult run_thesis_surface(const std::string& name) {
    geom::ReferenceSurfaceOptions options;
    options.resolution_mm = 2.0;
    const Mesh surface = to_float(geom::make_reference_surface(name, options));
    const int k = std::stoi(name);
    const std::vector<Vector3d> compared =
        noisy_samples(surface, 10000, 0.2 + 0.075 * (k - 1), 10 + k);
    return run_pair("surface " + name, surface, samples(surface, 20000, 110 + k), compared);
  }

  fs::path dir_;
};

// Closed icosphere (radius 30 mm, 5120 triangles). Convex with face normals 4 degrees
// apart: whichever of two equidistant triangles CloudCompare keeps, (p - closest) . n has
// the same sign, so the sign rules cannot differ here (a tie flips a sign only where the
// two normals are more than 90 degrees apart: n1 . n2 < 0).
TEST_F(CloudCompareParity, ClosedSphere) {
  const Mesh sphere = to_float(testing::icosphere(30.0, 4));
  const std::vector<Vector3d> compared = noisy_samples(sphere, 10000, 0.3, 1);
  const PairResult result = run_pair("sphere r30", sphere, samples(sphere, 20000, 2), compared);
  expect_parity(result);
  EXPECT_EQ(result.signs.rules_differ, 0u);
  EXPECT_EQ(result.signs.cc_vs_cloudcompare_rule, 0u);
}

// The principled difference: a closed prism with three sharp edges (60 degree wedges, face
// normals 120 degrees apart; testing::sharp_prism scaled x3). Outside such an edge the two
// faces are exactly as close, and the kept one may face away from the point: CloudCompare's
// rule then gives a point outside a negative distance. Which of the tied triangles
// CloudCompare keeps depends on its octree traversal (not on the triangle index, as our
// CloudCompare rule's does), so the test checks that every sign where CloudCompare and our
// CloudCompare rule disagree is a tie CloudCompare broke the other way, and that the Robust
// rule is right (inside/outside of the convex prism) at every point, CloudCompare's wrong
// signs included.
TEST_F(CloudCompareParity, SharpPrismSignTies) {
  Mesh prism = testing::sharp_prism();
  for (Vector3d& v : prism.vertices) v *= 3.0;
  prism = to_float(prism);
  const std::vector<Vector3d> compared = noisy_samples(prism, 5000, 0.5, 7);
  const PairResult result = run_pair("sharp prism", prism, {}, compared);
  // Each tie CloudCompare breaks the other way moves its signed mean by 2 |d| / n (here
  // about 1e-3 mm in all): compared with its tie breaks undone.
  expect_parity(result, /*raw_statistics=*/false);
  const AscTable table = read_asc(path("c2m.asc"));
  const std::vector<double>& cc = table.column("C2M_signed_distances");
  DistanceField robust;
  C2MOptions options;
  c2m_distances(compared, prism, options, robust);
  std::size_t cc_wrong = 0, robust_wrong = 0, cc_wrong_not_a_tie = 0;
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const Vector3d& p = compared[i];
    bool inside = true;  // convex: inside iff below every face plane
    for (std::size_t t = 0; t < prism.triangle_count(); ++t) {
      inside &=
          (p - prism.vertices[prism.triangles[t][0]]).dot(geom::triangle_normal(prism, t)) < 0;
    }
    const int truth = inside ? -1 : 1;
    if (sign_of(robust.c2m_signed[i]) != 0) robust_wrong += sign_of(robust.c2m_signed[i]) != truth;
    if (sign_of(cc[i]) != 0 && sign_of(cc[i]) != truth) {
      ++cc_wrong;
      cc_wrong_not_a_tie += !sign_of_a_tied_triangle(prism, p, sign_of(cc[i]));
    }
  }
  std::cout << "[parity] sharp prism: CloudCompare's sign is wrong at " << cc_wrong << " points ("
            << cc_wrong_not_a_tie << " not at a tie), Robust's at " << robust_wrong << "\n";
  EXPECT_GT(cc_wrong, 0u);  // the difference this test documents
  EXPECT_EQ(cc_wrong_not_a_tie, 0u);
  EXPECT_EQ(robust_wrong, 0u);
  EXPECT_EQ(result.signs.cc_vs_robust, cc_wrong);  // Robust departs exactly where CC is wrong
}

// Open height field (100 x 100 mm, 101 x 101 grid, 20,000 triangles), 0.4 mm noise.
TEST_F(CloudCompareParity, HeightField) {
  const Mesh field = to_float(height_field(101));
  const std::vector<Vector3d> compared = noisy_samples(field, 10000, 0.4, 3);
  expect_parity(run_pair("height field", field, samples(field, 20000, 4), compared));
}

// The five thesis surfaces (closed solids at 2 mm resolution: top, walls, base) against
// noisy copies, sigma 0.2 .. 0.5 mm.
TEST_F(CloudCompareParity, ThesisSurface1) { expect_parity(run_thesis_surface("1")); }
TEST_F(CloudCompareParity, ThesisSurface2) { expect_parity(run_thesis_surface("2")); }
TEST_F(CloudCompareParity, ThesisSurface3) { expect_parity(run_thesis_surface("3")); }
TEST_F(CloudCompareParity, ThesisSurface4) { expect_parity(run_thesis_surface("4")); }
TEST_F(CloudCompareParity, ThesisSurface5) { expect_parity(run_thesis_surface("5")); }

// A real Kinect frame (PCL's test capture, depth in mm): the mesh is its depth image
// triangulated on every 4th pixel (quads spanning a depth jump over 30 mm left out), the
// compared points are the pixels (4i + 1, 4j + 3) in between, the C2C reference the mesh
// vertices. Those pixels are at sqrt(2) pixels from one mesh vertex and farther from the
// others, so exact nearest-neighbour ties (which CloudCompare and we may break differently)
// do not arise from the grid's symmetry.
TEST_F(CloudCompareParity, RealKinectScanAgainstItsDepthMesh) {
  const std::string depth_path =
      kSharedData + "/kinect/pcl/frame_20121214T142255.814212_depth.tiff";
  if (!fs::exists(depth_path)) GTEST_SKIP() << depth_path << " absent (shared data)";
#ifndef TACTILE_HAVE_SENSE
  GTEST_SKIP() << "libsense (the depth image reader) is not part of this build";
#else
  // 16-bit TIFF in mm: one stored unit per mm, so the floats are the stored integers.
  const sense::DepthImage depth = sense::read_depth_image(depth_path);
  ASSERT_EQ(depth.width, 640);
  ASSERT_EQ(depth.height, 480);
  // Back-projection with the capture's intrinsics (fx = fy = 525, cx = 320, cy = 240).
  const auto point = [&](int u, int v) {
    const double z = depth.at(u, v);
    return to_float(Vector3d((u - 320.0) * z / 525.0, (v - 240.0) * z / 525.0, z));
  };
  const auto valid = [&](int u, int v) { return depth.at(u, v) != 0.0f; };
  const int step = 4, cols = (depth.width - 1) / step + 1, rows = (depth.height - 1) / step + 1;
  Mesh mesh;
  std::vector<int> index(cols * rows, -1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!valid(c * step, r * step)) continue;
      index[r * cols + c] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(point(c * step, r * step));
    }
  }
  const auto flat = [&](int a, int b, int c) {
    const double za = mesh.vertices[a].z(), zb = mesh.vertices[b].z(), zc = mesh.vertices[c].z();
    return std::max({za, zb, zc}) - std::min({za, zb, zc}) < 30.0;
  };
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const int a = index[r * cols + c], b = index[r * cols + c + 1];
      const int d = index[(r + 1) * cols + c], e = index[(r + 1) * cols + c + 1];
      if (a < 0 || b < 0 || d < 0 || e < 0 || !flat(a, b, e) || !flat(a, e, d)) continue;
      mesh.triangles.emplace_back(a, e, b);  // facing the camera (-z)
      mesh.triangles.emplace_back(a, d, e);
    }
  }
  std::vector<Vector3d> compared;
  for (int v = 3; v < depth.height; v += step) {
    for (int u = 1; u < depth.width; u += step) {
      if (valid(u, v)) compared.push_back(point(u, v));
    }
  }
  std::cout << "[parity] kinect: mesh " << mesh.vertices.size() << " vertices, "
            << mesh.triangle_count() << " triangles; " << compared.size() << " compared points\n";
  ASSERT_GT(mesh.triangle_count(), 10000u);
  expect_parity(run_pair("kinect frame", mesh, mesh.vertices, compared));
#endif
}

// Two real Stanford-bunny views (PCL's subsets, metres -> mm), C2C only: bun4 against bun0.
TEST_F(CloudCompareParity, RealBunnyViewsCloudToCloud) {
  const std::string reference_path = kSharedData + "/meshes/pcl/bun0.pcd";
  const std::string compared_path = kSharedData + "/meshes/pcl/bun4.pcd";
  if (!fs::exists(reference_path) || !fs::exists(compared_path)) {
    GTEST_SKIP() << reference_path << " or " << compared_path << " absent (shared data)";
  }
  CloudReadOptions mm;
  mm.scale = 1000.0;
  const std::vector<Vector3d> reference = to_float(read_cloud(reference_path, mm).points);
  const std::vector<Vector3d> compared = to_float(read_cloud(compared_path, mm).points);
  expect_parity(run_pair("bunny bun4 vs bun0", Mesh{}, reference, compared));
}

}  // namespace
}  // namespace tactile::eval
