#include "tactile/eval/coarse_alignment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "alignment_test_support.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/grid_solid.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::eval {
namespace {

using testing::as_cloud;
using testing::kPi;
using testing::random_pose;
using testing::read_shared_cloud;
using testing::shared_pcl_meshes;
using testing::surface_vertices;

constexpr double kMaxRotationErrorDeg = 0.01;
constexpr double kMaxTranslationErrorMm = 1e-3;

// RMS distance from each moved compared point to the nearest reference point (brute
// force: an independent check of the aligned pose).
double nearest_rms(const std::vector<Eigen::Vector3d>& compared, const Eigen::Matrix4d& m,
                   const std::vector<Eigen::Vector3d>& reference) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : transform_points(m, compared)) {
    double best = INFINITY;
    for (const Eigen::Vector3d& q : reference) best = std::min(best, (p - q).squaredNorm());
    sum += best;
  }
  return std::sqrt(sum / compared.size());
}

// The proper symmetries of the height-field solids (W x D footprint, axis through the
// footprint centre): surfaces 1 and 2 are unchanged by quarter turns about the vertical
// axis, 4 and 5 by half turns, 3 by none.
int symmetry_order(const std::string& name) {
  if (name == "1" || name == "2") return 4;
  if (name == "4" || name == "5") return 2;
  return 1;
}

// Whether `delta` (recovered o truth^-1, in the reference frame) is one of the shape's
// symmetries: a turn by a multiple of 360/order degrees about the vertical axis through
// `centre`, to the test's tolerances.
bool is_symmetry(const Eigen::Matrix4d& delta, int order, const Eigen::Vector3d& centre) {
  for (int k = 0; k < order; ++k) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(2.0 * kPi * k / order, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix4d sym = make_transform(r, centre - r * centre);
    const TransformDifference d = transform_difference(delta, sym);
    if (d.rotation_deg <= kMaxRotationErrorDeg && d.translation_mm <= kMaxTranslationErrorMm) {
      return true;
    }
  }
  return false;
}

TEST(AutoAlign, RecoversThesisSurfacesFromAnyPose) {
  std::mt19937_64 rng(2024);
  double worst_rotation = 0.0, worst_translation = 0.0;
  for (const char* name : {"1", "2", "3", "4", "5"}) {
    const std::vector<Eigen::Vector3d> ref = surface_vertices(name, 4.0);
    Eigen::Vector3d lo = ref[0], hi = ref[0];
    for (const Eigen::Vector3d& p : ref) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
    for (int trial = 0; trial < 2; ++trial) {
      // Angles from 20 to 180 degrees about random axes; the first trial of each surface
      // is beyond 90 degrees.
      const Eigen::Matrix4d truth = random_pose(rng, trial == 0 ? 95.0 : 20.0, 180.0, 100.0);
      SCOPED_TRACE(std::string("surface ") + name + ", trial " + std::to_string(trial) +
                   ", angle " + std::to_string(rotation_angle_deg(truth)));
      const geom::PointCloud cmp = as_cloud(transform_points(truth.inverse(), ref));
      // Both strategies run; on a complete copy the axes win, so the feature strategy
      // gets a small RANSAC budget to keep the test fast.
      CoarseOptions o;
      o.ransac_iterations = 300;
      const AlignmentResult r = auto_align(cmp, as_cloud(ref), o);
      EXPECT_LT(r.rms_mm, 1e-6);
      EXPECT_LT(nearest_rms(cmp.points, r.matrix, ref), 1e-6);
      // Symmetric shapes: the recovered pose may differ from the truth by a symmetry.
      const Eigen::Matrix4d delta = r.matrix * truth.inverse();
      EXPECT_TRUE(is_symmetry(delta, symmetry_order(name), centre)) << r.method;
      if (symmetry_order(name) == 1) {
        const TransformDifference d = transform_difference(r.matrix, truth);
        worst_rotation = std::max(worst_rotation, d.rotation_deg);
        worst_translation = std::max(worst_translation, d.translation_mm);
      }
    }
  }
  std::printf("surface 3 (no symmetry): worst error %.3g deg, %.3g mm\n", worst_rotation,
              worst_translation);
}

TEST(AutoAlign, RecoversAMovedBunnyScan) {
  const auto bunny = read_shared_cloud(shared_pcl_meshes() + "/bun0.pcd", 1000.0);
  if (!bunny) GTEST_SKIP() << "no " << shared_pcl_meshes() << "/bun0.pcd (PCL's bunny)";
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::Matrix4d truth = random_pose(rng, 90.0, 180.0, 100.0);
    const geom::PointCloud cmp = as_cloud(transform_points(truth.inverse(), *bunny));
    CoarseOptions o;
    o.ransac_iterations = 500;
    const AlignmentResult r = auto_align(cmp, as_cloud(*bunny), o);
    const TransformDifference d = transform_difference(r.matrix, truth);
    std::printf("moved bunny: %s, error %.3g deg, %.3g mm\n", r.method.c_str(), d.rotation_deg,
                d.translation_mm);
    EXPECT_LE(d.rotation_deg, kMaxRotationErrorDeg) << r.method;
    EXPECT_LE(d.translation_mm, kMaxTranslationErrorMm) << r.method;
  }
}

