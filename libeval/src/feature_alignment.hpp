#pragma once
// Private to libeval: global registration by FPFH features and RANSAC (PCL), the feature
// strategy of coarse_align. The only translation unit of the alignment code that
// includes PCL (coarse_alignment_features.cpp), so that the rest compiles fast.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tactile::eval::detail {

struct FeatureAlignmentParams {
  double voxel_mm = 1.0;               // VoxelGrid leaf edge
  double normal_radius_mm = 2.0;       // NormalEstimation radius
  double feature_radius_mm = 5.0;      // FPFHEstimation radius
  double max_correspondence_mm = 1.5;  // RANSAC inlier distance
  int iterations = 20000;              // RANSAC iterations
  int threads = 1;                     // OpenMP threads of the normal and feature steps
  std::uint64_t seed = 1;              // RANSAC draws
};

struct FeatureAlignment {
  bool found = false;                                  // RANSAC found a pose
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // compared -> reference
  std::size_t compared_keypoints = 0;                  // downsampled points with a feature
  std::size_t reference_keypoints = 0;
};

// Downsamples both clouds (voxel centroids), estimates normals (oriented towards each
// cloud's centroid, so that they move with the cloud), computes FPFH features and runs
// SampleConsensusPrerejective (3-point samples, 5 nearest features, edge similarity 0.9,
// inlier fraction 0.25). found = false when a cloud keeps fewer than 10 keypoints or
// RANSAC does not converge. Deterministic for a seed (PCL draws with std::rand, which is
// seeded here).
FeatureAlignment align_by_features(const std::vector<Eigen::Vector3d>& compared,
                                   const std::vector<Eigen::Vector3d>& reference,
                                   const FeatureAlignmentParams& params);

}  // namespace tactile::eval::detail
