// Our RANSAC with pre-rejection (libeval/src/ransac_prerejective.hpp) and the feature
// strategy built on it (feature_alignment.hpp): a known motion is recovered, the edge
// test prunes samples, and the result is the same for a seed whatever the thread count.
#include "ransac_prerejective.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "feature_alignment.hpp"
#include "tactile/eval/rigid_transform.hpp"

namespace tactile::eval::detail {
namespace {

constexpr double kMaxRmsMm = 1.0;  // a coarse pose: about one voxel

// An asymmetric rippled bowl sampled densely (mm).
std::vector<Eigen::Vector3d> surface(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6000; ++i) {
    const double x = u(rng);
    const double y = u(rng);
    points.emplace_back(x, y,
                        0.02 * (x * x + y * y) +
                            1.5 * std::sin(0.35 * x + 0.2) * std::cos(0.25 * y) + 0.04 * x * y);
  }
  return points;
}

FeatureAlignmentParams params() {
  FeatureAlignmentParams p;
  p.voxel_mm = 1.0;
  p.normal_radius_mm = 2.0;
  p.feature_radius_mm = 5.0;
  p.max_correspondence_mm = 2.5;
  p.iterations = 2000;
  p.seed = 3;
  return p;
}

double rms_after(const Eigen::Matrix4d& pose, const std::vector<Eigen::Vector3d>& compared,
                 const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < compared.size(); ++i) {
    sum += (pose.topLeftCorner<3, 3>() * compared[i] + pose.topRightCorner<3, 1>() - truth[i])
               .squaredNorm();
  }
  return std::sqrt(sum / compared.size());
}

TEST(RansacPrerejective, RecoversAKnownMotionFromFeatures) {
  const std::vector<Eigen::Vector3d> reference = surface(1);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.2, Eigen::Vector3d(0.2, 0.9, -0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(40.0, -12.0, 5.0);
  std::vector<Eigen::Vector3d> compared;  // reference = r^T (compared - t)
  for (const Eigen::Vector3d& p : reference) compared.push_back(r * p + t);
  const FeatureAlignment f = align_by_features(compared, reference, params());
  ASSERT_TRUE(f.found);
  EXPECT_GT(f.compared_keypoints, 300u);
  EXPECT_LT(rms_after(f.pose, compared, reference), kMaxRmsMm);
}

TEST(RansacPrerejective, SameSeedSameBytesWhateverTheThreadCount) {
  const std::vector<Eigen::Vector3d> reference = surface(2);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> compared;
  for (const Eigen::Vector3d& p : reference) compared.push_back(r * p + Eigen::Vector3d(1, 2, 3));
  FeatureAlignment one, two;
  tbb::task_arena(1).execute([&] { one = align_by_features(compared, reference, params()); });
  tbb::task_arena(2).execute([&] { two = align_by_features(compared, reference, params()); });
  ASSERT_TRUE(one.found);
  EXPECT_EQ(one.pose, two.pose);
  FeatureAlignmentParams other = params();
  other.seed = 4;
  const FeatureAlignment three = align_by_features(compared, reference, other);
  ASSERT_TRUE(three.found);
  EXPECT_LT(rms_after(three.pose, compared, reference), kMaxRmsMm);
}

// Keypoints with identical features everywhere: every correspondence is a guess, so most
// samples fail the edge-length test, and no hypothesis reaches the inlier fraction on
// points that do not overlap.
TEST(RansacPrerejective, EdgeTestPrunesAndNothingIsAcceptedWithoutOverlap) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::vector<Eigen::Vector3d> source, target;
  for (int i = 0; i < 60; ++i) source.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 60; ++i) target.emplace_back(u(rng) + 1000.0, u(rng), u(rng));
  Fpfh flat;
  flat.fill(100.0 / 11.0);
  const std::vector<Fpfh> features(60, flat);
  RansacParams p;
  p.iterations = 500;
  p.max_correspondence_mm = 0.5;
  const RansacResult result = ransac_prerejective(source, features, target, features, p);
  EXPECT_FALSE(result.found);
  EXPECT_GT(result.prerejected, 400);
}

TEST(RansacPrerejective, NearestFeaturesAreSortedByHistogramDistance) {
  std::vector<Fpfh> target(4);
  for (int j = 0; j < 4; ++j) target[j].fill(static_cast<double>(j));
  std::vector<Fpfh> source(1);
  source[0].fill(2.2);
  const auto nn = nearest_features(source, target, 3);
  ASSERT_EQ(nn.size(), 1u);
  EXPECT_EQ(nn[0], (std::vector<std::uint32_t>{2, 3, 1}));
}

}  // namespace
}  // namespace tactile::eval::detail