// Two real scans of the bunny from viewpoints 45 degrees apart (PCL's bun0.pcd and
// bun4.pcd: subsets of the Stanford scans bun000 and bun045, in their scanner frames).
// The Stanford repository's bun.conf registers bun045 into bun000's frame with
// t = (-0.0520211, -0.000383981, -0.0109223) m and quaternion (x y z w) =
// (0.00548449, -0.294635, -0.0038555, 0.955586): 34.3 degrees about the vertical axis.
// Read as p0 = conj(q) p45 conj(q)^-1 + t (the reading under which that translation
// brings the views together), it is the pose auto_align must find, from any start.
Eigen::Matrix4d stanford_bun045_to_bun000() {
  const Eigen::Quaterniond q(0.955586, 0.00548449, -0.294635, -0.0038555);
  return make_transform(q.normalized().conjugate().toRotationMatrix(),
                        1000.0 * Eigen::Vector3d(-0.0520211, -0.000383981, -0.0109223));
}

TEST(AutoAlign, AlignsTwoPartiallyOverlappingBunnyViews) {
  const auto view0 = read_shared_cloud(shared_pcl_meshes() + "/bun0.pcd", 1000.0);
  const auto view45 = read_shared_cloud(shared_pcl_meshes() + "/bun4.pcd", 1000.0);
  if (!view0 || !view45) GTEST_SKIP() << "no bun0.pcd/bun4.pcd in " << shared_pcl_meshes();
  // Point spacing of the scans: median nearest-neighbour distance (about 6 mm).
  std::vector<double> gaps;
  for (std::size_t i = 0; i < view0->size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < view0->size(); ++j) {
      if (j != i) best = std::min(best, ((*view0)[i] - (*view0)[j]).squaredNorm());
    }
    gaps.push_back(std::sqrt(best));
  }
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double spacing = gaps[gaps.size() / 2];

  const Eigen::Matrix4d stanford = stanford_bun045_to_bun000();
  std::mt19937_64 rng(45);
  for (int trial = 0; trial < 2; ++trial) {
    // The 45-degree view, moved far away and turned by more than 90 degrees.
    const Eigen::Matrix4d moved = random_pose(rng, 90.0, 180.0, 100.0);
    const geom::PointCloud cmp = as_cloud(transform_points(moved.inverse(), *view45));
    CoarseOptions coarse;
    coarse.overlap = 0.8;  // each view sees parts of the bunny the other does not
    IcpOptions fine;
    fine.final_overlap = 0.8;
    const AlignmentResult r = auto_align(cmp, as_cloud(*view0), coarse, fine);
    const TransformDifference d = transform_difference(r.matrix, stanford * moved);
    std::printf(
        "bunny views: %s, trimmed RMS %.3f mm (spacing %.3f mm), %.3f deg and %.3f mm "
        "from the Stanford pose\n",
        r.method.c_str(), r.rms_mm, spacing, d.rotation_deg, d.translation_mm);
    EXPECT_LT(r.rms_mm, 0.6 * spacing);
    EXPECT_LT(d.rotation_deg, 1.0);
    EXPECT_LT(d.translation_mm, 2.0);
  }
}

TEST(CoarseAlign, EachStrategyAloneFindsTheBasin) {
  std::mt19937_64 rng(11);
  const std::vector<Eigen::Vector3d> ref = surface_vertices("3", 4.0);
  const Eigen::Matrix4d truth = random_pose(rng, 120.0, 170.0, 100.0);
  const geom::PointCloud cmp = as_cloud(transform_points(truth.inverse(), ref));
  for (bool features : {false, true}) {
    CoarseOptions o;
    o.try_principal_axes = !features;
    o.try_features = features;
    const AlignmentResult coarse = coarse_align(cmp, as_cloud(ref), o);
    EXPECT_EQ(coarse.method.find(features ? "coarse: fpfh" : "coarse: principal"), 0u)
        << coarse.method;
    const TransformDifference d = transform_difference(coarse.matrix, truth);
    EXPECT_LT(d.rotation_deg, 1.0) << coarse.method;
    EXPECT_LT(d.translation_mm, 2.0) << coarse.method;
  }
}

TEST(AutoAlign, PrefersThePoseThatKeepsTheNormalsOfAnOpenSurface) {
  // The open top of thesis surface 3 maps onto itself under a half turn about y (same
  // points, normals reversed): RMS alone cannot choose; the normals must.
  const auto field = geom::reference_height_field("3");
  const geom::Mesh top = geom::triangulate_grid(geom::sample_height_field(*field, 2.0), false);
  SamplingOptions sampling;
  sampling.count = 4000;
  const geom::PointCloud reference = sample_mesh(top, sampling);
  sampling.seed = 7;
  const Eigen::Matrix4d truth = make_transform(Eigen::Matrix3d::Identity(), {-40, 0, -5});
  const geom::PointCloud moved = transform_cloud(truth.inverse(), sample_mesh(top, sampling));
  const AlignmentResult r = auto_align(moved, reference);
  const TransformDifference d = transform_difference(r.matrix, truth);
  EXPECT_LT(d.rotation_deg, 1.0) << r.method;
  EXPECT_LT(d.translation_mm, 1.0) << r.method;
}

TEST(CoarseAlign, BadInputIsRejected) {
  const geom::PointCloud ref = as_cloud(surface_vertices("1", 10.0));
  EXPECT_THROW(coarse_align(as_cloud({{0, 0, 0}}), ref), InputError);
  EXPECT_THROW(coarse_align(ref, as_cloud({})), InputError);
  geom::PointCloud nan = ref;
  nan.points[2].z() = NAN;
  EXPECT_THROW(coarse_align(nan, ref), InputError);
  CoarseOptions none;
  none.try_principal_axes = none.try_features = false;
  EXPECT_THROW(coarse_align(ref, ref, none), InputError);
  CoarseOptions overlap;
  overlap.overlap = 0.0;
  EXPECT_THROW(coarse_align(ref, ref, overlap), InputError);
  IcpOptions bad;
  bad.final_overlap = 2.0;
  EXPECT_THROW(auto_align(ref, ref, {}, bad), InputError);
}

}  // namespace
}  // namespace tactile::eval
