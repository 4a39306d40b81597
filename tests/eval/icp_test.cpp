#include "tactile/eval/icp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "alignment_test_support.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using testing::as_cloud;
using testing::kPi;
using testing::random_pose;
using testing::surface_vertices;

// Tolerances of issue 3 for noise-free data.
constexpr double kMaxRotationErrorDeg = 0.01;
constexpr double kMaxTranslationErrorMm = 1e-3;

Eigen::Matrix4d inverse(const Eigen::Matrix4d& m) { return m.inverse(); }

// Reference = surface vertices; compared = the same points moved by truth^-1, so the
// alignment must find `truth`.
struct Case {
  geom::PointCloud reference;
  std::vector<Eigen::Vector3d> compared;
  Eigen::Matrix4d truth;
};

Case make_case(const std::string& surface, double resolution, const Eigen::Matrix4d& truth) {
  Case c;
  c.reference = as_cloud(surface_vertices(surface, resolution));
  c.compared = transform_points(inverse(truth), c.reference.points);
  c.truth = truth;
  return c;
}

Eigen::Matrix4d small_pose(double deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return make_transform(Eigen::AngleAxisd(deg * kPi / 180, axis.normalized()).toRotationMatrix(),
                        t);
}

void expect_recovered(const AlignmentResult& r, const Eigen::Matrix4d& truth) {
  const TransformDifference d = transform_difference(r.matrix, truth);
  EXPECT_LE(d.rotation_deg, kMaxRotationErrorDeg);
  EXPECT_LE(d.translation_mm, kMaxTranslationErrorMm);
  ::testing::Test::RecordProperty("rotation_error_deg", std::to_string(d.rotation_deg));
  ::testing::Test::RecordProperty("translation_error_mm", std::to_string(d.translation_mm));
}

TEST(Icp, PointToPlaneRecoversAKnownPoseOnEverySurface) {
  for (const char* name : {"1", "2", "3", "4", "5"}) {
    SCOPED_TRACE(name);
    const Case c = make_case(name, 4.0, small_pose(6.0, {1, 2, 3}, {4, -3, 5}));
    const AlignmentResult r = icp(c.compared, c.reference, Eigen::Matrix4d::Identity());
    expect_recovered(r, c.truth);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.rms_mm, 1e-6);
    EXPECT_EQ(r.method, "icp point-to-plane");
    EXPECT_EQ(r.overlap, 1.0);
    EXPECT_TRUE(r.residuals_mm.empty());
  }
}

TEST(Icp, PointToPointRecoversAKnownPose) {
  // Point-to-point has a small basin on a vertex lattice: from a few mm off it can lock
  // onto the lattice shifted by one step (a true local minimum of its objective).
  const Case c = make_case("4", 3.0, small_pose(2.0, {-1, 0.5, 2}, {1, 0.5, -0.5}));
  IcpOptions o;
  o.kind = IcpOptions::PointToPoint;
  o.max_iterations = 200;
  const AlignmentResult r = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  expect_recovered(r, c.truth);
  EXPECT_EQ(r.method, "icp point-to-point");
  EXPECT_GT(r.iterations, 1);
}

TEST(Icp, StartsFromTheInitialPose) {
  // 60 degrees is out of ICP's reach from identity, but not from a nearby initial pose.
  const Eigen::Matrix4d truth = small_pose(60.0, {0, 0, 1}, {10, 20, 30});
  const Case c = make_case("5", 5.0, truth);
  const Eigen::Matrix4d initial = small_pose(57.0, {0.1, 0, 1}, {12, 18, 31});
  expect_recovered(icp(c.compared, c.reference, initial), truth);
}

TEST(Icp, ResultDoesNotDependOnTheThreadCount) {
  const Case c = make_case("5", 3.0, small_pose(3.0, {1, 1, 0}, {1, 2, 3}));
  for (IcpOptions::Kind kind : {IcpOptions::PointToPoint, IcpOptions::PointToPlane}) {
    IcpOptions o;
    o.kind = kind;
    o.max_iterations = 10;
    o.threads = 1;
    const AlignmentResult one = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
    o.threads = 2;
    const AlignmentResult two = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
    EXPECT_EQ(one.matrix, two.matrix);  // bit for bit
    EXPECT_EQ(one.rms_mm, two.rms_mm);
  }
}

