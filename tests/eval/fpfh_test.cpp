// Our FPFH (libeval/src/fpfh.hpp): the pair features in closed form, invariance under rigid
// motion, the documented normalisation, and PCL's FPFHEstimation as an independent
// reference (compiled only when PCL is found).
#include "fpfh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "point_kd_tree.hpp"
#include "point_normals.hpp"
#include "voxel_downsample.hpp"

#ifdef TACTILE_HAVE_PCL
#pragma GCC diagnostic ignored "-Warray-bounds"  // Eigen inside PCL's templates (GCC 12)
#include <pcl/features/fpfh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#endif

namespace tactile::eval::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInvarianceTolerance = 1e-9;

// A bowl z = 0.02 (x^2 + y^2) + small ripples over a jittered grid (mm): curved in every
// direction so that neighbourhoods differ, with normals towards the centroid well defined.
std::vector<Eigen::Vector3d> bowl(std::uint64_t seed, int side = 24, double spacing = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double x = (i - side / 2) * spacing + jitter(rng);
      const double y = (j - side / 2) * spacing + jitter(rng);
      points.emplace_back(x, y,
                          0.02 * (x * x + y * y) + 0.3 * std::sin(0.7 * x) * std::cos(0.4 * y));
    }
  }
  return points;
}

struct Described {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<Fpfh> features;
};

Described describe(const std::vector<Eigen::Vector3d>& points, double normal_radius,
                   double feature_radius) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  const PointKdTree tree(points);
  const RadiusNormals n = estimate_normals_in_radius(points, tree, normal_radius, centroid);
  Described d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!n.valid[i]) continue;
    d.points.push_back(points[i]);
    d.normals.push_back(n.normals[i]);
  }
  d.features = compute_fpfh(d.points, d.normals, PointKdTree(d.points), feature_radius);
  return d;
}

TEST(Fpfh, PairFeaturesMatchTheirClosedForm) {
  // Source p1 = 0 with n1 = (sin g, 0, cos g) tilted towards p2 = (2, 0, 0), whose normal
  // n2 = (0, sin h, cos h) is perpendicular to the line: |n1 . e| > |n2 . e|, so p1 is
  // the source, e = x, u = n1, v = e x u / |e x u| = (0, -1, 0), w = u x v = (cos g, 0,
  // -sin g); alpha = v . n2 = -sin h, phi = u . e = sin g, theta = atan2(w . n2, u . n2)
  // = atan2(-sin g cos h, cos g cos h) = -g.
  const double g = 0.3;
  const double h = 0.5;
  const Eigen::Vector3d p1(0, 0, 0), p2(2, 0, 0);
  const Eigen::Vector3d n1(std::sin(g), 0, std::cos(g)), n2(0, std::sin(h), std::cos(h));
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped);
    PairFeatures f;
    ASSERT_TRUE(swapped ? pair_features(p2, n2, p1, n1, &f) : pair_features(p1, n1, p2, n2, &f));
    EXPECT_NEAR(f.alpha, -std::sin(h), 1e-15);
    EXPECT_NEAR(f.phi, std::sin(g), 1e-15);
    EXPECT_NEAR(f.theta, -g, 1e-15);
    EXPECT_NEAR(f.distance, 2.0, 1e-15);
  }
  // Undefined pairs: coincident points, and a source normal along the joining line.
  PairFeatures f;
  EXPECT_FALSE(pair_features(p1, n1, p1, n2, &f));
  EXPECT_FALSE(pair_features(p1, Eigen::Vector3d::UnitX(), p2, n2, &f));
  EXPECT_EQ(f.alpha, 0.0);
}

TEST(Fpfh, BinsCoverTheRangeAndClampTheEnds) {
  EXPECT_EQ(fpfh_bin(-1.0, -1.0, 1.0), 0);
  EXPECT_EQ(fpfh_bin(1.0, -1.0, 1.0), kFpfhBinsPerFeature - 1);
  EXPECT_EQ(fpfh_bin(0.0, -1.0, 1.0), 5);
  EXPECT_EQ(fpfh_bin(-1.0 + 2.0 / 11.0 + 1e-12, -1.0, 1.0), 1);
  EXPECT_EQ(fpfh_bin(7.0, -kPi, kPi), kFpfhBinsPerFeature - 1);
}

TEST(Fpfh, HistogramsAreUnchangedByARigidMotion) {
  const std::vector<Eigen::Vector3d> points = bowl(7);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(120.0, -35.5, 7.25);
  std::vector<Eigen::Vector3d> moved;
  for (const Eigen::Vector3d& p : points) moved.push_back(r * p + t);
  const Described a = describe(points, 2.0, 5.0);
  const Described b = describe(moved, 2.0, 5.0);
  ASSERT_EQ(a.features.size(), b.features.size());
  ASSERT_GT(a.features.size(), 400u);
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_LT((r * a.normals[i] - b.normals[i]).norm(), 1e-12) << "normal " << i;
    for (int k = 0; k < kFpfhBins; ++k) {
      ASSERT_NEAR(a.features[i][k], b.features[i][k], kInvarianceTolerance)
          << "point " << i << " bin " << k;
    }
  }
}

