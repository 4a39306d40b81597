#include "tactile/eval/c2c.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "distance_test_meshes.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;
using testing::random_points;

// Brute force under the documented order: (squared distance, index).
std::pair<std::size_t, double> brute_nearest(const std::vector<Vector3d>& reference,
                                             const Vector3d& q) {
  std::size_t best = 0;
  double best_d2 = (reference[0] - q).squaredNorm();
  for (std::size_t i = 1; i < reference.size(); ++i) {
    const double d2 = (reference[i] - q).squaredNorm();
    if (d2 < best_d2) {
      best = i;
      best_d2 = d2;
    }
  }
  return {best, best_d2};
}

// A clustered reference (points on a few planes plus noise) stresses the tree more than a
// uniform one.
std::vector<Vector3d> clustered_points(std::size_t count, unsigned seed) {
  std::vector<Vector3d> points = random_points(count, 10.0, seed);
  for (std::size_t i = 0; i < points.size(); i += 3) points[i].z() = std::round(points[i].z());
  return points;
}

TEST(NearestNeighbors, NearestEqualsBruteForce) {
  const std::vector<Vector3d> reference = clustered_points(3000, 1);
  const std::vector<Vector3d> queries = random_points(600, 12.0, 2);
  const NearestNeighbors tree(reference);
  const std::vector<NearestNeighbors::Neighbor> batched = tree.nearest(queries);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto [index, d2] = brute_nearest(reference, queries[i]);
    const NearestNeighbors::Neighbor one = tree.nearest(queries[i]);
    EXPECT_EQ(one.index, index);
    EXPECT_EQ(one.squared_distance, d2);
    EXPECT_EQ(batched[i].index, index);
    EXPECT_EQ(batched[i].squared_distance, d2);
  }
}

TEST(NearestNeighbors, SquaredDistancesEqualTheBatchedSearch) {
  const std::vector<Vector3d> reference = clustered_points(3000, 3);
  const std::vector<Vector3d> queries = random_points(700, 12.0, 4);
  const NearestNeighbors tree(reference);
  for (const double max_distance : {std::numeric_limits<double>::infinity(), 0.4}) {
    std::vector<Vector3d> matched_batch;
    const auto batched = tree.nearest(queries, max_distance, 2, &matched_batch);
    std::vector<double> d2;
    std::vector<Vector3d> matched;
    tree.nearest_squared_distances(queries, max_distance, 2, d2, matched);
    ASSERT_EQ(d2.size(), queries.size());
    ASSERT_EQ(matched.size(), queries.size());
    std::size_t none = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      EXPECT_EQ(d2[i], batched[i].squared_distance);  // inf where none: the same
      EXPECT_EQ(matched[i], matched_batch[i]);
      none += batched[i].index == NearestNeighbors::npos;
    }
    if (max_distance < 1.0) {
      EXPECT_GT(none, 0u);  // the limit was exercised
    }
  }
  std::vector<double> d2;
  std::vector<Vector3d> matched;
  EXPECT_THROW(tree.nearest_squared_distances({Vector3d::Zero()}, -1.0, 0, d2, matched),
               InputError);
}

TEST(NearestNeighbors, TiesPickTheLowestIndex) {
  // Many copies of the same points, and queries equidistant from several of them.
  std::vector<Vector3d> reference;
  for (int copy = 0; copy < 30; ++copy) {
    for (int x = 0; x < 5; ++x) reference.emplace_back(x, 0, 0);
  }
  const NearestNeighbors tree(reference);
  EXPECT_EQ(tree.nearest(Vector3d(3, 0, 0)).index, 3u);    // 3, 8, 13, ... coincide
  EXPECT_EQ(tree.nearest(Vector3d(2.5, 1, 0)).index, 2u);  // x = 2 and x = 3 tie
  EXPECT_EQ(tree.nearest(Vector3d(-1, 0, 0)).index, 0u);
  const auto batched = tree.nearest(std::vector<Vector3d>{{1.5, 0, 7}, {4, 0, 0}});
  EXPECT_EQ(batched[0].index, 1u);
  EXPECT_EQ(batched[1].index, 4u);
}

