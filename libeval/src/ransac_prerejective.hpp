#pragma once
// Private to libeval: global registration of two clouds of keypoints with features by
// RANSAC with pre-rejection (Buch, Kraft, Kamarainen, Petersen, Krüger 2013, "Pose
// estimation using local structure-specific shape and appearance context", ICRA), the
// algorithm PCL calls SampleConsensusPrerejective.
//
// Each iteration:
//   1. draws `samples` (3) distinct source keypoints at random;
//   2. gives each a target keypoint: one of its `randomness` (5) nearest target features
//      (Euclidean distance of the histograms), picked at random. Taking the very nearest
//      would make the same wrong match win every time; the pick spreads the hypotheses;
//   3. pre-rejects the sample unless the polygon it forms has the same edge lengths on
//      both sides: for every edge (i, i+1 mod samples) the ratio of the shorter to the
//      longer length must be >= `similarity` (0.9). A rigid motion keeps lengths, so a
//      sample that fails this cannot be all correct, and the test is far cheaper than
//      estimating and scoring a pose (Buch et al. Sec. III-B);
//   4. estimates the rigid motion of the sample (least squares, Umeyama 1991 without
//      scale) and scores it: each moved source keypoint is an inlier when its nearest
//      target keypoint lies within `max_correspondence_mm`; the error is the mean squared
//      distance of the inliers.
// A hypothesis is accepted when its inliers are at least `inlier_fraction` (0.25) of the
// source keypoints; the accepted one with the lowest error wins (earliest iteration on a
// tie). All draws come from one std::mt19937_64 seeded by `seed` and are made before the
// hypotheses are scored in parallel (TBB, the current arena), so the result is the same
// bytes for a seed whatever the thread count.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fpfh.hpp"

namespace tactile::eval::detail {

struct RansacParams {
  int iterations = 2000;
  int samples = 3;
  int randomness = 5;
  double similarity = 0.9;
  double max_correspondence_mm = 1.5;
  double inlier_fraction = 0.25;
  std::uint64_t seed = 1;
};

struct RansacResult {
  bool found = false;
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // source -> target
  std::size_t inliers = 0;
  double mean_squared_error = 0.0;  // of the inliers (mm^2)
  int prerejected = 0;              // samples refused by the edge-length test
};

// Needs at least `samples` source keypoints and `randomness` target keypoints (fewer:
// found = false).
RansacResult ransac_prerejective(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Fpfh>& source_features,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const std::vector<Fpfh>& target_features,
                                 const RansacParams& params);

// The `k` target features nearest to each source feature (squared Euclidean distance of
// the 33 bins, ties to the lower index), nearest first; k <= target count.
std::vector<std::vector<std::uint32_t>> nearest_features(const std::vector<Fpfh>& source,
                                                         const std::vector<Fpfh>& target, int k);

}  // namespace tactile::eval::detail
