#include "tactile/eval/hausdorff.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cgal_hausdorff.hpp"
#include "distance_test_meshes.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;
using geom::Mesh;

TEST(Hausdorff, TwoCloudsByHand) {
  const std::vector<Vector3d> compared = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Vector3d> reference = {{0, 0, 0}, {0, 3, 0}};
  const HausdorffResult h = hausdorff_distance(compared, reference);
  EXPECT_DOUBLE_EQ(h.cmp_to_ref, 1.0);  // (1,0,0) -> (0,0,0)
  EXPECT_DOUBLE_EQ(h.ref_to_cmp, 3.0);  // (0,3,0) -> (0,0,0)
  EXPECT_DOUBLE_EQ(h.symmetric, 3.0);   // Eq 4.18
  EXPECT_DOUBLE_EQ(h.mean_cmp_to_ref, 0.5);
  EXPECT_DOUBLE_EQ(h.rms_cmp_to_ref, std::sqrt(0.5));
}

TEST(Hausdorff, CloudAboveAPlaneMesh) {
  // Compared: a grid 0.5 above the square [2, 8]^2; the mesh is [0, 10]^2, so its corner
  // (0, 0, 0) is the farthest reference point from the cloud: |(2, 2, 0.5)|.
  const Mesh plane = testing::plane_square(10.0);
  std::vector<Vector3d> compared;
  for (int i = 0; i <= 12; ++i) {
    for (int j = 0; j <= 12; ++j) compared.emplace_back(2 + 0.5 * i, 2 + 0.5 * j, 0.5);
  }
  const HausdorffResult h = hausdorff_distance(compared, plane, testing::grid_samples(plane, 20));
  EXPECT_NEAR(h.cmp_to_ref, 0.5, 1e-12);
  EXPECT_NEAR(h.mean_cmp_to_ref, 0.5, 1e-12);
  EXPECT_NEAR(h.rms_cmp_to_ref, 0.5, 1e-12);
  EXPECT_NEAR(h.ref_to_cmp, std::sqrt(8.25), 1e-12);  // the corner samples are exact
  EXPECT_DOUBLE_EQ(h.symmetric, h.ref_to_cmp);
}

// A bumped copy of a square patch: a tent whose apex is 1.5 above the middle of [0, 10]^2.
Mesh tent() {
  Mesh m = testing::plane_square(10.0);
  m.vertices.emplace_back(5, 5, 1.5);
  m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

// A tilted, shifted square that overlaps the tent partly.
Mesh tilted_square() {
  Mesh m;
  m.vertices = {{1, -1, 0.2}, {11, 0, -0.4}, {10.5, 9.5, 0.8}, {0, 10, 0.3}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(Hausdorff, MeshToMeshBySamplingAgreesWithCgalBoundedError) {
#ifndef TACTILE_HAVE_CGAL
  GTEST_SKIP() << "CGAL (libcgal-dev) not found at configure time: no independent reference";
#else
  const Mesh a = tent();
  const Mesh b = tilted_square();
  const int subdivision = 200;
  const std::vector<Vector3d> a_samples = testing::grid_samples(a, subdivision);
  const std::vector<Vector3d> b_samples = testing::grid_samples(b, subdivision);
  const HausdorffResult ours = hausdorff_distance(a, a_samples, b, b_samples);
  const double cgal_error = 1e-4;
  const double cgal_a_to_b = testing::cgal_directed_hausdorff(a, b, cgal_error);
  const double cgal_b_to_a = testing::cgal_directed_hausdorff(b, a, cgal_error);
  // Sampling under-estimates by at most the sampling radius (the distance to a surface is
  // 1-Lipschitz); CGAL is within its error bound.
  const double radius_a = testing::longest_edge(a) / subdivision;
  const double radius_b = testing::longest_edge(b) / subdivision;
  EXPECT_LE(std::abs(ours.cmp_to_ref - cgal_a_to_b), cgal_error + radius_a);
  EXPECT_LE(std::abs(ours.ref_to_cmp - cgal_b_to_a), cgal_error + radius_b);
  EXPECT_LE(ours.cmp_to_ref, cgal_a_to_b + cgal_error);  // samples never over-estimate
  EXPECT_LE(ours.ref_to_cmp, cgal_b_to_a + cgal_error);
  EXPECT_DOUBLE_EQ(ours.symmetric, std::max(ours.cmp_to_ref, ours.ref_to_cmp));
  EXPECT_GT(cgal_a_to_b, 0.5);  // the case is not trivial
#endif
}

TEST(Hausdorff, FromPrecomputedDistancesEqualsTheFullComputation) {
  const Mesh surface = tent();
  const std::vector<Vector3d> samples = testing::grid_samples(surface, 10);
  std::vector<Vector3d> compared = testing::random_points(400, 5.0, 33);
  for (Vector3d& p : compared) p += Vector3d(5, 5, 0);
  const HausdorffResult full = hausdorff_distance(compared, surface, samples);
  const C2MReference reference(surface);
  const HausdorffResult prepared = hausdorff_distance(compared, reference, samples);
  DistanceField field;
  c2m_distances(compared, reference, {}, field);
  const HausdorffResult from = hausdorff_from_distances(compared, field.c2m, {}, samples);
  for (const HausdorffResult& h : {prepared, from}) {
    EXPECT_EQ(h.cmp_to_ref, full.cmp_to_ref);
    EXPECT_EQ(h.ref_to_cmp, full.ref_to_cmp);
    EXPECT_EQ(h.mean_cmp_to_ref, full.mean_cmp_to_ref);
  }
  // A point left out by its valid flag leaves the maximum too.
  std::vector<std::uint8_t> valid(compared.size(), 1);
  const auto farthest = std::max_element(field.c2m.begin(), field.c2m.end()) - field.c2m.begin();
  valid[farthest] = 0;
  EXPECT_LT(hausdorff_from_distances(compared, field.c2m, valid, samples).cmp_to_ref,
            full.cmp_to_ref);
  EXPECT_THROW(hausdorff_from_distances(compared, {1.0}, {}, samples), InputError);
  EXPECT_THROW(hausdorff_from_distances(compared, field.c2m,
                                        std::vector<std::uint8_t>(compared.size(), 0), samples),
               InputError);
}

TEST(Hausdorff, RigidMotionKeepsTheDistances) {
  const std::vector<Vector3d> a = testing::random_points(500, 5.0, 31);
  const std::vector<Vector3d> b = testing::random_points(700, 6.0, 32);
  const Eigen::Isometry3d motion = testing::some_rigid_motion();
  const HausdorffResult before = hausdorff_distance(a, b);
  const HausdorffResult after =
      hausdorff_distance(testing::transformed(a, motion), testing::transformed(b, motion));
  EXPECT_NEAR(before.symmetric, after.symmetric, 1e-9);
  EXPECT_NEAR(before.mean_cmp_to_ref, after.mean_cmp_to_ref, 1e-9);
}

TEST(Hausdorff, EmptyInputThrowsInputError) {
  const std::vector<Vector3d> some = {{0, 0, 0}};
  EXPECT_THROW(hausdorff_distance({}, some), InputError);
  EXPECT_THROW(hausdorff_distance(some, std::vector<Vector3d>{}), InputError);
  EXPECT_THROW(hausdorff_distance(some, testing::plane_square(1.0), {}), InputError);
  EXPECT_THROW(hausdorff_distance(some, some, -1), InputError);
}

}  // namespace
}  // namespace tactile::eval
