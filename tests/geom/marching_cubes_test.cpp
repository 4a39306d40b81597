// Marching cubes (Kuhn tetrahedra) on closed-form fields.
#include "tactile/geom/marching_cubes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kCentre(0.31, -0.17, 0.23);  // off the lattice on purpose
constexpr double kRadius = 10.0;

Mesh sphere_mesh(double h, const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  const int n = static_cast<int>(std::ceil(26.0 / h)) + 1;
  const auto sdf = [](const Eigen::Vector3d& x) { return (x - kCentre).norm() - kRadius; };
  const Eigen::Vector3d origin = -rotation * Eigen::Vector3d::Constant(13.0);
  return marching_cubes(
      sample_lattice(sdf, origin, rotation, Eigen::Vector3d::Constant(h), n, n, n));
}

double mean_radial_error(const Mesh& m) {
  double sum = 0.0;
  for (const Eigen::Vector3d& v : m.vertices) sum += std::abs((v - kCentre).norm() - kRadius);
  return sum / static_cast<double>(m.vertices.size());
}

TEST(MarchingCubes, SphereIsWatertightAndOutwardOriented) {
  const Mesh m = sphere_mesh(1.0);
  const EdgeReport e = edge_report(m);
  EXPECT_TRUE(e.watertight()) << e.boundary_edges << " boundary, " << e.non_manifold_edges
                              << " non-manifold";
  // Genus 0: V - E + F = 2.
  EXPECT_EQ(static_cast<long>(m.vertex_count()) - static_cast<long>(e.interior_edges) +
                static_cast<long>(m.triangle_count()),
            2);
  const double volume = 4.0 / 3.0 * kPi * std::pow(kRadius, 3);
  EXPECT_GT(signed_volume(m), 0.0);
  EXPECT_NEAR(signed_volume(m) / volume, 1.0, 0.02);
}

TEST(MarchingCubes, RotatedLatticeGivesTheSameWatertightSphere) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Mesh m = sphere_mesh(1.3, r);
  EXPECT_TRUE(edge_report(m).watertight());
  EXPECT_LT(mean_radial_error(m), 0.05);
}

TEST(MarchingCubes, ErrorFallsWithTheSquareOfTheStep) {
  const double e1 = mean_radial_error(sphere_mesh(2.0));
  const double e2 = mean_radial_error(sphere_mesh(1.0));
  const double e3 = mean_radial_error(sphere_mesh(0.5));
  // Linear interpolation of a smooth field: O(h^2), ratio 4 per halving.
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.5);
  EXPECT_GT(e2 / e3, 3.0);
  EXPECT_LT(e2 / e3, 5.5);
  EXPECT_LT(e2, 0.02);
}

TEST(MarchingCubes, PlaneCutByTheLatticeIsAnOpenSheetFacingUp) {
  const auto f = [](const Eigen::Vector3d& x) { return x.z() - 0.1 * x.x() - 2.37; };
  const Mesh m =
      marching_cubes(sample_lattice(f, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                    Eigen::Vector3d(1.0, 1.0, 0.5), 11, 9, 13));
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(edge_report(m).non_manifold_edges, 0u);
  EXPECT_GT(edge_report(m).boundary_edges, 0u);
  for (const Eigen::Vector3d& v : m.vertices) EXPECT_NEAR(f(v), 0.0, 1e-12);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    if (surface_area(Mesh{m.vertices, {m.triangles[t]}, {}}) > 1e-12) {
      EXPECT_GT(triangle_normal(m, t).z(), 0.9);
    }
  }
}

TEST(MarchingCubes, NoSignChangeGivesAnEmptyMesh) {
  const auto f = [](const Eigen::Vector3d&) { return 1.0; };
  EXPECT_TRUE(marching_cubes(sample_lattice(f, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                            Eigen::Vector3d::Ones(), 3, 3, 3))
                  .empty());
}

TEST(MarchingCubes, RejectsMalformedLattices) {
  ScalarLattice l;
  l.nx = l.ny = l.nz = 2;
  l.values = {1, 2, 3};
  EXPECT_THROW(marching_cubes(l), InputError);
  l.values.assign(8, std::nan(""));
  EXPECT_THROW(marching_cubes(l), InputError);
  l.nx = 1;
  EXPECT_THROW(marching_cubes(l), InputError);
  const auto f = [](const Eigen::Vector3d&) { return 1.0; };
  EXPECT_THROW(sample_lattice(f, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                              Eigen::Vector3d(1, 0, 1), 3, 3, 3),
               InputError);
}

}  // namespace
}  // namespace tactile::geom
