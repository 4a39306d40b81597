#include "tactile/eval/mesh_sampling.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "eval_test_support.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

// The unit square [0,1]^2 at z = 0 as an n x n grid of cells, two triangles each, normals +z.
geom::Mesh unit_square(int n) {
  geom::Mesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(double(i) / n, double(j) / n, 0.0);
  }
  const auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      mesh.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  }
  return mesh;
}

// A tetrahedron with faces of different areas, in mm, outward winding.
geom::Mesh tetrahedron() {
  geom::Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 6, 0}, {1, 2, 7}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return mesh;
}

using testing::reason_of;

SamplingOptions by_count(std::size_t count, std::uint64_t seed = 1) {
  SamplingOptions o;
  o.count = count;
  o.seed = seed;
  return o;
}

// Index of the triangle p lies on (plane distance and barycentric coordinates within
// `tol`), or -1.
int triangle_containing(const geom::Mesh& mesh, const Eigen::Vector3d& p, double tol) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d& a = mesh.vertices[mesh.triangles[t][0]];
    const Eigen::Vector3d e1 = mesh.vertices[mesh.triangles[t][1]] - a;
    const Eigen::Vector3d e2 = mesh.vertices[mesh.triangles[t][2]] - a;
    const Eigen::Vector3d n = e1.cross(e2).normalized();
    const Eigen::Vector3d d = p - a;
    if (std::abs(n.dot(d)) > tol) continue;
    // Solve d = u e1 + v e2 in the plane (least squares on the 3x2 system).
    Eigen::Matrix<double, 3, 2> m;
    m << e1, e2;
    const Eigen::Vector2d uv = m.colPivHouseholderQr().solve(d);
    if (uv.minCoeff() >= -tol && uv.sum() <= 1.0 + tol) return static_cast<int>(t);
  }
  return -1;
}

TEST(MeshSampling, Count_GivesExactlyThatManyPoints) {
  for (const std::size_t n : {1u, 7u, 1000u}) {
    const geom::PointCloud c = sample_mesh(tetrahedron(), by_count(n));
    EXPECT_EQ(c.size(), n);
    EXPECT_EQ(c.normals.size(), n);
  }
}

TEST(MeshSampling, SameSeedSamePoints_OtherSeedOtherPoints) {
  const geom::PointCloud a = sample_mesh(tetrahedron(), by_count(500, 42));
  const geom::PointCloud b = sample_mesh(tetrahedron(), by_count(500, 42));
  const geom::PointCloud c = sample_mesh(tetrahedron(), by_count(500, 43));
  EXPECT_EQ(a.points, b.points);
  std::size_t equal = 0;
  for (std::size_t i = 0; i < a.size(); ++i) equal += a.points[i] == c.points[i];
  EXPECT_EQ(equal, 0u);
}

TEST(MeshSampling, PointsAreBitExactAcrossPlatforms) {
  // std::mt19937_64 and the 53-bit conversion are fully specified, so these bits are
  // portable. They were checked against an independent Python implementation of
  // MT19937-64 and of the same formula (triangle by bisection on [0.5, 1.0], then Osada).
  geom::Mesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const geom::PointCloud c = sample_mesh(square, by_count(2, 7));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(0x1.b847a868e4486p-1, 0x1.f2da30280f4dap-1, 0.0));
  EXPECT_EQ(c.points[1], Eigen::Vector3d(0x1.6bad6abdf7106p-2, 0x1.80e1bb262d859p-2, 0.0));
}

TEST(MeshSampling, EveryPointLiesOnATriangleWithThatTrianglesNormal) {
  const geom::Mesh mesh = tetrahedron();
  const geom::PointCloud c = sample_mesh(mesh, by_count(2000, 5));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const int t = triangle_containing(mesh, c.points[i], 1e-12);
    ASSERT_GE(t, 0) << "point " << i << " is off the mesh";
    EXPECT_NEAR(c.normals[i].norm(), 1.0, 1e-15);
    EXPECT_TRUE(c.normals[i].isApprox(geom::triangle_normal(mesh, t), 1e-15)) << "point " << i;
  }
}

TEST(MeshSampling, Count_IsUniformOverArea_ChiSquare) {
  // 10 x 10 equal cells of the unit square, whose 18 triangles (a 3 x 3 grid) do not line
  // up with the cells, so that the test sees the distribution inside triangles too.
  constexpr int kCells = 10;
  constexpr std::size_t kPoints = 20000;
  const geom::PointCloud c = sample_mesh(unit_square(3), by_count(kPoints, 11));
  std::vector<double> counts(kCells * kCells, 0.0);
  for (const Eigen::Vector3d& p : c.points) {
    const int i = std::min(kCells - 1, static_cast<int>(p.x() * kCells));
    const int j = std::min(kCells - 1, static_cast<int>(p.y() * kCells));
    counts[j * kCells + i] += 1;
  }
  const double expected = double(kPoints) / (kCells * kCells);
  double chi2 = 0.0;
  for (const double n : counts) chi2 += (n - expected) * (n - expected) / expected;
  // 99 degrees of freedom: P(chi2 > 148.2) = 0.001. The sampler without the square root
  // (points crowded towards the first vertex) scores in the thousands here.
  EXPECT_LT(chi2, 148.2);
}

