#include "tactile/eval/c2c_local_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

// A square grid of spacing h on z = f(x, y), (n x n points from the origin).
template <class F>
std::vector<Vector3d> grid(int n, double h, F f) {
  std::vector<Vector3d> points;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) points.emplace_back(i * h, j * h, f(i * h, j * h));
  }
  return points;
}

std::vector<Vector3d> compared_above(int count, double lo, double hi, double height,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Vector3d> points;
  for (int i = 0; i < count; ++i) points.emplace_back(u(rng), u(rng), height);
  return points;
}

TEST(C2CLocalModel, PlaneModelsRemoveTheNearestSampleFloor) {
  const std::vector<Vector3d> reference = grid(21, 1.0, [](double, double) { return 0.0; });
  const NearestNeighbors tree(reference);
  const std::vector<Vector3d> compared = compared_above(500, 3.0, 17.0, 0.25, 7);
  DistanceField plain;
  c2c_distances(compared, tree, C2COptions{}, plain);
  for (LocalModel model :
       {LocalModel::LeastSquares, LocalModel::Triangulation, LocalModel::HeightFunction}) {
    LocalModelOptions lm;
    lm.model = model;
    lm.neighbours = 9;
    DistanceField out;
    c2c_local_model_distances(compared, tree, lm, C2COptions{}, out);
    for (std::size_t i = 0; i < compared.size(); ++i) {
      EXPECT_NEAR(out.c2c[i], 0.25, 1e-9) << to_string(model) << " point " << i;
      EXPECT_NEAR(out.c2c_delta[i].z(), 0.25, 1e-9);
      EXPECT_NEAR(out.c2c_delta[i].head<2>().norm(), 0.0, 1e-9);
      EXPECT_LE(out.c2c[i], plain.c2c[i] + 1e-15);
    }
  }
}

TEST(C2CLocalModel, HeightFunctionFollowsACurvedSurface) {
  // z = 0.02 (x^2 + y^2) around (10, 10): the quadric is exact, the plane is not.
  const auto f = [](double x, double y) {
    return 0.02 * ((x - 10) * (x - 10) + (y - 10) * (y - 10));
  };
  const std::vector<Vector3d> reference = grid(21, 1.0, f);
  const NearestNeighbors tree(reference);
  std::vector<Vector3d> compared = compared_above(200, 6.0, 14.0, 0.0, 3);
  for (Vector3d& p : compared) p.z() = f(p.x(), p.y()) + 0.1;
  LocalModelOptions hf;
  hf.model = LocalModel::HeightFunction;
  hf.neighbours = 12;
  DistanceField out;
  c2c_local_model_distances(compared, tree, hf, C2COptions{}, out);
  for (std::size_t i = 0; i < compared.size(); ++i) {
    // The height along the local plane's normal is within a few % of the vertical 0.1.
    EXPECT_NEAR(out.c2c[i], 0.1, 0.01) << i;
  }
}

TEST(C2CLocalModel, RadiusNeighbourhoodsWork) {
  const std::vector<Vector3d> reference = grid(21, 1.0, [](double, double) { return 5.0; });
  const NearestNeighbors tree(reference);
  const std::vector<Vector3d> compared = compared_above(100, 2.0, 18.0, 4.5, 11);
  LocalModelOptions lm;
  lm.model = LocalModel::LeastSquares;
  lm.radius = 1.5;
  DistanceField out;
  c2c_local_model_distances(compared, tree, lm, C2COptions{}, out);
  for (std::size_t i = 0; i < compared.size(); ++i) EXPECT_NEAR(out.c2c[i], 0.5, 1e-9);
}

TEST(C2CLocalModel, NoModelEqualsPlainC2CAndThreadsDoNotMatter) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 10);
  std::vector<Vector3d> reference, compared;
  for (int i = 0; i < 3000; ++i) reference.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  for (int i = 0; i < 1000; ++i) compared.emplace_back(u(rng), u(rng), 0.1 * u(rng) + 0.2);
  const NearestNeighbors tree(reference);
  DistanceField plain, none;
  c2c_distances(compared, tree, C2COptions{}, plain);
  c2c_local_model_distances(compared, tree, LocalModelOptions{}, C2COptions{}, none);
  EXPECT_EQ(plain.c2c, none.c2c);
  LocalModelOptions lm;
  lm.model = LocalModel::Triangulation;
  C2COptions one, all;
  one.threads = 1;
  DistanceField a, b;
  c2c_local_model_distances(compared, tree, lm, one, a);
  c2c_local_model_distances(compared, tree, lm, all, b);
  EXPECT_EQ(a.c2c, b.c2c);
  for (std::size_t i = 0; i < compared.size(); ++i) EXPECT_LE(a.c2c[i], plain.c2c[i]);
}

TEST(C2CLocalModel, DegenerateNeighbourhoodsKeepTheNearestNeighbourDistance) {
  // Collinear reference: no plane, so the plain distance stays.
  std::vector<Vector3d> reference;
  for (int i = 0; i < 20; ++i) reference.emplace_back(i, 0, 0);
  const NearestNeighbors tree(reference);
  const std::vector<Vector3d> compared{{5.5, 1.0, 0.0}};
  LocalModelOptions lm;
  lm.model = LocalModel::LeastSquares;
  DistanceField out;
  c2c_local_model_distances(compared, tree, lm, C2COptions{}, out);
  EXPECT_DOUBLE_EQ(out.c2c[0], std::sqrt(1.25));
}

TEST(C2CLocalModel, TriangulationMeasuresToTheClosestTriangle) {
  // Unit square plus its centre at z = 0: a point above the square's corner region.
  const std::vector<Vector3d> n{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  Vector3d closest;
  EXPECT_NEAR(local_model_distance(LocalModel::Triangulation, n, {0.2, 0.1, 0.3}, &closest), 0.3,
              1e-12);
  EXPECT_NEAR((closest - Vector3d(0.2, 0.1, 0)).norm(), 0, 1e-12);
  // Outside the hull: distance to the nearest edge.
  EXPECT_NEAR(local_model_distance(LocalModel::Triangulation, n, {0.5, -0.4, 0.3}, nullptr), 0.5,
              1e-12);
}

TEST(C2CLocalModel, RejectsBadOptions) {
  EXPECT_EQ(parse_local_model("ls"), LocalModel::LeastSquares);
  EXPECT_EQ(parse_local_model("hf"), LocalModel::HeightFunction);
  EXPECT_THROW(parse_local_model("quadric"), InputError);
  const NearestNeighbors tree(std::vector<Vector3d>{{0, 0, 0}});
  DistanceField out;
  LocalModelOptions lm;
  lm.model = LocalModel::LeastSquares;
  lm.radius = -1;
  EXPECT_THROW(c2c_local_model_distances({{1, 0, 0}}, tree, lm, C2COptions{}, out), InputError);
  lm.radius = 0;
  lm.neighbours = 0;
  EXPECT_THROW(c2c_local_model_distances({{1, 0, 0}}, tree, lm, C2COptions{}, out), InputError);
}

}  // namespace
}  // namespace tactile::eval
