#include "tactile/geom/grid_solid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;

// cols x rows lattice over [0, W] x [0, D] (columns along +x, rows along +y) at height f.
template <typename F>
GridSurface lattice(int rows, int cols, double W, double D, F f) {
  GridSurface g{rows, cols, {}};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = W * c / (cols - 1);
      const double y = D * r / (rows - 1);
      g.vertices.emplace_back(x, y, f(x, y));
    }
  }
  return g;
}

GridSurface flat_lattice(int rows, int cols, double W, double D, double h) {
  return lattice(rows, cols, W, D, [h](double, double) { return h; });
}

double smallest_triangle_area(const Mesh& m) {
  double smallest = INFINITY;
  for (const Eigen::Vector3i& t : m.triangles) {
    smallest = std::min(smallest, 0.5 * (m.vertices[t[1]] - m.vertices[t[0]])
                                            .cross(m.vertices[t[2]] - m.vertices[t[0]])
                                            .norm());
  }
  return smallest;
}

TEST(GridSolid, TriangulateGrid_TwoTrianglesPerCellFacingZUnlessFlipped) {
  const GridSurface g = flat_lattice(3, 4, 3.0, 2.0, 1.0);
  const Mesh up = triangulate_grid(g, false);
  const Mesh down = triangulate_grid(g, true);
  ASSERT_EQ(up.triangle_count(), 12u);
  ASSERT_EQ(down.triangle_count(), 12u);
  EXPECT_EQ(up.vertices, g.vertices);
  for (std::size_t t = 0; t < 12; ++t) {
    EXPECT_EQ(triangle_normal(up, t), Eigen::Vector3d::UnitZ()) << t;
    EXPECT_EQ(triangle_normal(down, t), -Eigen::Vector3d::UnitZ()) << t;
  }
  // An open sheet: 2 (2 + 3) boundary edges.
  EXPECT_EQ(edge_report(up).boundary_edges, 10u);
  EXPECT_EQ(edge_report(up).non_manifold_edges, 0u);
}

TEST(GridSolid, TriangulateGrid_RejectsMalformedLattices) {
  GridSurface g = flat_lattice(3, 4, 3.0, 2.0, 1.0);
  g.vertices.pop_back();
  EXPECT_THROW(triangulate_grid(g, false), InputError);
  EXPECT_THROW(triangulate_grid(flat_lattice(1, 4, 3.0, 2.0, 1.0), false), InputError);
  GridSurface thin{2, 1, {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}};
  EXPECT_THROW(triangulate_grid(thin, false), InputError);
}

TEST(GridSolid, CloseGridToSolid_FlatLatticeGivesExactBox) {
  const GridSurface g = flat_lattice(4, 6, 50.0, 30.0, 7.0);
  const Mesh box = close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 2.0);
  const EdgeReport report = edge_report(box);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(box.vertex_count(), 2u * 24u);
  EXPECT_EQ(box.triangle_count(), 4u * 3u * 5u + 4u * (3u + 5u));
  EXPECT_NEAR(signed_volume(box), 50.0 * 30.0 * 5.0, 1e-9);
  EXPECT_NEAR(surface_area(box), 2 * 50.0 * 30.0 + 2 * (50.0 + 30.0) * 5.0, 1e-9);
  EXPECT_GT(smallest_triangle_area(box), 1.0);
  const BoundingBox bb = bounding_box(box);
  EXPECT_EQ(bb.min, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(bb.max, Eigen::Vector3d(50, 30, 7));
}

TEST(GridSolid, CloseGridToSolid_VolumeIsIntegralOfPiecewiseLinearTop) {
  // f = 1 + x + 2y is linear, so the triangulated top is exact: V = W D (1 + W/2 + D).
  const GridSurface g = lattice(5, 7, 6.0, 4.0, [](double x, double y) { return 1 + x + 2 * y; });
  const Mesh solid = close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 0.0);
  EXPECT_TRUE(edge_report(solid).watertight());
  EXPECT_NEAR(signed_volume(solid), 6.0 * 4.0 * (1.0 + 3.0 + 4.0), 1e-9);
}

