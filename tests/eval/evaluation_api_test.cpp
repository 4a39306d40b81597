// The typed surface of evaluate(): Geometry from a mesh or a cloud, statistics by Metric,
// enum names both ways, and AlignMethod::Best (the better of Auto and ICP from a start).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <string>

#include "tactile/eval/c2m.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::eval {
namespace {

geom::Mesh surface3() {
  geom::ReferenceSurfaceOptions options;
  options.resolution_mm = 4.0;
  return geom::make_reference_surface("3", options);
}

// Small samples keep each evaluation well under a second.
EvaluationOptions quick_options(AlignMethod align) {
  EvaluationOptions o;
  o.compared_sampling.count = 2000;
  o.reference_sampling.count = 4000;
  o.hausdorff = false;
  o.thesis_octree = false;
  o.align = align;
  return o;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EvaluationGeometry, FromMeshKeepsTheMeshAndItsVerticesAsCloud) {
  geom::Mesh mesh = surface3();
  mesh.normals.assign(mesh.vertices.size(), Eigen::Vector3d::UnitZ());
  const Geometry g(mesh);
  ASSERT_TRUE(g.mesh.has_value());
  EXPECT_EQ(g.mesh->triangle_count(), mesh.triangle_count());
  EXPECT_EQ(g.cloud.points, mesh.vertices);
  EXPECT_EQ(g.cloud.normals.size(), mesh.vertices.size());
}

TEST(EvaluationGeometry, FromCloudHasNoMesh) {
  geom::PointCloud cloud;
  cloud.points = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)};
  const Geometry g(cloud);
  EXPECT_FALSE(g.mesh.has_value());
  EXPECT_EQ(g.cloud.points, cloud.points);
}

TEST(EvaluationGeometry, MeshWithoutPerVertexNormalsGivesACloudWithoutNormals) {
  const Geometry g(surface3());
  EXPECT_TRUE(g.cloud.normals.empty());
}

// The metrics of a default evaluation against a mesh: every one but C2CXY, which replaces
// C2CX and C2CY with C2CSplit::XY_Z.
std::vector<Metric> default_metrics() {
  return {Metric::C2M, Metric::C2MSigned, Metric::C2C, Metric::C2CX, Metric::C2CY, Metric::C2CZ};
}

TEST(EvaluationStats, TypedLookupMatchesNamedLookup) {
  const geom::Mesh mesh = surface3();
  const EvaluationResult r =
      evaluate(Geometry(mesh), Geometry(mesh), quick_options(AlignMethod::None));
  for (const Metric m : default_metrics()) {
    ASSERT_TRUE(r.has(m)) << to_string(m);
    EXPECT_EQ(&r.stats(m), r.find_stats(to_string(m))) << to_string(m);
    EXPECT_EQ(&r.stats(m), r.find_stats(m));
  }
  EXPECT_EQ(r.statistics.size(), default_metrics().size());
  EXPECT_FALSE(r.has(Metric::C2CXY));
  EXPECT_LT(r.stats(Metric::C2M).mean, 0.1);
}

// A reference handed over with std::move is freed once it is indexed; the results must
// not depend on which overload ran.
TEST(EvaluationStats, MovedReferenceGivesTheSameResultsAsABorrowedOne) {
  const geom::Mesh mesh = surface3();
  EvaluationOptions options = quick_options(AlignMethod::None);
  options.hausdorff = true;
  options.thesis_octree = true;
  const Geometry borrowed(mesh);
  const EvaluationResult a = evaluate(borrowed, Geometry(mesh), options);
  Geometry owned(mesh);
  const EvaluationResult b = evaluate(std::move(owned), Geometry(mesh), options);
  EXPECT_EQ(a.field.c2m_signed, b.field.c2m_signed);
  EXPECT_EQ(a.field.c2c, b.field.c2c);
  ASSERT_TRUE(a.hausdorff && b.hausdorff && a.octree && b.octree);
  EXPECT_EQ(a.hausdorff->symmetric, b.hausdorff->symmetric);
  for (const Metric m : default_metrics())
    EXPECT_EQ(a.stats(m).rms, b.stats(m).rms) << to_string(m);
  EXPECT_TRUE(borrowed.mesh.has_value());
}

TEST(EvaluationStats, MissingMetricThrowsAClearError) {
  const geom::Mesh mesh = surface3();
  geom::PointCloud cloud;
  cloud.points = mesh.vertices;
  const EvaluationResult r =
      evaluate(Geometry(cloud), Geometry(mesh), quick_options(AlignMethod::None));
  EXPECT_FALSE(r.has(Metric::C2M));
  EXPECT_EQ(r.find_stats(Metric::C2MSigned), nullptr);
  EXPECT_EQ(r.find_stats("c2m"), nullptr);
  const std::string message = message_of([&] { (void)r.stats(Metric::C2M); });
  EXPECT_NE(message.find("metric 'c2m' was not computed"), std::string::npos) << message;
  EXPECT_NE(message.find("computed: c2c, c2c_x, c2c_y, c2c_z"), std::string::npos) << message;
  EXPECT_NE(message.find("C2M needs a mesh reference"), std::string::npos) << message;
  EXPECT_NO_THROW((void)r.stats(Metric::C2C));
}

