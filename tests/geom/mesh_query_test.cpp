#include "tactile/geom/mesh_query.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/geom/uv_sphere.hpp"

namespace tactile::geom {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

constexpr double kTol = 1e-12;
constexpr double kPi = 3.14159265358979323846;

// Unit cube [0,1]^3, outward-oriented, 12 triangles.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Square grid of n x n cells over [-10, 10]^2 lying on the plane z = height(x, y).
template <typename Height>
Mesh plane_grid(int n, Height height) {
  Mesh m;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = -10 + 20.0 * i / n, y = -10 + 20.0 * j / n;
      m.vertices.emplace_back(x, y, height(x, y));
    }
  }
  auto at = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return m;
}

// Brute force over all triangles with the same tie rule (lowest index wins).
ClosestPoint brute_force_closest(const Mesh& mesh, const Vector3d& p) {
  double best_d2 = std::numeric_limits<double>::infinity();
  ClosestPoint best;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vector3i& tri = mesh.triangles[t];
    const TrianglePoint q = closest_point_on_triangle(p, mesh.vertices[tri[0]],
                                                      mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    const double d2 = (p - q.point).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.distance = std::sqrt(d2);
      best.point = q.point;
      best.triangle = static_cast<int>(t);
      best.feature = q.feature;
      best.barycentric = q.barycentric;
    }
  }
  return best;
}

void expect_identical(const ClosestPoint& a, const ClosestPoint& b) {
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.triangle, b.triangle);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.feature, b.feature);
  EXPECT_EQ(a.barycentric, b.barycentric);
}

std::vector<Vector3d> random_points(int count, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(lo, hi);
  std::vector<Vector3d> points;
  for (int i = 0; i < count; ++i) points.emplace_back(coord(rng), coord(rng), coord(rng));
  return points;
}

// Lowest-index triangle using all of `vertices`, and the feature they form in it.
std::pair<int, TriangleFeature> lowest_triangle_with(const Mesh& mesh, std::vector<int> ids) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    int local[2] = {-1, -1};
    bool all = true;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      int found = -1;
      for (int c = 0; c < 3; ++c) {
        if (mesh.triangles[t][c] == ids[k]) found = c;
      }
      if (found < 0) all = false;
      local[k] = found;
    }
    if (!all) continue;
    if (ids.size() == 1) {
      return {static_cast<int>(t),
              static_cast<TriangleFeature>(static_cast<int>(TriangleFeature::Vertex0) + local[0])};
    }
    const int lo = std::min(local[0], local[1]), hi = std::max(local[0], local[1]);
    const int edge = (lo == 0 && hi == 2) ? 2 : lo;  // edge k joins local k and k + 1
    return {static_cast<int>(t),
            static_cast<TriangleFeature>(static_cast<int>(TriangleFeature::Edge0) + edge)};
  }
  return {-1, TriangleFeature::Face};
}

// ---------------------------------------------------------------------------------------
// Closest points

TEST(MeshQueryClosestPoint, CubeMatchesBruteForceExactly) {
  const Mesh cube = unit_cube();
  const MeshQuery query(cube);
  for (const Vector3d& p : random_points(1000, -1.0, 2.0, 11)) {
    expect_identical(query.closest_point(p), brute_force_closest(cube, p));
  }
}

TEST(MeshQueryClosestPoint, SphereMatchesBruteForceExactly) {
  const Mesh sphere = uv_sphere(10.0, 48, 24);
  const MeshQuery query(sphere);
  for (const Vector3d& p : random_points(1000, -20.0, 20.0, 12)) {
    expect_identical(query.closest_point(p), brute_force_closest(sphere, p));
  }
  // Points within float rounding of the surface, where culling is tightest.
  std::mt19937 rng(13);
  std::uniform_int_distribution<std::size_t> vertex(0, sphere.vertices.size() - 1);
  std::uniform_real_distribution<double> tiny(-1e-6, 1e-6);
  for (int i = 0; i < 500; ++i) {
    const Vector3d p = sphere.vertices[vertex(rng)] + Vector3d(tiny(rng), tiny(rng), tiny(rng));
    expect_identical(query.closest_point(p), brute_force_closest(sphere, p));
  }
}

