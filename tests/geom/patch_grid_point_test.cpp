#include "tactile/geom/patch_grid_point.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// 4 x 5 contacts (3 x 4 cells) on a sphere of radius 100.
PatchGrid sphere_patches() {
  const SphereSurface sphere({0, 0, 0}, 100.0);
  return PatchGrid(sample_contact_grid(sphere, -30.0, -40.0, 20.0, 4, 5));
}

TEST(GridPoint, CornersAndCellBoundariesAreTheContacts) {
  const SphereSurface sphere({0, 0, 0}, 100.0);
  const ContactGrid contacts = sample_contact_grid(sphere, -30.0, -40.0, 20.0, 4, 5);
  const PatchGrid grid(contacts);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 5; ++c) {
      const Eigen::Vector3d p = grid_point(grid, r / 3.0, c / 4.0);
      EXPECT_LT((p - contacts.at(r, c).position).norm(), 1e-9) << r << ", " << c;
    }
  }
}

TEST(GridPoint, ABoundaryBelongsToTheLowerCell) {
  const PatchGrid grid = sphere_patches();
  const GridParameter p = locate_grid_parameter(grid, 1.0 / 3.0, 0.5);
  EXPECT_EQ(p.row, 0);
  EXPECT_NEAR(p.a, 1.0, 1e-12);
  EXPECT_EQ(p.col, 1);
  EXPECT_NEAR(p.b, 1.0, 1e-12);
  const GridParameter origin = locate_grid_parameter(grid, 0.0, 0.0);
  EXPECT_EQ(origin.row, 0);
  EXPECT_EQ(origin.a, 0.0);
  const GridParameter end = locate_grid_parameter(grid, 1.0, 1.0);
  EXPECT_EQ(end.row, 2);
  EXPECT_EQ(end.col, 3);
  EXPECT_EQ(end.a, 1.0);
  EXPECT_EQ(end.b, 1.0);
}

TEST(GridPoint, MatchesThePatchInsideACell) {
  const PatchGrid grid = sphere_patches();
  const Eigen::Vector3d expected = grid.point(1, 2, 0.25, 0.5);
  const Eigen::Vector3d p = grid_point(grid, (1 + 0.25) / 3.0, (2 + 0.5) / 4.0);
  EXPECT_LT((p - expected).norm(), 1e-12);
  EXPECT_LT((grid_normal(grid, 0.5, 0.5) - grid.normal(1, 1, 0.5, 1.0)).norm(), 1e-9);
}

TEST(GridPoint, RejectsParametersOutsideTheUnitSquare) {
  const PatchGrid grid = sphere_patches();
  EXPECT_THROW(grid_point(grid, -0.1, 0.5), InputError);
  EXPECT_THROW(grid_point(grid, 0.5, 1.5), InputError);
  EXPECT_THROW(grid_point(grid, std::numeric_limits<double>::quiet_NaN(), 0.5), InputError);
}

}  // namespace
}  // namespace tactile::geom