TEST(MeshSampling, Count_MeanOfUnitSquareIsOneHalf) {
  constexpr std::size_t kPoints = 40000;
  // Unequal triangles: one big pair and many small ones.
  geom::Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.5, 0, 0}, {0.5, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  const geom::Mesh right = unit_square(8);
  for (const Eigen::Vector3d& v : right.vertices) {
    mesh.vertices.emplace_back(0.5 + 0.5 * v.x(), v.y(), 0.0);
  }
  for (const Eigen::Vector3i& t : right.triangles) mesh.triangles.push_back(t.array() + 4);
  const geom::PointCloud c = sample_mesh(mesh, by_count(kPoints, 3));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : c.points) mean += p;
  mean /= double(kPoints);
  const double sigma = std::sqrt(1.0 / 12.0 / kPoints);  // of the mean of U(0, 1)
  EXPECT_NEAR(mean.x(), 0.5, 4 * sigma);
  EXPECT_NEAR(mean.y(), 0.5, 4 * sigma);
}

TEST(MeshSampling, Density_IntegerPerTriangleIsExact) {
  SamplingOptions o;
  o.density = 8.0;  // 2 x 2 cells: 8 triangles of area 1/8, one point each
  const geom::PointCloud c = sample_mesh(unit_square(2), o);
  EXPECT_EQ(c.size(), 8u);
}

TEST(MeshSampling, Density_CountIsAreaTimesDensityWithinNoise) {
  const geom::Mesh mesh = unit_square(10);  // 200 triangles of area 1/200 (mm^2)
  SamplingOptions o;
  o.density = 200.0 * 2.6;  // 2.6 points per triangle: 2, or 3 with probability 0.6
  const geom::PointCloud c = sample_mesh(mesh, o);
  // Mean 520; the count's std is sqrt(200 x 0.6 x 0.4) ~ 6.9.
  EXPECT_NEAR(double(c.size()), 520.0, 4 * 6.93);
  EXPECT_GE(c.size(), 400u);
  EXPECT_LE(c.size(), 600u);
  for (const Eigen::Vector3d& n : c.normals) EXPECT_EQ(n, Eigen::Vector3d(0, 0, 1));
}

TEST(MeshSampling, DegenerateTrianglesGetNoPoints) {
  geom::Mesh mesh = unit_square(1);
  mesh.vertices.push_back({100, 0, 0});
  mesh.vertices.push_back({200, 0, 0});
  mesh.vertices.push_back({300, 0, 0});
  mesh.triangles.insert(mesh.triangles.begin(), Eigen::Vector3i(4, 5, 6));
  mesh.triangles.push_back({4, 5, 6});
  SamplingOptions density;
  density.density = 500;
  for (const SamplingOptions& o : {by_count(3000), density}) {
    const geom::PointCloud c = sample_mesh(mesh, o);
    ASSERT_FALSE(c.empty());
    for (const Eigen::Vector3d& p : c.points) ASSERT_LE(p.x(), 1.0);
  }
}

TEST(MeshSampling, NormalsCanBeLeftOut) {
  SamplingOptions o = by_count(10);
  o.normals = false;
  EXPECT_FALSE(sample_mesh(tetrahedron(), o).has_normals());
}

TEST(MeshSampling, BadInputIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SamplingOptions both = by_count(10);
  both.density = 1;
  SamplingOptions negative;
  negative.density = -1;
  SamplingOptions huge;
  huge.density = 1e12;
  geom::Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  flat.triangles = {{0, 1, 2}};
  geom::Mesh with_nan = tetrahedron();
  with_nan.vertices[3].y() = nan;
  geom::Mesh bad_index = tetrahedron();
  bad_index.triangles[2][1] = 4;
  const std::pair<std::function<void()>, std::string> cases[] = {
      {[&] { sample_mesh(tetrahedron(), SamplingOptions{}); },
       "give exactly one of a point count and a density"},
      {[&] { sample_mesh(tetrahedron(), both); },
       "give exactly one of a point count and a density"},
      {[&] { sample_mesh(tetrahedron(), negative); },
       "the density must be finite and >= 0 (points per mm^2)"},
      {[&] { sample_mesh(geom::Mesh{}, by_count(1)); }, "the mesh has no triangles"},
      {[&] { sample_mesh(flat, by_count(1)); }, "every triangle is degenerate (zero total area)"},
      {[&] { sample_mesh(with_nan, by_count(1)); }, "vertex 3 has a non-finite coordinate"},
      {[&] { sample_mesh(bad_index, by_count(1)); }, "triangle 2 has a vertex index out of range"},
  };
  for (const auto& [call, reason] : cases) EXPECT_EQ(reason_of(call), reason);
  EXPECT_NE(reason_of([&] { sample_mesh(tetrahedron(), huge); }).find("more than 2^31"),
            std::string::npos);
}

}  // namespace
}  // namespace tactile::eval