TEST(MeshQueryClosestPoint, FarAwayPointMatchesBruteForce) {
  const Mesh sphere = uv_sphere(10.0, 16, 8);
  const MeshQuery query(sphere);
  const Vector3d p(1234.5, -3000.25, 777.0);
  expect_identical(query.closest_point(p), brute_force_closest(sphere, p));
}

TEST(MeshQueryClosestPoint, AnalyticDistancesAboveAFace) {
  const MeshQuery query(unit_cube());
  const ClosestPoint above = query.closest_point(Vector3d(0.25, 0.5, 3));
  EXPECT_EQ(above.distance, 2.0);
  EXPECT_EQ(above.point, Vector3d(0.25, 0.5, 1));
  EXPECT_EQ(above.feature, TriangleFeature::Face);
  const ClosestPoint inside = query.closest_point(Vector3d(0.3, 0.7, 0.9));
  EXPECT_NEAR(inside.distance, 0.1, kTol);
  EXPECT_NEAR((inside.point - Vector3d(0.3, 0.7, 1.0)).norm(), 0.0, kTol);
  const ClosestPoint corner = query.closest_point(Vector3d(2, 3, -1));
  EXPECT_NEAR(corner.distance, std::sqrt(1.0 + 4.0 + 1.0), kTol);
  EXPECT_EQ(corner.point, Vector3d(1, 1, 0));
}

TEST(MeshQueryClosestPoint, PointOnVertexReportsVertexOfLowestTriangle) {
  const Mesh cube = unit_cube();
  const MeshQuery query(cube);
  for (int v = 0; v < 8; ++v) {
    const ClosestPoint r = query.closest_point(cube.vertices[v]);
    const auto [triangle, feature] = lowest_triangle_with(cube, {v});
    EXPECT_EQ(r.distance, 0.0) << v;
    EXPECT_EQ(r.triangle, triangle) << v;
    EXPECT_EQ(r.feature, feature) << v << " got " << to_string(r.feature);
  }
}

TEST(MeshQueryClosestPoint, PointOnOrOutsideEdgeReportsEdgeOfLowestTriangle) {
  const Mesh cube = unit_cube();
  const MeshQuery query(cube);
  const auto [triangle, feature] = lowest_triangle_with(cube, {0, 1});  // edge x in [0,1]
  ASSERT_EQ(triangle, 0);
  const ClosestPoint on = query.closest_point(Vector3d(0.5, 0, 0));
  EXPECT_EQ(on.distance, 0.0);
  EXPECT_EQ(on.triangle, triangle);
  EXPECT_EQ(on.feature, feature);
  const ClosestPoint off = query.closest_point(Vector3d(0.5, -1, -1));
  EXPECT_EQ(off.distance, std::sqrt(2.0));
  EXPECT_EQ(off.point, Vector3d(0.5, 0, 0));
  EXPECT_EQ(off.triangle, triangle);
  EXPECT_EQ(off.feature, feature);
}

TEST(MeshQueryClosestPoint, MaxDistanceCullsInclusively) {
  const MeshQuery query(unit_cube());
  const Vector3d p(0.5, 0.5, 3);  // exactly 2 above the top face
  const ClosestPoint none = query.closest_point(p, 1.5);
  EXPECT_TRUE(std::isinf(none.distance));
  EXPECT_EQ(none.triangle, -1);
  EXPECT_FALSE(none.point.allFinite());
  EXPECT_EQ(query.closest_point(p, 2.0).distance, 2.0);
  EXPECT_EQ(query.closest_point(p, 2.5).distance, 2.0);
  EXPECT_EQ(query.closest_point(Vector3d(0.5, 0.5, 1), 0.0).distance, 0.0);
}

TEST(MeshQueryClosestPoint, ParallelResultsEqualSerialBitForBit) {
  const Mesh sphere = uv_sphere(10.0, 64, 32);
  const MeshQuery query(sphere);
  const std::vector<Vector3d> points = random_points(5000, -15.0, 15.0, 14);
  const std::vector<ClosestPoint> one = query.closest_points(points, 8.0, 1);
  const std::vector<ClosestPoint> two = query.closest_points(points, 8.0, 2);
  const std::vector<ClosestPoint> all = query.closest_points(points, 8.0);
  ASSERT_EQ(one.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ClosestPoint serial = query.closest_point(points[i], 8.0);
    if (serial.triangle < 0) {
      EXPECT_EQ(one[i].triangle, -1);
      EXPECT_EQ(two[i].triangle, -1);
      EXPECT_EQ(all[i].triangle, -1);
      continue;
    }
    expect_identical(one[i], serial);
    expect_identical(two[i], serial);
    expect_identical(all[i], serial);
  }
}

