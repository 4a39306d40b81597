#include "tactile/eval/c2m.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "distance_test_meshes.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;
using geom::Mesh;
using geom::TriangleFeature;

DistanceField c2m(const std::vector<Vector3d>& points, const Mesh& mesh,
                  SignRule rule = SignRule::Robust, int threads = 0) {
  C2MOptions options;
  options.sign = rule;
  options.threads = threads;
  DistanceField field;
  c2m_distances(points, mesh, options, field);
  return field;
}

// Signed distance of p to the plane of each triangle; a convex closed mesh holds p iff
// all are negative. Truth for the sign tests on convex meshes.
bool inside_convex(const Mesh& mesh, const Vector3d& p) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vector3d n = geom::triangle_normal(mesh, t);
    if ((p - mesh.vertices[mesh.triangles[t][0]]).dot(n) >= 0) return false;
  }
  return true;
}

bool is_edge(TriangleFeature f) {
  return f == TriangleFeature::Edge0 || f == TriangleFeature::Edge1 || f == TriangleFeature::Edge2;
}

bool is_vertex(TriangleFeature f) {
  return f == TriangleFeature::Vertex0 || f == TriangleFeature::Vertex1 ||
         f == TriangleFeature::Vertex2;
}

// PseudoNormals::Never keeps neither the pseudo-normals nor a copy of the mesh (a 10M-point
// CloudCompare-signed run saves ~150 MB): the face-normal sign works, the robust one says
// why it cannot.
TEST(C2M, ReferenceWithoutPseudoNormalsSignsByFaceAndRefusesTheRobustSign) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
  m.triangles = {{0, 1, 2}};
  const C2MReference never(m, PseudoNormals::Never);
  C2MOptions o;
  o.sign = SignRule::CloudCompare;
  DistanceField f;
  c2m_distances({{1, 1, 2}, {1, 1, -3}}, never, o, f);
  EXPECT_EQ(f.c2m_signed, (std::vector<double>{2, -3}));
  o.sign = SignRule::Robust;
  EXPECT_THROW(c2m_distances({{1, 1, 2}}, never, o, f), Error);
  EXPECT_THROW(never.pseudo_normal(0, TriangleFeature::Face), Error);
}

TEST(C2M, OffsetsAlongAPlaneNormalAreExact) {
  const Mesh plane = testing::plane_square(10.0);
  std::vector<Vector3d> points;
  std::vector<double> offsets;
  const double steps[] = {-2.5, -0.1, -1e-6, 1e-6, 0.01, 0.3, 4.0};
  for (int i = 1; i < 10; ++i) {
    for (int j = 1; j < 10; ++j) {
      for (double d : steps) {
        points.emplace_back(i + 0.25, j, d);  // inside a face or on the diagonal (i == j)
        offsets.push_back(d);
      }
    }
  }
  for (SignRule rule : {SignRule::Robust, SignRule::CloudCompare}) {
    const DistanceField field = c2m(points, plane, rule);
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_NEAR(field.c2m[i], std::abs(offsets[i]), 1e-9);
      EXPECT_NEAR(field.c2m_signed[i], offsets[i], 1e-9);
      EXPECT_EQ(field.c2m_valid[i], 1);
    }
  }
}

TEST(C2M, OffsetsAlongASphereFacetNormalAreExact) {
  // Offsets from the faceted mesh, not the ideal sphere: along each facet's normal from its
  // centroid, the facet is the closest part of the (convex) mesh for these offsets.
  const Mesh sphere = testing::icosphere(50.0, 3);
  std::vector<Vector3d> points;
  std::vector<double> offsets;
  const double steps[] = {-0.3, -0.01, 0.01, 0.1, 2.0};
  for (std::size_t t = 0; t < sphere.triangle_count(); t += 7) {
    const Eigen::Vector3i& tri = sphere.triangles[t];
    const Vector3d centroid =
        (sphere.vertices[tri[0]] + sphere.vertices[tri[1]] + sphere.vertices[tri[2]]) / 3.0;
    for (double d : steps) {
      points.push_back(centroid + d * geom::triangle_normal(sphere, t));
      offsets.push_back(d);
    }
  }
  for (SignRule rule : {SignRule::Robust, SignRule::CloudCompare}) {
    const DistanceField field = c2m(points, sphere, rule);
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_NEAR(field.c2m[i], std::abs(offsets[i]), 1e-9);
      EXPECT_NEAR(field.c2m_signed[i], offsets[i], 1e-9);
    }
  }
}

