#include "tactile/eval/octree_metrics.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "distance_test_meshes.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

// A regular 8 x 8 x 8 grid of spacing 1.25: at level 3 of the common cube every grid
// point sits in its own cell, at least 0.04 mm from the cell's faces.
std::vector<Vector3d> grid_8x8x8() {
  std::vector<Vector3d> points;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      for (int k = 0; k < 8; ++k)
        points.emplace_back(1.25 * (i + 0.5), 1.25 * (j + 0.5), 1.25 * (k + 0.5));
    }
  }
  return points;
}

TEST(ThesisOctree, ConstantOffsetGivesTheOffsetInEveryCell) {
  const std::vector<Vector3d> reference = grid_8x8x8();
  const Vector3d offset(0.001, -0.002, 0.0015);
  std::vector<Vector3d> compared;
  for (const Vector3d& p : reference) compared.push_back(p + offset);
  ThesisOctreeOptions options;
  options.level = 3;
  const ThesisOctreeMetrics m = thesis_octree_metrics(compared, reference, {}, options);
  EXPECT_EQ(m.level, 3);
  EXPECT_EQ(m.cells, 512u);
  EXPECT_EQ(m.compared_only_cells, 0u);
  EXPECT_EQ(m.reference_only_cells, 0u);
  // Every cell: H = |offset|, CC_i = b_i - a_i = -offset (Eq 4.20).
  EXPECT_NEAR((m.c2c_vector + offset).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.c2c, offset.norm(), 1e-12);
  EXPECT_NEAR(m.c2m_unsigned, offset.norm(), 1e-12);  // Eq 4.21
  EXPECT_EQ(m.c2m_signed, 0.0);                       // no normals given
}

TEST(ThesisOctree, TwoCellsByHand) {
  // Two clusters, far apart: at level 1 each fills one cell.
  const std::vector<Vector3d> compared = {{0, 0, 0}, {0.1, 0, 0}, {10, 10, 10}};
  const std::vector<Vector3d> reference = {{0, 0, 0.3}, {10, 10, 9.8}, {10, 10.4, 10}};
  const std::vector<Vector3d> normals = {{0, 0, 1}, {0, 0, 1}, {0, 1, 0}};
  ThesisOctreeOptions options;
  options.level = 1;
  const ThesisOctreeMetrics m = thesis_octree_metrics(compared, reference, normals, options);
  ASSERT_EQ(m.cells, 2u);
  // Cell 1: h(A, B) = |(0.1, 0, -0.3)| from a = (0.1, 0, 0) to b = (0, 0, 0.3) beats
  // h(B, A) = 0.3. Cell 2: h(B, A) = 0.4 from b = (10, 10.4, 10) beats h(A, B) = 0.2.
  const double h1 = std::sqrt(0.1), h2 = 0.4;
  const Vector3d cc = (Vector3d(-0.1, 0, 0.3) + Vector3d(0, 0.4, 0)) / 2;
  EXPECT_NEAR((m.c2c_vector - cc).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.c2c, std::sqrt(0.065), 1e-12);        // Eq 4.20
  EXPECT_NEAR(m.c2m_unsigned, (h1 + h2) / 2, 1e-12);  // Eq 4.21
  EXPECT_NEAR(m.c2m_signed, (h1 * Vector3d(0, 0, 1) + h2 * Vector3d(0, 1, 0)).norm() / 2,
              1e-12);  // Eq 4.22
}

TEST(ThesisOctree, CloudAboveAMeshByItsSamples) {
  // Samples of a square in z = 0 and the same points 0.2 above, plus one compared point
  // at z = 5 that fixes the cube (its cell holds no reference point). At level 4 no cell
  // face lies between z = 0 and z = 0.2, so every cell pairs each point with its copy.
  const geom::Mesh plane = testing::plane_square(10.0);
  const std::vector<Vector3d> samples = testing::grid_samples(plane, 20);
  std::vector<Vector3d> compared;
  for (const Vector3d& s : samples) compared.push_back(s + Vector3d(0, 0, 0.2));
  compared.emplace_back(5, 5, 5);
  ThesisOctreeOptions options;
  options.level = 4;
  const ThesisOctreeMetrics m = thesis_octree_metrics(compared, plane, samples, options);
  EXPECT_EQ(m.compared_only_cells, 1u);
  EXPECT_EQ(m.reference_only_cells, 0u);
  EXPECT_NEAR(m.c2c, 0.2, 1e-12);
  EXPECT_NEAR(m.c2m_unsigned, 0.2, 1e-12);
  EXPECT_NEAR(m.c2m_signed, 0.2, 1e-12);  // n_i = +z everywhere
  EXPECT_NEAR((m.c2m_signed_vector - Vector3d(0, 0, 0.2)).norm(), 0.0, 1e-12);

  // Eq 4.22 read literally has no sign: the same cloud 0.2 BELOW gives +0.2 too.
  std::vector<Vector3d> below;
  for (const Vector3d& s : samples) below.push_back(s - Vector3d(0, 0, 0.2));
  below.emplace_back(5, 5, -5);
  const ThesisOctreeMetrics under = thesis_octree_metrics(below, plane, samples, options);
  EXPECT_NEAR(under.c2m_signed, 0.2, 1e-12);
}