// The float screen of the closest-point index (triangle_block.hpp) on the triangles where
// float arithmetic is weakest: far from the origin, needles, a zero-area and a
// micrometre-sized triangle, duplicates (ties), beside an ordinary wavy grid; the batch
// (seeded by each previous answer) and single queries must both equal brute force.
TEST(MeshQueryClosestPoint, FloatScreenNeverLosesTheExactAnswer) {
  for (const double offset : {0.0, 1e5}) {
    Mesh mesh =
        plane_grid(24, [](double x, double y) { return 2 * std::sin(x / 3) * std::cos(y / 4); });
    const auto add = [&](Vector3d a, Vector3d b, Vector3d c) {
      const int base = static_cast<int>(mesh.vertices.size());
      mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
      mesh.triangles.emplace_back(base, base + 1, base + 2);
    };
    add({-5, -5, 3}, {5, -5, 3}, {0, -5 + 1e-4, 3});   // needle, sine ~ 1e-5
    add({-5, 5, 3}, {5, 5, 3}, {0, 5 + 1e-9, 3});      // needle below the trust limit
    add({1, 1, 4}, {2, 2, 4}, {3, 3, 4});              // zero area
    add({0, 0, 2.5}, {1e-6, 0, 2.5}, {0, 1e-6, 2.5});  // a micrometre across
    mesh.triangles.push_back(mesh.triangles[100]);     // exact duplicates: ties
    mesh.triangles.push_back(mesh.triangles[7]);
    for (Vector3d& v : mesh.vertices) v += Vector3d::Constant(offset);
    const MeshQuery query(mesh);
    std::vector<Vector3d> points = random_points(3000, -11.0, 11.0, 21);
    for (Vector3d& p : points) {
      p.z() *= 0.4;
      p += Vector3d::Constant(offset);
    }
    const std::vector<ClosestPoint> batch = query.closest_points(points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const ClosestPoint expected = brute_force_closest(mesh, points[i]);
      expect_identical(batch[i], expected);
      expect_identical(query.closest_point(points[i]), expected);
    }
  }
}

TEST(MeshQueryClosestPoint, InvalidQueriesThrowInputError) {
  const MeshQuery query(unit_cube());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(query.closest_point(Vector3d(nan, 0, 0)), InputError);
  EXPECT_THROW(query.closest_point(Vector3d(1e19, 0, 0)), InputError);
  EXPECT_THROW(query.closest_point(Vector3d::Zero(), -1.0), InputError);
  EXPECT_THROW(query.closest_points({Vector3d::Zero()}, 1.0, -1), InputError);
  EXPECT_THROW(query.closest_points({Vector3d::Zero(), Vector3d(0, nan, 0)}), InputError);
}

// ---------------------------------------------------------------------------------------
// Rays

TEST(MeshQueryRay, VerticalRaysOntoPlaneGiveItsHeight) {
  const double c = 0.3;
  const MeshQuery query(plane_grid(20, [&](double, double) { return c; }));
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> xy(-9.9, 9.9);
  for (int i = 0; i < 500; ++i) {
    const Vector3d origin(xy(rng), xy(rng), 50.0);
    const RayHit hit = query.cast_ray(origin, Vector3d(0, 0, -1));
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.point.z(), c, kTol);
    EXPECT_EQ(hit.point.x(), origin.x());
    EXPECT_EQ(hit.point.y(), origin.y());
    EXPECT_NEAR(hit.distance, 50.0 - c, kTol);
    EXPECT_EQ(hit.normal, Vector3d(0, 0, 1));
  }
}