TEST(EvaluationStats, UnknownMetricNameIsAnInputErrorNotANullPointer) {
  const EvaluationResult r;
  EXPECT_THROW((void)r.find_stats("c2m_sign"), InputError);
  EXPECT_NE(message_of([&] { (void)r.find_stats("c2m_sign"); })
                .find("unknown metric 'c2m_sign' (valid: c2m, c2m_signed, c2c, c2c_x, c2c_y, "
                      "c2c_xy, c2c_z)"),
            std::string::npos);
}

TEST(EvaluationNames, EveryEnumRoundTrips) {
  for (const std::string& n : align_method_names()) EXPECT_EQ(to_string(parse_align_method(n)), n);
  for (const Metric m : all_metrics()) EXPECT_EQ(parse_metric(to_string(m)), m);
  for (const std::string& n : sign_rule_names()) EXPECT_EQ(to_string(parse_sign_rule(n)), n);
  for (const std::string& n : icp_kind_names()) EXPECT_EQ(to_string(parse_icp_kind(n)), n);
  for (const std::string& n : icp_loss_names()) EXPECT_EQ(to_string(parse_icp_loss(n)), n);
  for (const std::string& n : thesis_table_layout_names()) {
    EXPECT_EQ(to_string(parse_thesis_table_layout(n)), n);
  }
  EXPECT_EQ(parse_align_method("best"), AlignMethod::Best);
  EXPECT_EQ(parse_sign_rule("cloudcompare"), SignRule::CloudCompare);
  EXPECT_EQ(parse_icp_kind("point"), IcpOptions::PointToPoint);
  EXPECT_EQ(parse_icp_loss("tukey"), IcpOptions::Tukey);
  EXPECT_EQ(parse_thesis_table_layout("cloud"), ThesisTableLayout::CloudOnly);
}

TEST(EvaluationNames, UnknownNamesListTheAcceptedOnesAndTheirOption) {
  EXPECT_EQ(
      message_of([] { parse_align_method("Auto"); }),
      "--align: unknown alignment method 'Auto' (valid: none, pairs, icp, auto, best, placement)");
  EXPECT_EQ(message_of([] { parse_sign_rule("cc", "sign"); }),
            "sign: unknown sign rule 'cc' (valid: robust, cloudcompare)");
  EXPECT_EQ(message_of([] { parse_icp_kind("planar"); }),
            "--icp-kind: unknown ICP kind 'planar' (valid: point, plane)");
  EXPECT_EQ(message_of([] { parse_icp_loss(""); }),
            "--icp-loss: unknown ICP loss '' (valid: l2, huber, tukey)");
  EXPECT_EQ(message_of([] { parse_thesis_table_layout("5.1"); }),
            "--layout: unknown table layout '5.1' (valid: full, cloud)");
  EXPECT_THROW(parse_align_method("x"), InputError);
}

TEST(EvaluationAlignment, IcpStartsFromTheInitialPose) {
  const geom::Mesh mesh = surface3();
  // The compared copy is shifted 30 mm along x; ICP starts from the true inverse.
  geom::Mesh moved = mesh;
  for (Eigen::Vector3d& v : moved.vertices) v.x() += 30.0;
  EvaluationOptions o = quick_options(AlignMethod::Icp);
  o.initial_pose.block<3, 1>(0, 3) = Eigen::Vector3d(-30.0, 0.0, 0.0);
  const EvaluationResult r = evaluate(Geometry(mesh), Geometry(moved), o);
  // Point-to-point RMS between two independent samplings (2000 vs 4000 points on about
  // 8000 mm^2): about the sampling spacing, not 0.
  EXPECT_LT(r.alignment.rms_mm, 2.0);
  EXPECT_NEAR(r.alignment.matrix(0, 3), -30.0, 0.5);
  EXPECT_LT(r.stats(Metric::C2M).mean, 0.2);
}

TEST(EvaluationAlignment, BestKeepsTheLowerRmsOfAutoAndIcpWithTheSameStatistics) {
  const geom::Mesh mesh = surface3();
  geom::Mesh moved = mesh;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3d& v : moved.vertices) v = rot * v + Eigen::Vector3d(2.0, -1.0, 0.5);
  const Geometry reference(mesh);
  const Geometry compared(moved);
  const EvaluationResult automatic =
      evaluate(reference, compared, quick_options(AlignMethod::Auto));
  const EvaluationResult from_start =
      evaluate(reference, compared, quick_options(AlignMethod::Icp));
  const EvaluationResult best = evaluate(reference, compared, quick_options(AlignMethod::Best));
  const EvaluationResult& expected =
      from_start.alignment.rms_mm < automatic.alignment.rms_mm ? from_start : automatic;
  EXPECT_EQ(best.alignment.rms_mm, expected.alignment.rms_mm);
  EXPECT_EQ(best.alignment.method, expected.alignment.method);
  EXPECT_TRUE(best.alignment.matrix == expected.alignment.matrix);
  for (const Metric m : default_metrics()) {
    EXPECT_EQ(best.stats(m).mean, expected.stats(m).mean) << to_string(m);
    EXPECT_EQ(best.stats(m).std, expected.stats(m).std) << to_string(m);
  }
  EXPECT_LE(best.alignment.rms_mm, automatic.alignment.rms_mm);
  EXPECT_LE(best.alignment.rms_mm, from_start.alignment.rms_mm);
}

}  // namespace
}  // namespace tactile::eval