// The two rules differ next to a sharp convex edge: outside it, the closest point is on the
// edge, both ridge triangles are exactly as close (the edge point is computed exactly), and
// CloudCompare keeps the first, whose normal faces away from the point.
TEST(C2M, SignRulesDifferOutsideASharpEdgeAndVertex) {
  const Mesh prism = testing::sharp_prism();
  const C2MReference reference(prism);
  const Vector3d n_low = reference.face_normal(0);   // ridge triangle of the y < 0 side
  const Vector3d n_high = reference.face_normal(2);  // ridge triangle of the y > 0 side
  const Vector3d n_cap = reference.face_normal(6);   // end cap x = 0
  ASSERT_NEAR(n_low.dot(n_high), -0.5, 1e-12);
  const double eps = 0.5;
  struct Case {
    Vector3d point;
    bool edge;
  };
  const Case cases[] = {
      {Vector3d(5, 0, 0) + eps * (0.1 * n_low + n_high), true},                   // ridge edge
      {Vector3d(0, 0, 0) + eps * (0.05 * n_low + n_high + 0.05 * n_cap), false},  // corner
  };
  for (const Case& c : cases) {
    ASSERT_FALSE(inside_convex(prism, c.point));
    const geom::ClosestPoint closest = reference.query().closest_point(c.point);
    EXPECT_EQ(closest.triangle, 0);  // exact tie, lowest index kept
    EXPECT_TRUE(c.edge ? is_edge(closest.feature) : is_vertex(closest.feature));
    const double distance = (c.point - closest.point).norm();
    EXPECT_LT(reference.signed_distance(c.point, closest, SignRule::CloudCompare), 0.0);
    EXPECT_DOUBLE_EQ(reference.signed_distance(c.point, closest, SignRule::Robust), distance);

    const DistanceField robust = c2m({c.point}, prism, SignRule::Robust);
    const DistanceField cloudcompare = c2m({c.point}, prism, SignRule::CloudCompare);
    EXPECT_GT(robust.c2m_signed[0], 0.0);
    EXPECT_LT(cloudcompare.c2m_signed[0], 0.0);
    EXPECT_EQ(robust.c2m[0], cloudcompare.c2m[0]);
  }
}

// On a cube the face normals are orthogonal, so the first triangle at an edge or vertex
// never faces away from an outside point: there both rules agree (and are right).
TEST(C2M, SignRulesAgreeAroundTheEdgesAndVerticesOfACube) {
  const Mesh box = testing::cube(10.0);
  std::vector<Vector3d> points;
  for (int x = -1; x <= 11; ++x) {
    for (int y = -1; y <= 11; ++y) {
      for (int z : {-1, 0, 10, 11}) points.emplace_back(x + 0.01, y - 0.02, z + 0.03);
    }
  }
  const DistanceField robust = c2m(points, box, SignRule::Robust);
  const DistanceField cloudcompare = c2m(points, box, SignRule::CloudCompare);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double truth = inside_convex(box, points[i]) ? -1.0 : 1.0;
    EXPECT_EQ(std::copysign(1.0, robust.c2m_signed[i]), truth) << points[i].transpose();
    EXPECT_EQ(robust.c2m_signed[i], cloudcompare.c2m_signed[i]) << points[i].transpose();
  }
}

TEST(C2M, RobustSignIsRightEverywhereAroundASharpPrismCloudCompareIsNot) {
  const Mesh prism = testing::sharp_prism();
  std::vector<Vector3d> points;
  for (const Vector3d& p : testing::random_points(4000, 7.0, 21)) {
    points.push_back(p + Vector3d(5, 0, 4));
  }
  const DistanceField robust = c2m(points, prism, SignRule::Robust);
  const DistanceField cloudcompare = c2m(points, prism, SignRule::CloudCompare);
  int cloudcompare_wrong = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (robust.c2m[i] < 1e-6) continue;
    const double truth = inside_convex(prism, points[i]) ? -1.0 : 1.0;
    EXPECT_EQ(std::copysign(1.0, robust.c2m_signed[i]), truth) << points[i].transpose();
    cloudcompare_wrong += std::copysign(1.0, cloudcompare.c2m_signed[i]) != truth;
  }
  EXPECT_GT(cloudcompare_wrong, 0);
}

TEST(C2M, RobustSignIsRightNearTheVerticesAndEdgesOfASphere) {
  const Mesh sphere = testing::icosphere(20.0, 2);
  std::vector<Vector3d> points;
  for (const Vector3d& v : sphere.vertices) {
    for (double s : {0.98, 0.999, 1.001, 1.02}) points.push_back(s * v);
  }
  for (const Eigen::Vector3i& t : sphere.triangles) {
    const Vector3d mid = 0.5 * (sphere.vertices[t[0]] + sphere.vertices[t[1]]);
    for (double s : {0.99, 1.01}) points.push_back(s * mid);
  }
  const DistanceField field = c2m(points, sphere, SignRule::Robust);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double truth = inside_convex(sphere, points[i]) ? -1.0 : 1.0;
    EXPECT_EQ(std::copysign(1.0, field.c2m_signed[i]), truth) << points[i].transpose();
  }
}

