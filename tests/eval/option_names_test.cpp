#include "tactile/eval/option_names.hpp"

#include <gtest/gtest.h>

#include "tactile/eval/geometry_from.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

TEST(OptionNames, ParsesEveryAcceptedName) {
  EXPECT_EQ(parse_sign_rule("robust"), SignRule::Robust);
  EXPECT_EQ(parse_sign_rule("cloudcompare"), SignRule::CloudCompare);
  EXPECT_STREQ(to_string(SignRule::CloudCompare), "cloudcompare");
  EXPECT_EQ(parse_align_method("none"), AlignMethod::None);
  EXPECT_EQ(parse_align_method("icp"), AlignMethod::Icp);
  EXPECT_EQ(parse_align_method("auto"), AlignMethod::Auto);
  EXPECT_EQ(parse_icp_kind("point"), IcpOptions::PointToPoint);
  EXPECT_EQ(parse_icp_kind("plane"), IcpOptions::PointToPlane);
}

TEST(OptionNames, AnUnknownNameIsAnInputErrorNamingTheOption) {
  try {
    parse_sign_rule("Robust", "--sign");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--sign");
    EXPECT_EQ(e.reason(), "'Robust' is not one of robust, cloudcompare");
  }
  EXPECT_THROW(parse_align_method("pairs"), InputError);
  EXPECT_THROW(parse_icp_kind(""), InputError);
}

TEST(GeometryFrom, AMeshKeepsItsVerticesAsTheCloud) {
  geom::Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  const Geometry g = geometry_from_mesh(mesh);
  ASSERT_TRUE(g.mesh.has_value());
  EXPECT_EQ(g.mesh->triangle_count(), 1u);
  EXPECT_EQ(g.cloud.points, mesh.vertices);
  EXPECT_EQ(g.cloud.normals, mesh.normals);

  mesh.normals.clear();
  EXPECT_TRUE(geometry_from_mesh(mesh).cloud.normals.empty());
}

TEST(GeometryFrom, ACloudHasNoMesh) {
  geom::PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  const Geometry g = geometry_from_cloud(cloud);
  EXPECT_FALSE(g.mesh.has_value());
  EXPECT_EQ(g.cloud.points, cloud.points);
}

}  // namespace
}  // namespace tactile::eval