TEST(MeshQueryRay, VerticalRaysOntoTiltedPlaneGiveItsHeight) {
  auto height = [](double x, double y) { return 0.2 * x - 0.1 * y + 1.7; };
  const MeshQuery query(plane_grid(16, height));
  const Vector3d normal = Vector3d(-0.2, 0.1, 1).normalized();
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> xy(-9.9, 9.9);
  for (int i = 0; i < 500; ++i) {
    const Vector3d origin(xy(rng), xy(rng), 40.0);
    const RayHit hit = query.cast_ray(origin, Vector3d(0, 0, -2.5));  // not unit
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.point.z(), height(origin.x(), origin.y()), kTol);
    EXPECT_NEAR(hit.distance, 40.0 - height(origin.x(), origin.y()), kTol);
    EXPECT_NEAR((hit.normal - normal).norm(), 0.0, kTol);
  }
}

TEST(MeshQueryRay, RaysFromInsideCubeExitAtAnalyticDistance) {
  const MeshQuery query(unit_cube());
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> inside(0.05, 0.95);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 500; ++i) {
    const Vector3d o(inside(rng), inside(rng), inside(rng));
    const Vector3d d = Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    double t_exit = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (d[k] != 0) t_exit = std::min(t_exit, ((d[k] > 0 ? 1.0 : 0.0) - o[k]) / d[k]);
    }
    const RayHit hit = query.cast_ray(o, d);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance, t_exit, kTol);
    EXPECT_GT(hit.normal.dot(d), 0.0);  // outward normal seen from inside
    EXPECT_EQ(hit.normal.cwiseAbs().sum(), 1.0);
  }
}

TEST(MeshQueryRay, SphereHitsLieOnTheHitTriangleAndMatchBruteForce) {
  const Mesh sphere = uv_sphere(10.0, 48, 24);
  const MeshQuery query(sphere);
  std::mt19937 rng(24);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 300; ++i) {
    const Vector3d origin = 30.0 * Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vector3d target = 5.0 * Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vector3d d = (target - origin).normalized();
    const RayHit hit = query.cast_ray(origin, d);
    ASSERT_TRUE(hit.hit);
    const Vector3i& tri = sphere.triangles[hit.triangle];
    const Vector3d& v0 = sphere.vertices[tri[0]];
    const Vector3d& v1 = sphere.vertices[tri[1]];
    const Vector3d& v2 = sphere.vertices[tri[2]];
    EXPECT_NEAR(hit.normal.dot(hit.point - v0), 0.0, kTol);
    EXPECT_GE(hit.u, 0.0);
    EXPECT_GE(hit.v, 0.0);
    EXPECT_LE(hit.u + hit.v, 1.0);
    EXPECT_NEAR(((1 - hit.u - hit.v) * v0 + hit.u * v1 + hit.v * v2 - hit.point).norm(), 0.0,
                1e-11);
    EXPECT_LT(hit.normal.dot(d), 0.0);  // entering from outside
    EXPECT_LE(hit.point.norm(), 10.0 + kTol);
    EXPECT_GE(hit.point.norm(), 10.0 * std::cos(kPi / 24) * std::cos(kPi / 48) - kTol);
    // Brute force: nearest plane hit inside any triangle.
    double best = std::numeric_limits<double>::infinity();
    for (const Vector3i& t : sphere.triangles) {
      const Vector3d a = sphere.vertices[t[0]], b = sphere.vertices[t[1]],
                     c = sphere.vertices[t[2]];
      const Vector3d n = (b - a).cross(c - a);
      const double s = n.dot(a - origin) / n.dot(d);
      const Vector3d x = origin + s * d;
      const bool in = (b - a).cross(x - a).dot(n) >= 0 && (c - b).cross(x - b).dot(n) >= 0 &&
                      (a - c).cross(x - c).dot(n) >= 0;
      if (in && s >= 0) best = std::min(best, s);
    }
    EXPECT_NEAR(hit.distance, best, kTol);
  }
}

TEST(MeshQueryRay, RaysFromCentreThroughVerticesHitThoseVertices) {
  const Mesh sphere = uv_sphere(10.0, 24, 12);
  const MeshQuery query(sphere);
  for (std::size_t v = 0; v < sphere.vertices.size(); ++v) {
    const Vector3d& target = sphere.vertices[v];
    const RayHit hit = query.cast_ray(Vector3d::Zero(), target);
    ASSERT_TRUE(hit.hit) << v;
    EXPECT_NEAR(hit.distance, target.norm(), kTol) << v;
    EXPECT_NEAR((hit.point - target).norm(), 0.0, kTol) << v;
    EXPECT_GE(hit.u, 0.0) << v;
    EXPECT_GE(hit.v, 0.0) << v;
    EXPECT_LE(hit.u + hit.v, 1.0 + 1e-15) << v;
    const Vector3i& tri = sphere.triangles[hit.triangle];
    EXPECT_TRUE(tri[0] == int(v) || tri[1] == int(v) || tri[2] == int(v)) << v;
  }
}