TEST(Icp, SamplingLimitIsSeededAndStillExact) {
  const Case c = make_case("3", 2.0, small_pose(5.0, {0, 1, 1}, {-2, 4, 1}));
  IcpOptions o;
  o.sampling_limit = 500;
  o.seed = 42;
  const AlignmentResult a = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  const AlignmentResult b = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  EXPECT_EQ(a.matrix, b.matrix);
  expect_recovered(a, c.truth);
  o.seed = 43;
  const AlignmentResult other = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  EXPECT_NE(a.matrix, other.matrix);  // a different subset, converged to rounding
  expect_recovered(other, c.truth);
}

// 20 % of the compared points are outliers, at least 30 mm from any reference point.
Case with_outliers(const Eigen::Matrix4d& truth) {
  Case c = make_case("5", 4.0, truth);
  const Eigen::Matrix4d back = inverse(truth);
  for (std::size_t i = 0; i < c.compared.size(); i += 5) {
    const Eigen::Vector3d up = back.topLeftCorner<3, 3>() * Eigen::Vector3d(3, -4, 40);
    c.compared[i] += up;
  }
  return c;
}

TEST(Icp, TrimmedOverlapAndRobustLossesIgnoreOutliersThatBiasPlainL2) {
  // Robust losses and distance cut-offs need a start closer than the outliers' offset.
  const Eigen::Matrix4d truth = small_pose(1.5, {1, 0, 1}, {1, -1, 1});
  const Case c = with_outliers(truth);
  IcpOptions plain;
  plain.max_iterations = 100;
  const AlignmentResult biased = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), plain);
  EXPECT_GT(transform_difference(biased.matrix, truth).translation_mm, 0.1);

  IcpOptions trimmed = plain;
  trimmed.final_overlap = 0.75;
  const AlignmentResult t = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), trimmed);
  expect_recovered(t, truth);
  EXPECT_NEAR(t.overlap, 0.75, 0.01);

  IcpOptions tukey = plain;
  tukey.loss = IcpOptions::Tukey;
  tukey.loss_scale_mm = 5.0;
  expect_recovered(icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), tukey), truth);

  IcpOptions near = plain;
  near.max_correspondence_mm = 8.0;
  expect_recovered(icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), near), truth);

  // Huber only bounds the outliers' influence: better than L2, not exact.
  IcpOptions huber = plain;
  huber.loss = IcpOptions::Huber;
  huber.loss_scale_mm = 0.5;
  const AlignmentResult h = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), huber);
  EXPECT_LT(transform_difference(h.matrix, truth).translation_mm,
            transform_difference(biased.matrix, truth).translation_mm);
}

TEST(Icp, AdjustScaleRecoversASimilarity) {
  // Point-to-point with scale shrinks the cloud while pairs are wrong (a smaller cloud is
  // closer to everything), so it gets a closer start than point-to-plane.
  for (IcpOptions::Kind kind : {IcpOptions::PointToPoint, IcpOptions::PointToPlane}) {
    const bool plane = kind == IcpOptions::PointToPlane;
    Eigen::Matrix4d truth = plane ? small_pose(3.0, {1, -1, 2}, {2, 1, -1})
                                  : small_pose(0.3, {1, -1, 2}, {0.2, 0.1, -0.1});
    const double scale = plane ? 1.01 : 1.004;
    truth.topLeftCorner<3, 3>() *= scale;
    const Case c = make_case("4", 3.0, truth);
    IcpOptions o;
    o.kind = kind;
    o.adjust_scale = true;
    o.max_iterations = 200;
    const AlignmentResult r = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
    EXPECT_NEAR(r.scale, scale, 1e-7);
    expect_recovered(r, truth);
    o.adjust_scale = false;
    EXPECT_EQ(icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o).scale, 1.0);
  }
}

TEST(Icp, LocksConfineTheMotion) {
  const geom::PointCloud reference = as_cloud(surface_vertices("4", 3.0));
  // Truth: a rotation about z and an x/y shift: locking rx, ry and tz loses nothing.
  const Eigen::Matrix4d truth = small_pose(5.0, {0, 0, 1}, {3, -2, 0});
  const std::vector<Eigen::Vector3d> compared = transform_points(truth.inverse(), reference.points);
  for (IcpOptions::Kind kind : {IcpOptions::PointToPoint, IcpOptions::PointToPlane}) {
    IcpOptions o;
    o.kind = kind;
    o.max_iterations = 100;
    o.lock_rx = o.lock_ry = true;
    o.lock_tz = true;
    const Eigen::Matrix4d tilted = small_pose(2.0, {1, 0, 0}, {0, 0, 1.5});
    const AlignmentResult r = icp(compared, reference, tilted, o);
    // The tilt about x and the z offset of the initial pose survive untouched: the
    // rotation axis stays z, and the compared centroid keeps its z.
    const Eigen::Matrix3d relative =
        r.matrix.topLeftCorner<3, 3>() * tilted.topLeftCorner<3, 3>().transpose();
    const Eigen::AngleAxisd aa(relative);
    EXPECT_GT(std::abs(aa.axis().z()), 1.0 - 1e-9);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : compared) mean += p;
    mean /= compared.size();
    const double z_before = (tilted * mean.homogeneous()).z();
    const double z_after = (r.matrix * mean.homogeneous()).z();
    EXPECT_NEAR(z_after, z_before, 1e-9);
    // Without the tilt, the locked solve still finds the truth.
    expect_recovered(icp(compared, reference, Eigen::Matrix4d::Identity(), o), truth);
  }
}

