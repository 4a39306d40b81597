#include "tactile/eval/point_pair_alignment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>

#include "alignment_test_support.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using testing::random_pose;

std::vector<Eigen::Vector3d> random_points(std::mt19937_64& rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(PointPairs, RigidFitRecoversAKnownPoseToRounding) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<Eigen::Vector3d> cmp = random_points(rng, 3 + trial, 50.0);
    const Eigen::Matrix4d truth = random_pose(rng, 0.0, 180.0, 100.0);
    const AlignmentResult r = align_point_pairs(cmp, transform_points(truth, cmp), false);
    const TransformDifference d = transform_difference(r.matrix, truth);
    EXPECT_LT(d.rotation_deg, 1e-9);
    EXPECT_LT(d.translation_mm, 1e-9);
    EXPECT_LT(r.rms_mm, 1e-10);
    EXPECT_EQ(r.residuals_mm.size(), cmp.size());
    EXPECT_EQ(r.scale, 1.0);
    EXPECT_EQ(r.method, "point pairs (rigid)");
  }
}

TEST(PointPairs, SimilarityFitRecoversScaleWhereRigidFitCannot) {
  std::mt19937_64 rng(8);
  const std::vector<Eigen::Vector3d> cmp = random_points(rng, 6, 30.0);
  Eigen::Matrix4d truth = random_pose(rng, 20.0, 160.0, 80.0);
  truth.topLeftCorner<3, 3>() *= 2.5;
  const std::vector<Eigen::Vector3d> ref = transform_points(truth, cmp);
  const AlignmentResult sim = align_point_pairs(cmp, ref, true);
  EXPECT_NEAR(sim.scale, 2.5, 1e-12);
  EXPECT_LT((sim.matrix - truth).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(sim.rms_mm, 1e-9);
  const AlignmentResult rigid = align_point_pairs(cmp, ref, false);
  EXPECT_EQ(rigid.scale, 1.0);
  EXPECT_GT(rigid.rms_mm, 10.0);
}

TEST(PointPairs, NoisyPairsMatchEigenUmeyamaAndReportTheirResiduals) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.3);
  const std::vector<Eigen::Vector3d> cmp = random_points(rng, 12, 40.0);
  const Eigen::Matrix4d truth = random_pose(rng, 30.0, 150.0, 60.0);
  std::vector<Eigen::Vector3d> ref = transform_points(truth, cmp);
  for (Eigen::Vector3d& p : ref) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  Eigen::Matrix3Xd src(3, cmp.size()), dst(3, cmp.size());
  for (std::size_t i = 0; i < cmp.size(); ++i) {
    src.col(i) = cmp[i];
    dst.col(i) = ref[i];
  }
  for (bool with_scale : {false, true}) {
    const AlignmentResult r = align_point_pairs(cmp, ref, with_scale);
    const Eigen::Matrix4d eigen_fit = Eigen::umeyama(src, dst, with_scale);
    EXPECT_LT((r.matrix - eigen_fit).cwiseAbs().maxCoeff(), 1e-9);
    double sum2 = 0.0;
    for (std::size_t i = 0; i < cmp.size(); ++i) {
      const double e = (transform_points(r.matrix, {cmp[i]})[0] - ref[i]).norm();
      EXPECT_NEAR(r.residuals_mm[i], e, 1e-12);
      sum2 += e * e;
    }
    EXPECT_NEAR(r.rms_mm, std::sqrt(sum2 / cmp.size()), 1e-12);
    EXPECT_GT(r.rms_mm, 0.1);  // the noise is there
  }
}

TEST(PointPairs, MirroredPairsGiveAProperRotationNotAReflection) {
  std::mt19937_64 rng(10);
  const std::vector<Eigen::Vector3d> cmp = random_points(rng, 8, 20.0);
  std::vector<Eigen::Vector3d> ref = cmp;
  for (Eigen::Vector3d& p : ref) p.x() = -p.x();
  const AlignmentResult r = align_point_pairs(cmp, ref, false);
  const Eigen::Matrix3d rotation = r.matrix.topLeftCorner<3, 3>();
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  EXPECT_GT(r.rms_mm, 1.0);  // no rotation can undo a mirror
}