TEST(NearestNeighbors, KnnAndRadiusSearchEqualBruteForce) {
  const std::vector<Vector3d> reference = clustered_points(2000, 3);
  const NearestNeighbors tree(reference);
  for (const Vector3d& q : random_points(50, 10.0, 4)) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      all.emplace_back((reference[i] - q).squaredNorm(), i);
    }
    std::sort(all.begin(), all.end());
    const auto knn = tree.knn(q, 12);
    ASSERT_EQ(knn.size(), 12u);
    for (std::size_t k = 0; k < knn.size(); ++k) {
      EXPECT_EQ(knn[k].index, all[k].second);
      EXPECT_EQ(knn[k].squared_distance, all[k].first);
    }
    const double radius = 1.5;
    const auto within = tree.radius_search(q, radius);
    const auto expected = std::count_if(all.begin(), all.end(),
                                        [&](const auto& e) { return e.first <= radius * radius; });
    ASSERT_EQ(static_cast<std::ptrdiff_t>(within.size()), expected);
    for (std::size_t k = 0; k < within.size(); ++k) EXPECT_EQ(within[k].index, all[k].second);
  }
  EXPECT_EQ(tree.knn(Vector3d::Zero(), 5000).size(), reference.size());
  EXPECT_TRUE(tree.knn(Vector3d::Zero(), 0).empty());
}

TEST(NearestNeighbors, PointReturnsTheIndexedPoint) {
  const std::vector<Vector3d> reference = random_points(100, 5.0, 5);
  const NearestNeighbors tree(reference);
  for (std::size_t i = 0; i < reference.size(); ++i) EXPECT_EQ(tree.point(i), reference[i]);
  EXPECT_THROW(tree.point(reference.size()), InputError);
}

TEST(NearestNeighbors, BadInputThrowsInputError) {
  EXPECT_THROW(NearestNeighbors(std::vector<Vector3d>{}), InputError);
  EXPECT_THROW(NearestNeighbors({Vector3d(0, std::nan(""), 0)}), InputError);
  const NearestNeighbors tree({Vector3d::Zero()});
  EXPECT_THROW(tree.nearest(Vector3d(std::numeric_limits<double>::infinity(), 0, 0)), InputError);
  EXPECT_THROW(tree.nearest(std::vector<Vector3d>{Vector3d::Zero()}, -1.0), InputError);
  EXPECT_THROW(tree.nearest(std::vector<Vector3d>{Vector3d::Zero()}, 1.0, -1), InputError);
  EXPECT_THROW(tree.radius_search(Vector3d::Zero(), -1.0), InputError);
}

TEST(C2C, OffsetsAlongAPlaneNormalAreExact) {
  std::vector<Vector3d> reference, compared;
  for (int x = 0; x <= 20; ++x) {
    for (int y = 0; y <= 20; ++y) reference.emplace_back(0.5 * x, 0.5 * y, 0.0);
  }
  const double offsets[] = {1e-6, 0.01, -0.1, 0.2, -0.24};
  for (std::size_t i = 0; i < reference.size(); ++i) {
    compared.push_back(reference[i] + Vector3d(0, 0, offsets[i % 5]));
  }
  DistanceField field;
  c2c_distances(compared, reference, {}, field);
  ASSERT_EQ(field.c2c.size(), compared.size());
  for (std::size_t i = 0; i < compared.size(); ++i) {
    EXPECT_NEAR(field.c2c[i], std::abs(offsets[i % 5]), 1e-9);
    EXPECT_NEAR((field.c2c_delta[i] - Vector3d(0, 0, offsets[i % 5])).norm(), 0.0, 1e-9);
    EXPECT_EQ(field.c2c_valid[i], 1);
  }
}