TEST(Icp, PlanarReferenceGetsNoUpdateAlongTheUnconstrainedDirections) {
  // Point-to-plane on a plane fixes only the normal offset and the two tilts; sliding and
  // spinning in the plane are unconstrained and must stay exactly as they were.
  geom::PointCloud plane;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) plane.points.emplace_back(2.0 * i, 2.0 * j, 0.0);
  }
  plane.normals.assign(plane.points.size(), Eigen::Vector3d::UnitZ());
  std::vector<Eigen::Vector3d> lifted = plane.points;
  for (Eigen::Vector3d& p : lifted) p.z() += 2.5;
  const AlignmentResult r = icp(lifted, plane, Eigen::Matrix4d::Identity());
  EXPECT_TRUE(r.matrix.allFinite());
  EXPECT_NEAR(r.matrix(2, 3), -2.5, 1e-9);
  EXPECT_NEAR(r.matrix(0, 3), 0.0, 1e-9);
  EXPECT_NEAR(r.matrix(1, 3), 0.0, 1e-9);
  EXPECT_LT(rotation_angle_deg(r.matrix), 1e-9);
}

TEST(Icp, IterationCapIsReportedAsNotConverged) {
  const Case c = make_case("5", 5.0, small_pose(5.0, {1, 2, 0}, {3, 3, 3}));
  IcpOptions o;
  o.kind = IcpOptions::PointToPoint;
  o.max_iterations = 2;
  const AlignmentResult r = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  o.max_iterations = 0;
  const AlignmentResult none = icp(c.compared, c.reference, Eigen::Matrix4d::Identity(), o);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.matrix, Eigen::Matrix4d::Identity());
  EXPECT_GT(none.rms_mm, 1.0);
}

TEST(Icp, BadInputIsRejected) {
  const geom::PointCloud ref = as_cloud(surface_vertices("1", 10.0));
  const std::vector<Eigen::Vector3d> cmp = ref.points;
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  EXPECT_THROW(icp({}, ref, id), InputError);
  EXPECT_THROW(icp(cmp, as_cloud({{0, 0, 0}, {1, 0, 0}}), id), InputError);
  std::vector<Eigen::Vector3d> nan = cmp;
  nan[3].x() = NAN;
  EXPECT_THROW(icp(nan, ref, id), InputError);
  geom::PointCloud bad_normals = ref;
  bad_normals.normals.assign(3, Eigen::Vector3d::UnitZ());
  EXPECT_THROW(icp(cmp, bad_normals, id), InputError);
  Eigen::Matrix4d mirror = id;
  mirror(0, 0) = -1;
  EXPECT_THROW(icp(cmp, ref, mirror), InputError);
  Eigen::Matrix4d shear = id;
  shear(0, 1) = 0.2;
  EXPECT_THROW(icp(cmp, ref, shear), InputError);
  auto with = [&](auto change) {
    IcpOptions o;
    change(o);
    return o;
  };
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.final_overlap = 0.0; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.final_overlap = 1.5; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.max_iterations = -1; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.rms_decrease = -1; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.loss_scale_mm = 0; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.threads = -2; })), InputError);
  EXPECT_THROW(icp(cmp, ref, id, with([](IcpOptions& o) { o.max_correspondence_mm = 0; })),
               InputError);
  // Nothing within reach at the initial pose.
  const Eigen::Matrix4d far = make_transform(Eigen::Matrix3d::Identity(), {1000, 0, 0});
  EXPECT_THROW(icp(cmp, ref, far, with([](IcpOptions& o) { o.max_correspondence_mm = 5; })),
               InputError);
}

}  // namespace
}  // namespace tactile::eval