TEST(C2M, PointOnTheSurfaceHasDistancePlusZero) {
  const Mesh plane = testing::plane_square(10.0);
  const DistanceField field =
      c2m({Vector3d(3, 4, 0), Vector3d(0, 0, 0), Vector3d(5, 5, 0)}, plane, SignRule::Robust);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(field.c2m[i], 0.0);
    EXPECT_EQ(field.c2m_signed[i], 0.0);
    EXPECT_FALSE(std::signbit(field.c2m_signed[i]));
  }
}

TEST(C2M, DegenerateAndDuplicateTrianglesGiveFiniteNormalsAndRightSigns) {
  Mesh plane = testing::plane_square(10.0);
  plane.vertices.emplace_back(5, 0, 0);    // 4: midpoint of the edge 0-1
  plane.vertices.emplace_back(10, 10, 0);  // 5: a second vertex at the position of 2
  plane.triangles.emplace_back(0, 4, 1);   // zero area (collinear)
  plane.triangles.emplace_back(2, 2, 3);   // zero area (repeated index)
  plane.triangles.emplace_back(0, 1, 2);   // duplicate of 0
  plane.triangles.emplace_back(0, 3, 5);   // flipped duplicate of 1, through another index
  const C2MReference reference(plane);
  for (int t = 0; t < static_cast<int>(plane.triangle_count()); ++t) {
    for (int f = 0; f < 7; ++f) {
      EXPECT_TRUE(reference.pseudo_normal(t, static_cast<TriangleFeature>(f)).allFinite());
    }
  }
  std::vector<Vector3d> points;
  for (double x : {0.0, 2.5, 5.0, 7.5, 10.0}) {
    for (double y : {0.0, 2.5, 5.0, 10.0}) {
      points.emplace_back(x, y, 0.5);
      points.emplace_back(x, y, -0.5);
    }
  }
  const DistanceField field = c2m(points, plane, SignRule::Robust);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_TRUE(std::isfinite(field.c2m_signed[i]));
    EXPECT_DOUBLE_EQ(field.c2m_signed[i], points[i].z()) << points[i].transpose();
  }
}

// Edge pseudo-normals are no longer stored per edge for the common cases (one or two
// contributing faces); every case must still give the normalised sum of the contributing
// faces' normals: a boundary edge, a manifold edge, a fin (three faces on one edge) and an
// edge whose only other triangle is degenerate.
TEST(C2M, EdgePseudoNormalsAreTheSumsOfTheirContributingFaces) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {4, 0, 0}, {2, 3, 0}, {2, -3, 0}, {2, 0, 3}, {2, 0, 0}, {5, 3, 1}};
  mesh.triangles = {
      {0, 1, 2},  // 0: +z
      {1, 0, 3},  // 1: +z, shares edge 0-1 with triangle 0
      {0, 1, 4},  // 2: a fin on the same edge 0-1
      {2, 1, 6},  // 3: shares edge 1-2 with triangle 0 only, tilted
      {0, 5, 1},  // 4: degenerate (collinear), alone on edges 0-5 and 5-1
  };
  const C2MReference reference(mesh);
  const auto face = [&](int t) { return reference.face_normal(t); };
  const auto expect_near = [](const Vector3d& got, const Vector3d& want, const char* what) {
    EXPECT_NEAR((got - want).norm(), 0.0, 1e-15) << what << ": " << got.transpose();
  };
  const Vector3d fin = (face(0) + face(1) + face(2)).normalized();
  expect_near(reference.pseudo_normal(0, TriangleFeature::Edge0), fin, "fin, from 0");
  expect_near(reference.pseudo_normal(1, TriangleFeature::Edge0), fin, "fin, from 1");
  expect_near(reference.pseudo_normal(2, TriangleFeature::Edge0), fin, "fin, from 2");
  const Vector3d shared = (face(0) + face(3)).normalized();
  expect_near(reference.pseudo_normal(0, TriangleFeature::Edge1), shared, "manifold, from 0");
  expect_near(reference.pseudo_normal(3, TriangleFeature::Edge0), shared, "manifold, from 3");
  expect_near(reference.pseudo_normal(0, TriangleFeature::Edge2), face(0), "boundary");
  EXPECT_EQ(reference.face_normal(4), Vector3d::Zero());
  // The degenerate triangle's edges have no contributing face: the fallback is the sum of
  // the two vertex pseudo-normals.
  const Vector3d ends = (reference.pseudo_normal(4, TriangleFeature::Vertex0) +
                         reference.pseudo_normal(4, TriangleFeature::Vertex1))
                            .normalized();
  expect_near(reference.pseudo_normal(4, TriangleFeature::Edge0), ends, "degenerate");
}

