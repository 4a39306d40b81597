// Placement alignment (placement_alignment.hpp): ICP from a nominal placement known within
// a stated uncertainty, and the fallback to the automatic alignment when the result
// contradicts it; the tie report of the automatic alignment on a periodic surface.
#include "tactile/eval/placement_alignment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "alignment_test_support.hpp"
#include "tactile/eval/coarse_alignment.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using testing::as_cloud;
using testing::kPi;
using testing::surface_vertices;

Eigen::Vector3d centroid_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) c += p;
  return c / static_cast<double>(points.size());
}

// Area-uniform samples of thesis surface 3 (a closed solid), seeded.
geom::PointCloud surface3_sample(std::size_t count, std::uint64_t seed) {
  geom::ReferenceSurfaceOptions mesh;
  mesh.resolution_mm = 1.0;
  return sample_mesh(geom::make_reference_surface("3", mesh), {count, 0.0, seed, true});
}

double rotation_deg(const Eigen::Matrix4d& m) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).angle() * 180.0 / kPi;
}

TEST(PlacementAlignment, DrawsHaveTheStatedSpreadAndRepeatPerSeed) {
  PlacementUncertainty u;
  u.sigma_mm = 3.0;
  u.sigma_deg = 2.0;
  const Eigen::Vector3d pivot(10.0, -5.0, 2.0);
  double sum_shift2 = 0.0, sum_angle2 = 0.0;
  const int draws = 4000;
  for (int k = 0; k < draws; ++k) {
    u.seed = static_cast<std::uint64_t>(k + 1);
    const Eigen::Matrix4d m = perturbed_placement(Eigen::Matrix4d::Identity(), pivot, u);
    // The rotation acts about the pivot: the pivot moves by the translation draw alone.
    const Eigen::Vector3d moved = m.topLeftCorner<3, 3>() * pivot + m.topRightCorner<3, 1>();
    sum_shift2 += (moved - pivot).squaredNorm();
    sum_angle2 += std::pow(rotation_deg(m), 2);
  }
  // E|shift|^2 = 3 sigma^2 per axis sum; E angle^2 = sigma_deg^2 (|N(0, sigma)|).
  EXPECT_NEAR(std::sqrt(sum_shift2 / draws / 3.0), 3.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum_angle2 / draws), 2.0, 0.07);
  u.seed = 7;
  EXPECT_TRUE(perturbed_placement(Eigen::Matrix4d::Identity(), pivot, u)
                  .isApprox(perturbed_placement(Eigen::Matrix4d::Identity(), pivot, u)));
}

TEST(PlacementAlignment, RejectsANegativeSigma) {
  PlacementUncertainty u;
  u.sigma_mm = -1.0;
  EXPECT_THROW(perturbed_placement(Eigen::Matrix4d::Identity(), Eigen::Vector3d::Zero(), u),
               InputError);
}

// The compared points lie where the nominal placement says: ICP from the perturbed start
// comes back to it, and no fallback fires.
TEST(PlacementAlignment, RecoversTheNominalPoseOfSurface3) {
  const geom::PointCloud reference = surface3_sample(100000, 1);
  const geom::PointCloud compared = surface3_sample(20000, 2);
  const std::vector<Eigen::Vector3d>& compared_points = compared.points;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlacementUncertainty u;
    u.seed = seed;
    const AlignmentResult r =
        placement_align(compared, reference, Eigen::Matrix4d::Identity(), u, {}, {});
    EXPECT_TRUE(r.fallback.empty()) << r.fallback;
    EXPECT_EQ(r.method.rfind("placement (3 mm, 2 deg) + icp", 0), 0u) << r.method;
    const Eigen::Vector3d c = centroid_of(compared_points);
    const Eigen::Vector3d moved =
        r.matrix.topLeftCorner<3, 3>() * c + r.matrix.topRightCorner<3, 1>();
    EXPECT_LT((moved - c).norm(), 0.2) << "seed " << seed;
    EXPECT_LT(rotation_deg(r.matrix), 0.2) << "seed " << seed;
  }
}