TEST(MeshQueryRay, RayThroughSharedEdgeReportsLowestTriangle) {
  // A square split along its diagonal x + y = 1, in both triangle orders: a vertical ray
  // through the diagonal hits both triangles at the same double distance.
  Mesh square;
  square.vertices = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  square.triangles = {{0, 1, 2}, {1, 3, 2}};
  for (int order = 0; order < 2; ++order) {
    const MeshQuery query(square);
    for (const double x : {0.5, 0.25, 0.125, 0.875}) {
      const RayHit hit = query.cast_ray(Vector3d(x, 1 - x, 5), Vector3d(0, 0, -1));
      ASSERT_TRUE(hit.hit);
      EXPECT_EQ(hit.triangle, 0) << "order " << order << " x " << x;
      EXPECT_EQ(hit.distance, 4.0);
      EXPECT_EQ(hit.point, Vector3d(x, 1 - x, 1));
    }
    std::swap(square.triangles[0], square.triangles[1]);
  }
}

TEST(MeshQueryRay, MissAndMaxDistance) {
  const MeshQuery query(unit_cube());
  const RayHit away = query.cast_ray(Vector3d(0.5, 0.5, 5), Vector3d(0, 0, 1));
  EXPECT_FALSE(away.hit);
  EXPECT_EQ(away.triangle, -1);
  EXPECT_TRUE(std::isinf(away.distance));
  const Vector3d o(0.25, 0.5, 5), down(0, 0, -1);
  EXPECT_FALSE(query.cast_ray(o, down, 3.9).hit);
  EXPECT_TRUE(query.cast_ray(o, down, 4.0).hit);  // inclusive
  EXPECT_EQ(query.cast_ray(o, Vector3d(0, 0, -7)).distance, 4.0);
}

TEST(MeshQueryRay, BatchedRaysEqualSingleRaysBitForBit) {
  const Mesh sphere = uv_sphere(10.0, 32, 16);
  const MeshQuery query(sphere);
  std::vector<Vector3d> origins = random_points(2000, -15.0, 15.0, 25);
  std::vector<Vector3d> directions = random_points(2000, -1.0, 1.0, 26);
  const std::vector<RayHit> batch = query.cast_rays(origins, directions);
  ASSERT_EQ(batch.size(), origins.size());
  int hits = 0;
  for (std::size_t i = 0; i < origins.size(); ++i) {
    const RayHit single = query.cast_ray(origins[i], directions[i]);
    ASSERT_EQ(batch[i].hit, single.hit);
    if (!single.hit) continue;
    ++hits;
    EXPECT_EQ(batch[i].distance, single.distance);
    EXPECT_EQ(batch[i].point, single.point);
    EXPECT_EQ(batch[i].triangle, single.triangle);
    EXPECT_EQ(batch[i].u, single.u);
    EXPECT_EQ(batch[i].v, single.v);
    EXPECT_EQ(batch[i].normal, single.normal);
  }
  EXPECT_GT(hits, 500);
}

TEST(MeshQueryRay, InvalidRaysThrowInputError) {
  const MeshQuery query(unit_cube());
  EXPECT_THROW(query.cast_ray(Vector3d::Zero(), Vector3d::Zero()), InputError);
  EXPECT_THROW(query.cast_ray(Vector3d(NAN, 0, 0), Vector3d(1, 0, 0)), InputError);
  EXPECT_THROW(query.cast_ray(Vector3d::Zero(), Vector3d(1, 0, 0), -1.0), InputError);
  EXPECT_THROW(query.cast_rays({Vector3d::Zero()}, {}), InputError);
}

// ---------------------------------------------------------------------------------------
// Inside test