TEST(GridSolid, CloseGridToSolid_LatticeOfEitherHandednessComesOutOutward) {
  // Mirror x: columns now run along -x, so the unflipped triangulation would face down.
  const GridSurface g = lattice(4, 5, 8.0, 6.0, [](double x, double y) { return 3 + 0.1 * x * y; });
  GridSurface mirrored = g;
  for (Eigen::Vector3d& v : mirrored.vertices) v.x() = -v.x();
  const Mesh solid = close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 0.0);
  const Mesh mirror_solid = close_grid_to_solid(mirrored, Eigen::Vector3d::UnitZ(), 0.0);
  EXPECT_TRUE(edge_report(mirror_solid).watertight());
  // The mirrored solid is the mirror image of the original: same (positive) volume.
  EXPECT_GT(signed_volume(solid), 8 * 6 * 3);
  EXPECT_NEAR(signed_volume(mirror_solid), signed_volume(solid), 1e-9);
}

TEST(GridSolid, CloseGridToSolid_RotatedLatticeAndUpGiveTheSameSolid) {
  const auto f = [](double x, double y) { return 5 + std::sin(x / 3) * std::cos(y / 4); };
  const GridSurface g = lattice(9, 11, 20.0, 16.0, f);
  const Mesh reference = close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 1.0);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  GridSurface rotated = g;
  for (Eigen::Vector3d& v : rotated.vertices) v = R * v + Eigen::Vector3d(10, -20, 30);
  const Eigen::Vector3d up = R.col(2);
  const double base = 1.0 + up.dot(Eigen::Vector3d(10, -20, 30));
  const Mesh solid = close_grid_to_solid(rotated, up, base);
  EXPECT_TRUE(edge_report(solid).watertight());
  EXPECT_NEAR(signed_volume(solid), signed_volume(reference), 1e-9 * signed_volume(reference));
  // The base lies in the plane x . up = base.
  for (std::size_t i = g.vertices.size(); i < solid.vertex_count(); ++i) {
    EXPECT_NEAR(solid.vertices[i].dot(up), base, 1e-9);
  }
}

TEST(GridSolid, CloseGridToSolid_NonConvexOutlineHasACorrectBase) {
  // A flat strip bent into three quarters of an annulus: its outline is not convex, so a
  // fan base would overlap itself; the projected copy must still give a closed solid of
  // volume h * (area of the projected lattice).
  GridSurface g{3, 25, {}};
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double radius = 10.0 + 5.0 * r;
      const double angle = 1.5 * kPi * c / (g.cols - 1);
      g.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 4.0);
    }
  }
  const Mesh solid = close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 1.0);
  EXPECT_TRUE(edge_report(solid).watertight());
  const Mesh top = triangulate_grid(g, false);
  EXPECT_NEAR(signed_volume(solid), 3.0 * surface_area(top), 1e-9);
  // About 3/4 of the annulus area pi (20^2 - 10^2).
  EXPECT_NEAR(surface_area(top), 0.75 * kPi * 300.0, 0.01 * 0.75 * kPi * 300.0);
}

TEST(GridSolid, CloseGridToSolid_RejectsAFoldedCell) {
  GridSurface g = flat_lattice(3, 3, 2.0, 2.0, 1.0);
  g.vertices[4].x() = 2.5;  // the centre vertex moves past the right border: cells fold
  EXPECT_THROW(close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 0.0), InputError);
}

TEST(GridSolid, CloseGridToSolid_RejectsAVerticalCell) {
  GridSurface g = flat_lattice(2, 3, 2.0, 1.0, 1.0);
  // Column 1 and column 2 above each other: the last cell is vertical.
  g.vertices[2] = g.vertices[1] + Eigen::Vector3d(0, 0, 1);
  g.vertices[5] = g.vertices[4] + Eigen::Vector3d(0, 0, 1);
  EXPECT_THROW(close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 0.0), InputError);
}

TEST(GridSolid, CloseGridToSolid_RejectsBaseNotStrictlyBelowAndNonUnitUp) {
  const GridSurface g = lattice(3, 3, 2.0, 2.0, [](double x, double) { return 1 + x; });
  EXPECT_THROW(close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 1.0), InputError);
  EXPECT_THROW(close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), NAN), InputError);
  EXPECT_THROW(close_grid_to_solid(g, Eigen::Vector3d(0, 0, 2), 0.0), InputError);
  GridSurface bad = g;
  bad.vertices[3].y() = NAN;
  EXPECT_THROW(close_grid_to_solid(bad, Eigen::Vector3d::UnitZ(), 0.0), InputError);
  EXPECT_NO_THROW(close_grid_to_solid(g, Eigen::Vector3d::UnitZ(), 0.999));
}

}  // namespace
}  // namespace tactile::geom