TEST(ThesisOctree, MeanVectorCancelsOnASphereWhileTheMeanValueDoesNot) {
  // A sphere's samples and the same points 1% farther out: every cell's H is about 0.2,
  // but the vectors point inward all around, so their mean (Eq 4.20) nearly vanishes.
  const geom::Mesh sphere = testing::icosphere(20.0, 3);
  const std::vector<Vector3d> reference = testing::grid_samples(sphere, 3);
  std::vector<Vector3d> compared;
  for (const Vector3d& p : reference) compared.push_back(1.01 * p);
  const ThesisOctreeMetrics m = thesis_octree_metrics(compared, reference, {});
  EXPECT_GT(m.cells, 100u);
  EXPECT_GT(m.c2m_unsigned, 0.15);
  EXPECT_LT(m.c2c, 0.1 * m.c2m_unsigned);
}

// CloudCompare's best-level model, recomputed independently with sets of cell tuples.
int best_level_by_sets(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  Vector3d lo = a[0], hi = a[0];
  for (const auto* set : {&a, &b}) {
    for (const Vector3d& p : *set) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double side = (hi - lo).maxCoeff() * 1.01;
  const Vector3d min = 0.5 * (lo + hi) - Vector3d::Constant(0.5 * side);
  const int max_level = std::min(a.size(), b.size()) < 16 ? 5 : 10;
  int best = 1;
  double best_time = std::numeric_limits<double>::infinity();
  for (int level = 1; level < max_level; ++level) {
    const double cell = side / (1 << level);
    const auto cells = [&](const std::vector<Vector3d>& points) {
      std::set<std::array<long, 3>> out;
      for (const Vector3d& p : points) {
        out.insert({static_cast<long>(std::floor((p.x() - min.x()) / cell)),
                    static_cast<long>(std::floor((p.y() - min.y()) / cell)),
                    static_cast<long>(std::floor((p.z() - min.z()) / cell))});
      }
      return out;
    };
    const auto ca = cells(a), cb = cells(b);
    std::size_t a_only = 0;
    for (const auto& c : ca) a_only += cb.count(c) == 0;
    const double time = double(a.size()) * double(b.size()) / double(cb.size()) * 0.001 + a_only;
    if (time < best_time) {
      best_time = time;
      best = level;
    }
  }
  return best;
}

TEST(ThesisOctree, DefaultLevelIsCloudComparesBestLevel) {
  const geom::Mesh sphere = testing::icosphere(20.0, 3);
  const std::vector<Vector3d> reference = testing::grid_samples(sphere, 4);
  const std::vector<Vector3d> compared = testing::random_points(3000, 20.0, 41);
  const int level = cloudcompare_best_level(compared, reference);
  EXPECT_EQ(level, best_level_by_sets(compared, reference));
  EXPECT_EQ(thesis_octree_metrics(compared, reference, {}).level, level);
  const std::vector<Vector3d> few = {{0, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(cloudcompare_best_level(few, few), best_level_by_sets(few, few));
}

TEST(ThesisOctree, ParallelEqualsSerial) {
  const std::vector<Vector3d> reference = testing::random_points(20000, 10.0, 42);
  const std::vector<Vector3d> compared = testing::random_points(15000, 10.0, 43);
  ThesisOctreeOptions options;
  options.threads = 1;
  const ThesisOctreeMetrics serial = thesis_octree_metrics(compared, reference, {}, options);
  options.threads = 2;
  const ThesisOctreeMetrics parallel = thesis_octree_metrics(compared, reference, {}, options);
  EXPECT_EQ(serial.c2c, parallel.c2c);
  EXPECT_EQ(serial.c2m_unsigned, parallel.c2m_unsigned);
  EXPECT_EQ(serial.cells, parallel.cells);
}

TEST(ThesisOctree, BadInputThrowsInputError) {
  const std::vector<Vector3d> some = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(thesis_octree_metrics({}, some, {}), InputError);
  EXPECT_THROW(thesis_octree_metrics(some, std::vector<Vector3d>{}, {}), InputError);
  EXPECT_THROW(thesis_octree_metrics(some, some, {Vector3d(0, 0, 1)}), InputError);
  EXPECT_THROW(thesis_octree_metrics({Vector3d(std::nan(""), 0, 0)}, some, {}), InputError);
  ThesisOctreeOptions bad_level;
  bad_level.level = 22;
  EXPECT_THROW(thesis_octree_metrics(some, some, {}, bad_level), InputError);
}

}  // namespace
}  // namespace tactile::eval