TEST(Fpfh, EachBlockSumsToOneHundred) {
  const Described d = describe(bowl(3), 2.0, 5.0);
  std::size_t described = 0;
  for (const Fpfh& f : d.features) {
    double total = 0.0;
    for (int block = 0; block < 3; ++block) {
      double sum = 0.0;
      for (int b = 0; b < kFpfhBinsPerFeature; ++b) {
        EXPECT_GE(f[block * kFpfhBinsPerFeature + b], 0.0);
        sum += f[block * kFpfhBinsPerFeature + b];
      }
      EXPECT_NEAR(sum, kFpfhBlockSum, 1e-9);
      total += sum;
    }
    EXPECT_NEAR(total, 3 * kFpfhBlockSum, 1e-9);
    ++described;
  }
  EXPECT_EQ(described, d.points.size());
}

TEST(Fpfh, AnIsolatedPointHasAnEmptyHistogram) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {0.5, 0, 0.01}, {0, 0.5, 0.02}, {50, 50, 50}};
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::UnitZ());
  const std::vector<Fpfh> f = compute_fpfh(points, normals, PointKdTree(points), 2.0);
  for (double v : f[3]) EXPECT_EQ(v, 0.0);
}

TEST(VoxelDownsample, GivesOneCentroidPerOccupiedVoxelInVoxelOrder) {
  const std::vector<Eigen::Vector3d> points = {
      {0.1, 0.1, 0.1}, {0.3, 0.5, 0.9}, {1.5, 0.2, 0.2}, {-0.5, 0.0, 0.0}, {0.2, 0.2, 5.5}};
  const std::vector<Eigen::Vector3d> down = voxel_downsample(points, 1.0);
  ASSERT_EQ(down.size(), 4u);
  EXPECT_EQ(down[0], Eigen::Vector3d(-0.5, 0.0, 0.0));            // voxel (-1, 0, 0)
  EXPECT_TRUE(down[1].isApprox(Eigen::Vector3d(0.2, 0.3, 0.5)));  // (0, 0, 0): two points
  EXPECT_EQ(down[2], Eigen::Vector3d(1.5, 0.2, 0.2));             // (1, 0, 0)
  EXPECT_EQ(down[3], Eigen::Vector3d(0.2, 0.2, 5.5));             // (0, 0, 5): z sorts first
}

TEST(PointKdTree, RadiusSearchFindsExactlyThePointsInTheBall) {
  const std::vector<Eigen::Vector3d> points = bowl(11);
  const PointKdTree tree(points);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  for (std::size_t q = 0; q < points.size(); q += 37) {
    tree.within_radius(points[q], 2.5, &idx, &d2);
    std::vector<std::uint32_t> brute;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if ((points[i] - points[q]).squaredNorm() <= 2.5 * 2.5) brute.push_back(i);
    }
    std::sort(idx.begin(), idx.end());
    EXPECT_EQ(idx, brute);
  }
}

#ifdef TACTILE_HAVE_PCL
// PCL's FPFHEstimation (float) on the same points and normals. Bins agree to float
// precision except where a pair's feature falls within float rounding of a bin edge, which
// moves one pair's count to the next bin: allow a few such points.
TEST(Fpfh, AgreesWithPclFpfhEstimation) {
  const Described d = describe(bowl(5), 2.0, 5.0);
  pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    pcl::PointNormal p;
    p.x = static_cast<float>(d.points[i].x());
    p.y = static_cast<float>(d.points[i].y());
    p.z = static_cast<float>(d.points[i].z());
    p.normal_x = static_cast<float>(d.normals[i].x());
    p.normal_y = static_cast<float>(d.normals[i].y());
    p.normal_z = static_cast<float>(d.normals[i].z());
    cloud->push_back(p);
  }
  // Ours on exactly the float coordinates PCL sees.
  std::vector<Eigen::Vector3d> fp, fn;
  for (const pcl::PointNormal& p : *cloud) {
    fp.emplace_back(p.x, p.y, p.z);
    fn.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  const std::vector<Fpfh> ours = compute_fpfh(fp, fn, PointKdTree(fp), 5.0);

  pcl::FPFHEstimation<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(cloud);
  fpfh.setSearchMethod(
      pcl::search::KdTree<pcl::PointNormal>::Ptr(new pcl::search::KdTree<pcl::PointNormal>));
  fpfh.setRadiusSearch(5.0);
  pcl::PointCloud<pcl::FPFHSignature33> theirs;
  fpfh.compute(theirs);
  ASSERT_EQ(theirs.size(), ours.size());
  // PCL's layout is (theta, alpha, phi); ours (alpha, phi, theta).
  const int pcl_block_of_ours[3] = {1, 2, 0};
  std::size_t close = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    double max_diff = 0.0;
    for (int block = 0; block < 3; ++block) {
      for (int b = 0; b < kFpfhBinsPerFeature; ++b) {
        const double mine = ours[i][block * kFpfhBinsPerFeature + b];
        const double pcl_value =
            theirs[i].histogram[pcl_block_of_ours[block] * kFpfhBinsPerFeature + b];
        max_diff = std::max(max_diff, std::abs(mine - pcl_value));
      }
    }
    worst = std::max(worst, max_diff);
    close += max_diff < 1e-3;
  }
  std::printf(
      "[pcl fpfh] %zu of %zu histograms within 1e-3 of PCL's in every bin; worst bin "
      "difference %.3g\n",
      close, ours.size(), worst);
  EXPECT_GE(close, ours.size() * 95 / 100) << "worst bin difference " << worst;
  EXPECT_LT(worst, 5.0);
}
#else
TEST(Fpfh, AgreesWithPclFpfhEstimation) {
  GTEST_SKIP() << "PCL not found at configure time: no independent FPFH reference";
}
#endif

}  // namespace
}  // namespace tactile::eval::detail