// The user's placement is 30 mm off (10 sigma). Wherever the ICP ends, the result must be
// the true pose, and a pose that far from the placement is named in the method.
TEST(PlacementAlignment, NamesAResultFarOutsideTheStatedUncertainty) {
  const geom::PointCloud reference = surface3_sample(100000, 1);
  const Eigen::Vector3d offset(30.0, 0.0, 0.0);
  geom::PointCloud compared = surface3_sample(20000, 2);
  const Eigen::Vector3d c = centroid_of(compared.points);
  for (Eigen::Vector3d& p : compared.points) p += offset;
  const AlignmentResult r =
      placement_align(compared, reference, Eigen::Matrix4d::Identity(), {}, {}, {});
  const Eigen::Vector3d moved =
      r.matrix.topLeftCorner<3, 3>() * (c + offset) + r.matrix.topRightCorner<3, 1>();
  EXPECT_LT((moved - c).norm(), 0.5) << r.method;
  if (r.fallback.empty()) {
    EXPECT_NE(r.method.find("more than 4 sigma"), std::string::npos) << r.method;
  } else {
    EXPECT_NE(r.method.find("placement (3 mm, 2 deg) -> auto"), std::string::npos) << r.method;
  }
}

// The object really stands turned by a half turn: ICP from the stated placement stays in
// the wrong basin (surface 3 has no symmetry), and the automatic alignment, which fits
// better, replaces it.
TEST(PlacementAlignment, FallsBackToAutomaticAlignmentWhenItFitsBetter) {
  const geom::PointCloud reference = surface3_sample(100000, 1);
  geom::PointCloud compared = surface3_sample(20000, 2);
  const Eigen::Vector3d c = centroid_of(compared.points);
  const Eigen::Matrix3d half = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3d& p : compared.points) p = c + half * (p - c);
  for (Eigen::Vector3d& n : compared.normals) n = half * n;
  const AlignmentResult r =
      placement_align(compared, reference, Eigen::Matrix4d::Identity(), {}, {}, {});
  EXPECT_FALSE(r.fallback.empty()) << r.method;
  EXPECT_NE(r.method.find("placement (3 mm, 2 deg) -> auto"), std::string::npos) << r.method;
  // Back to the truth: the half turn undone.
  EXPECT_NEAR(rotation_deg(r.matrix), 180.0, 0.5);
  EXPECT_LT(r.rms_mm, 0.3);
}

TEST(PlacementAlignment, IsAnEvaluationAlignMethod) {
  const geom::PointCloud reference = as_cloud(surface_vertices("3", 1.0));
  EvaluationOptions options;
  options.align = AlignMethod::Placement;
  options.hausdorff = false;
  options.thesis_octree = false;
  const EvaluationResult r =
      evaluate(Geometry(reference), Geometry(as_cloud(surface_vertices("3", 1.5))), options);
  EXPECT_NE(r.alignment.method.find("placement"), std::string::npos);
  EXPECT_LT(r.stats(Metric::C2C).mean, 0.6);
}

// A patch of a periodic wave matches the long wave one period away as well as where it
// was taken from: the automatic alignment must say that its answer is one of several.
TEST(AutoAlignTies, APeriodicPatchReportsItsTiedHypotheses) {
  const double period = 20.0;
  const auto wave = [&](double x, double y) {
    return 3.0 * std::sin(2.0 * kPi * x / period) * std::sin(2.0 * kPi * y / period);
  };
  std::vector<Eigen::Vector3d> reference, patch;
  for (double x = 0.0; x <= 100.0; x += 0.75) {
    for (double y = 0.0; y <= 100.0; y += 0.75) reference.emplace_back(x, y, wave(x, y));
  }
  for (double x = 40.0; x <= 60.0; x += 1.0) {
    for (double y = 40.0; y <= 60.0; y += 1.0) patch.emplace_back(x, y, wave(x, y));
  }
  const AlignmentResult r = auto_align(as_cloud(patch), as_cloud(reference));
  EXPECT_GT(r.tied_hypotheses, 0);
  EXPECT_GT(r.tie_offset_mm, 1.0);
  EXPECT_LT(r.rms_mm, 0.4);  // whichever period it chose, it fits (grid spacing floor)
}

// The thesis surface 3 has no symmetry: no tie.
TEST(AutoAlignTies, AnAsymmetricSurfaceHasNone) {
  std::vector<Eigen::Vector3d> moved;
  const Eigen::Matrix4d pose =
      make_transform(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                     Eigen::Vector3d(5.0, -3.0, 2.0));
  for (const Eigen::Vector3d& p : surface_vertices("3", 1.5)) {
    moved.push_back(pose.topLeftCorner<3, 3>() * p + pose.topRightCorner<3, 1>());
  }
  const AlignmentResult r = auto_align(as_cloud(moved), as_cloud(surface_vertices("3", 1.0)));
  EXPECT_EQ(r.tied_hypotheses, 0) << r.tie_offset_mm;
}

}  // namespace
}  // namespace tactile::eval