TEST(MeshQueryInside, CubeAgreesWithAnalyticTest) {
  const MeshQuery query(unit_cube());
  for (const Vector3d& p : random_points(2000, -0.5, 1.5, 31)) {
    const Vector3d gap = p.cwiseMin(Vector3d::Ones() - p);  // distance to the slabs' faces
    if (gap.cwiseAbs().minCoeff() < 1e-3) continue;
    const bool inside = (p.array() > 0).all() && (p.array() < 1).all();
    EXPECT_EQ(query.is_inside(p), inside) << p.transpose();
  }
}

TEST(MeshQueryInside, SphereInnerAndOuterShells) {
  const MeshQuery query(uv_sphere(10.0, 48, 24));
  std::mt19937 rng(32);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 500; ++i) {
    const Vector3d u = Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    EXPECT_TRUE(query.is_inside(9.5 * u)) << u.transpose();
    EXPECT_FALSE(query.is_inside(10.5 * u)) << u.transpose();
  }
  EXPECT_TRUE(query.is_inside(Vector3d::Zero()));
}

// ---------------------------------------------------------------------------------------
// Construction

TEST(MeshQueryConstruction, InvalidMeshesThrowInputErrorOnMesh) {
  auto expect_mesh_error = [](const Mesh& mesh) {
    try {
      const MeshQuery query(mesh);
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "mesh");
    }
  };
  expect_mesh_error(Mesh{});
  Mesh out_of_range = unit_cube();
  out_of_range.triangles[5][1] = 8;
  expect_mesh_error(out_of_range);
  Mesh negative = unit_cube();
  negative.triangles[0][0] = -1;
  expect_mesh_error(negative);
  Mesh nan_vertex = unit_cube();
  nan_vertex.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  expect_mesh_error(nan_vertex);
  Mesh inf_vertex = unit_cube();
  inf_vertex.vertices[7].z() = std::numeric_limits<double>::infinity();
  expect_mesh_error(inf_vertex);
}

TEST(MeshQueryConstruction, DegenerateTrianglesSurviveQueries) {
  Mesh mesh = unit_cube();
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(2, 0, 0);  // collinear triple
  mesh.vertices.emplace_back(3, 1, 0);
  mesh.vertices.emplace_back(4, 2, 0);
  mesh.vertices.emplace_back(0.5, 0.5, 2);  // repeated vertex
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base + 3, base + 3, base + 3);
  mesh.triangles.emplace_back(base, base + 2, base + 2);
  const MeshQuery query(mesh);
  for (const Vector3d& p : random_points(500, -1.0, 5.0, 41)) {
    expect_identical(query.closest_point(p), brute_force_closest(mesh, p));
  }
  const ClosestPoint at_repeated = query.closest_point(Vector3d(0.5, 0.5, 2.5));
  EXPECT_EQ(at_repeated.triangle, 13);
  EXPECT_EQ(at_repeated.distance, 0.5);
  // Rays through the degenerate triangles go on to the cube or miss.
  const RayHit through = query.cast_ray(Vector3d(0.5, 0.5, 3), Vector3d(0, 0, -1));
  ASSERT_TRUE(through.hit);
  EXPECT_EQ(through.distance, 2.0);
  EXPECT_FALSE(query.cast_ray(Vector3d(3, 1, 5), Vector3d(0, 0, -1)).hit);
}

TEST(MeshQueryConstruction, OnlyDegenerateTrianglesGiveSegmentDistances) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  mesh.triangles = {{0, 1, 2}};
  const MeshQuery query(mesh);
  EXPECT_FALSE(query.cast_ray(Vector3d(0.5, 0, 1), Vector3d(0, 0, -1)).hit);
  const ClosestPoint r = query.closest_point(Vector3d(1.5, 0, 3));
  EXPECT_EQ(r.distance, 3.0);
  EXPECT_EQ(r.triangle, 0);
}

TEST(MeshQueryConstruction, MovedQueryKeepsWorkingAndOwnsItsGeometry) {
  auto cube = std::make_unique<Mesh>(unit_cube());
  MeshQuery first(*cube);
  cube.reset();  // the query keeps its own copy
  MeshQuery second(std::move(first));
  EXPECT_EQ(second.triangle_count(), 12u);
  EXPECT_EQ(second.closest_point(Vector3d(0.5, 0.5, 3)).distance, 2.0);
}

}  // namespace
}  // namespace tactile::geom