TEST(PointPairs, BadInputIsRejectedWithTheReason) {
  const std::vector<Eigen::Vector3d> tri{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
  EXPECT_NE(error_of([&] {
              align_point_pairs({tri[0], tri[1]}, {tri[0], tri[1]}, false);
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              align_point_pairs(tri, {tri[0], tri[1]}, false);
            }).find("differ"),
            std::string::npos);
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}};
  EXPECT_NE(error_of([&] { align_point_pairs(line, line, false); }).find("collinear"),
            std::string::npos);
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(3, 4, 5));
  const std::vector<Eigen::Vector3d> spread{{0, 0, 0}, {9, 0, 0}, {0, 9, 0}, {0, 0, 9}};
  EXPECT_NE(error_of([&] { align_point_pairs(same, spread, false); }).find("coincide"),
            std::string::npos);
  std::vector<Eigen::Vector3d> nan = tri;
  nan[1].y() = NAN;
  EXPECT_NE(error_of([&] { align_point_pairs(nan, tri, false); }).find("NaN"), std::string::npos);
  // Collinear only on the reference side is just as undetermined.
  EXPECT_NE(error_of([&] {
              align_point_pairs(tri, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, false);
            }).find("degenerate"),
            std::string::npos);
}

TEST(PointPairsFile, ReadsHeaderCommentsAndAnyColumnOrder) {
  const std::string path = write_temp("pairs_header.csv",
                                      "# picked in the viewer\n"
                                      "rx,ry,rz,cx,cy,cz,label\n"
                                      "10,20,30, 1,2,3, a\n"
                                      "\n"
                                      "11 ,21,31,4,5,6,b  # second\r\n"
                                      "12,22,32,7,8,9.5,c\n");
  const auto pairs = read_point_pairs(path);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].first, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(pairs[0].second, Eigen::Vector3d(10, 20, 30));
  EXPECT_EQ(pairs[2].first, Eigen::Vector3d(7, 8, 9.5));
  EXPECT_EQ(pairs[1].second, Eigen::Vector3d(11, 21, 31));
}

TEST(PointPairsFile, ReadsWhitespaceSeparatedWithoutHeader) {
  const std::string path =
      write_temp("pairs_plain.txt", "1 2 3 4 5 6\n\t7\t8 9 10 11 12\n1e1 0 -2.5 0 0 0\n");
  const auto pairs = read_point_pairs(path);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[1].first, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(pairs[1].second, Eigen::Vector3d(10, 11, 12));
  EXPECT_EQ(pairs[2].first, Eigen::Vector3d(10, 0, -2.5));
}

TEST(PointPairsFile, BadFilesAreRejectedWithTheLine) {
  EXPECT_NE(error_of([] { read_point_pairs("/nonexistent/pairs.csv"); }).find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_pairs(write_temp("p1.csv", "1,2,3,4,5,6\n1,2,3,4,5\n1,2,3,4,5,6\n"));
            }).find("line 2: expected 6 fields, found 5"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_pairs(write_temp("p2.csv", "1,2,3,4,5,6\n1,2,x,4,5,6\n1,2,3,4,5,6\n"));
            }).find("line 2: field 3"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_pairs(write_temp("p3.csv", "1,2,3,4,5,6\n1,2,nan,4,5,6\n1,2,3,4,5,6\n"));
            }).find("not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_pairs(write_temp("p4.csv", "cx,cy,cz,rx,ry,rz\n1,2,3,4,5,6\n"));
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              read_point_pairs(write_temp("p5.csv", "cx,cy,cz,rx,ry\n1,2,3,4,5\n"));
            }).find("lacks column 'rz'"),
            std::string::npos);
}

}  // namespace
}  // namespace tactile::eval