TEST(C2M, TriangleSoupGetsTheSamePseudoNormalsAsTheIndexedMesh) {
  const Mesh sphere = testing::icosphere(20.0, 2);
  std::vector<Vector3d> points;
  for (const Vector3d& v : sphere.vertices) {
    points.push_back(1.01 * v);
    points.push_back(0.99 * v);
  }
  const DistanceField indexed = c2m(points, sphere);
  const DistanceField soup = c2m(points, testing::unwelded(sphere));
  EXPECT_EQ(indexed.c2m, soup.c2m);
  EXPECT_EQ(indexed.c2m_signed, soup.c2m_signed);
}

TEST(C2M, PointsBeyondMaxDistanceAreReportedApartNotClamped) {
  const Mesh plane = testing::plane_square(10.0);
  C2MOptions options;
  options.max_distance = 2.0;
  DistanceField field;
  c2m_distances({Vector3d(1, 1, 1), Vector3d(1, 1, -2), Vector3d(1, 1, 3)}, plane, options, field);
  EXPECT_EQ(field.c2m_valid, (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(field.c2m_signed[1], -2.0);
  EXPECT_EQ(field.c2m[2], 0.0);
  EXPECT_EQ(field.c2m_signed[2], 0.0);
}

TEST(C2M, ParallelEqualsSerialBitForBit) {
  const Mesh sphere = testing::icosphere(30.0, 4);
  const std::vector<Vector3d> points = testing::random_points(20000, 35.0, 22);
  const DistanceField serial = c2m(points, sphere, SignRule::Robust, 1);
  const DistanceField parallel = c2m(points, sphere, SignRule::Robust, 2);
  EXPECT_EQ(serial.c2m, parallel.c2m);
  EXPECT_EQ(serial.c2m_signed, parallel.c2m_signed);
}

TEST(C2M, RigidMotionOfBothSidesKeepsTheDistances) {
  const Mesh sphere = testing::icosphere(30.0, 3);
  const std::vector<Vector3d> points = testing::random_points(3000, 40.0, 23);
  const Eigen::Isometry3d motion = testing::some_rigid_motion();
  const DistanceField before = c2m(points, sphere);
  const DistanceField after =
      c2m(testing::transformed(points, motion), testing::transformed(sphere, motion));
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(before.c2m[i], after.c2m[i], 1e-9);
    EXPECT_NEAR(before.c2m_signed[i], after.c2m_signed[i], 1e-9);
  }
}

TEST(C2M, PreparedReferenceGivesTheSameField) {
  const Mesh sphere = testing::icosphere(30.0, 2);
  const std::vector<Vector3d> points = testing::random_points(500, 40.0, 24);
  const C2MReference reference(sphere);
  DistanceField prepared;
  c2m_distances(points, reference, {}, prepared);
  EXPECT_EQ(prepared.c2m_signed, c2m(points, sphere).c2m_signed);

  const C2MReference deferred(sphere, /*pseudo_normals=*/false);  // built on first use
  DistanceField later;
  c2m_distances(points, deferred, {}, later);
  EXPECT_EQ(later.c2m_signed, prepared.c2m_signed);
}

TEST(C2M, BadInputThrowsInputError) {
  const Mesh plane = testing::plane_square(1.0);
  DistanceField field;
  EXPECT_THROW(c2m_distances({}, plane, {}, field), InputError);
  EXPECT_THROW(c2m_distances({Vector3d(0, std::nan(""), 0)}, plane, {}, field), InputError);
  Mesh empty;
  empty.vertices = plane.vertices;
  EXPECT_THROW(c2m_distances({Vector3d::Zero()}, empty, {}, field), InputError);
  Mesh bad_vertex = plane;
  bad_vertex.vertices[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(C2MReference{bad_vertex}, InputError);
  C2MOptions negative;
  negative.max_distance = -1.0;
  EXPECT_THROW(c2m_distances({Vector3d::Zero()}, plane, negative, field), InputError);
  const C2MReference reference(plane);
  EXPECT_THROW(reference.pseudo_normal(2, TriangleFeature::Face), InputError);
}

}  // namespace
}  // namespace tactile::eval