TEST(C2C, DeltaIsComparedMinusNearestReference) {
  const std::vector<Vector3d> reference = random_points(500, 5.0, 6);
  const std::vector<Vector3d> compared = random_points(200, 6.0, 7);
  DistanceField field;
  c2c_distances(compared, reference, {}, field);
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const auto [index, d2] = brute_nearest(reference, compared[i]);
    EXPECT_EQ(field.c2c_delta[i], compared[i] - reference[index]);
    EXPECT_EQ(field.c2c[i], std::sqrt(d2));
  }
}

TEST(C2C, PointsBeyondMaxDistanceAreReportedApartNotClamped) {
  const std::vector<Vector3d> reference = {{0, 0, 0}};
  const std::vector<Vector3d> compared = {{1, 0, 0}, {0, 2, 0}, {0, 0, 2.0000001}};
  C2COptions options;
  options.max_distance = 2.0;  // inclusive
  DistanceField field;
  c2c_distances(compared, reference, options, field);
  EXPECT_EQ(field.c2c_valid, (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(field.c2c[1], 2.0);
  EXPECT_EQ(field.c2c[2], 0.0);
  EXPECT_EQ(field.c2c_delta[2], Vector3d::Zero());
}

TEST(C2C, ParallelEqualsSerialBitForBit) {
  const std::vector<Vector3d> reference = clustered_points(20000, 8);
  const std::vector<Vector3d> compared = random_points(20000, 11.0, 9);
  DistanceField serial, parallel, all;
  C2COptions options;
  options.threads = 1;
  c2c_distances(compared, reference, options, serial);
  options.threads = 2;
  c2c_distances(compared, reference, options, parallel);
  options.threads = 0;
  c2c_distances(compared, reference, options, all);
  EXPECT_EQ(serial.c2c, parallel.c2c);
  EXPECT_EQ(serial.c2c_delta, parallel.c2c_delta);
  EXPECT_EQ(serial.c2c, all.c2c);
}

TEST(C2C, RigidMotionOfBothCloudsKeepsTheDistances) {
  const std::vector<Vector3d> reference = clustered_points(3000, 10);
  const std::vector<Vector3d> compared = random_points(1000, 10.0, 11);
  const Eigen::Isometry3d motion = testing::some_rigid_motion();
  DistanceField before, after;
  c2c_distances(compared, reference, {}, before);
  c2c_distances(testing::transformed(compared, motion), testing::transformed(reference, motion), {},
                after);
  for (std::size_t i = 0; i < compared.size(); ++i) {
    EXPECT_NEAR(before.c2c[i], after.c2c[i], 1e-9);
    EXPECT_NEAR((motion.linear() * before.c2c_delta[i] - after.c2c_delta[i]).norm(), 0.0, 1e-9);
  }
}

TEST(C2C, PrebuiltReferenceGivesTheSameField) {
  const std::vector<Vector3d> reference = random_points(1000, 5.0, 12);
  const std::vector<Vector3d> compared = random_points(300, 5.0, 13);
  const NearestNeighbors tree(reference);
  DistanceField direct, prebuilt;
  c2c_distances(compared, reference, {}, direct);
  c2c_distances(compared, tree, {}, prebuilt);
  EXPECT_EQ(direct.c2c, prebuilt.c2c);
  EXPECT_EQ(direct.c2c_delta, prebuilt.c2c_delta);
}

TEST(C2C, EmptyOrNonFiniteInputThrowsInputError) {
  DistanceField field;
  const std::vector<Vector3d> some = {{0, 0, 0}};
  EXPECT_THROW(c2c_distances({}, some, {}, field), InputError);
  EXPECT_THROW(c2c_distances(some, std::vector<Vector3d>{}, {}, field), InputError);
  EXPECT_THROW(c2c_distances({Vector3d(std::nan(""), 0, 0)}, some, {}, field), InputError);
  EXPECT_THROW(c2c_distances(some, {Vector3d(0, 0, std::nan(""))}, {}, field), InputError);
  C2COptions negative;
  negative.max_distance = -1;
  EXPECT_THROW(c2c_distances(some, some, negative, field), InputError);
}

}  // namespace
}  // namespace tactile::eval
