#include "tactile/eval/unit_mismatch.hpp"

#include <gtest/gtest.h>

namespace tactile::eval {
namespace {

geom::PointCloud box_cloud(double size) {
  geom::PointCloud c;
  c.points = {{0, 0, 0}, {size, size / 2, size / 3}, {size / 4, 0, size / 3}};
  return c;
}

TEST(UnitMismatch, MetresAgainstMillimetresWarnsWithTheScaleToUse) {
  const auto w = unit_mismatch_warning(box_cloud(150.0), box_cloud(0.15));
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("factor of ~1000"), std::string::npos) << *w;
  EXPECT_NE(w->find("use --scale 1000 on the compared data"), std::string::npos) << *w;
}

TEST(UnitMismatch, ReferenceInMetresIsNamedTheOtherWayRound) {
  const auto w = unit_mismatch_warning(box_cloud(0.2), box_cloud(150.0));
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("the reference may be in metres"), std::string::npos) << *w;
  EXPECT_NE(w->find("factor of ~750"), std::string::npos) << *w;
}

TEST(UnitMismatch, PartialScansAndSameUnitsDoNotWarn) {
  EXPECT_FALSE(unit_mismatch_warning(box_cloud(150.0), box_cloud(150.0)));
  EXPECT_FALSE(unit_mismatch_warning(box_cloud(150.0), box_cloud(1.0)));   // 150x: a patch
  EXPECT_FALSE(unit_mismatch_warning(box_cloud(150.0), box_cloud(0.01)));  // 15000x
  EXPECT_TRUE(unit_mismatch_warning(box_cloud(300.0), box_cloud(1.0)));    // band edge
  EXPECT_TRUE(unit_mismatch_warning(box_cloud(3000.0), box_cloud(1.0)));   // band edge
  EXPECT_FALSE(unit_mismatch_warning(box_cloud(150.0), geom::PointCloud{}));
  geom::PointCloud single;
  single.points = {{1, 2, 3}};
  EXPECT_FALSE(unit_mismatch_warning(box_cloud(150.0), single));  // zero diagonal
}

TEST(UnitMismatch, BoundingBoxOfACloud) {
  const geom::BoundingBox b = bounding_box(box_cloud(12.0));
  EXPECT_EQ(b.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(b.max, Eigen::Vector3d(12, 6, 4));
  const geom::BoundingBox e = bounding_box(geom::PointCloud{});
  EXPECT_GT(e.min.x(), e.max.x());
}

}  // namespace
}  // namespace tactile::eval
