#pragma once
// Private to libeval: global registration by FPFH features and RANSAC with pre-rejection,
// the feature strategy of coarse_align (our own code, feature_alignment.cpp; the steps in
// voxel_downsample.hpp, point_normals.hpp, fpfh.hpp and ransac_prerejective.hpp).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tactile::eval::detail {

struct FeatureAlignmentParams {
  double voxel_mm = 1.0;               // voxel edge (voxel_downsample)
  double normal_radius_mm = 2.0;       // PCA normals radius
  double feature_radius_mm = 5.0;      // FPFH radius (SPFH and weighting)
  double max_correspondence_mm = 1.5;  // RANSAC inlier distance
  int iterations = 20000;              // RANSAC iterations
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
// RANSAC with pre-rejection (Buch et al. 2013; 3-point samples, 5 nearest features, edge similarity
// 0.9, inlier fraction 0.25). found = false when a cloud keeps fewer than 10 keypoints or RANSAC
// does not converge. Deterministic for a seed (std::mt19937_64 seeded with it), whatever the thread
// count.
FeatureAlignment align_by_features(const std::vector<Eigen::Vector3d>& compared,
                                   const std::vector<Eigen::Vector3d>& reference,
                                   const FeatureAlignmentParams& params);

}  // namespace tactile::eval::detail
