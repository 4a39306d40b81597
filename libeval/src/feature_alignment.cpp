// The feature strategy of coarse_align (feature_alignment.hpp): voxel grid, normals in a
// radius, FPFH, RANSAC with pre-rejection; each step in its own file with its maths.
#include "feature_alignment.hpp"

#include "fpfh.hpp"
#include "point_kd_tree.hpp"
#include "point_normals.hpp"
#include "ransac_prerejective.hpp"
#include "voxel_downsample.hpp"

namespace tactile::eval::detail {
namespace {

constexpr std::size_t kMinKeypoints = 10;
constexpr int kSamples = 3;
constexpr int kCorrespondenceRandomness = 5;
constexpr double kEdgeSimilarity = 0.9;
constexpr double kInlierFraction = 0.25;

struct Keypoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<Fpfh> features;
};

bool has_feature(const Fpfh& f) {
  double sum = 0.0;
  for (double v : f) sum += v;
  return sum > 0.0;
}

Keypoints keypoints_of(const std::vector<Eigen::Vector3d>& points,
                       const FeatureAlignmentParams& p) {
  Keypoints k;
  if (points.empty()) return k;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : points) centroid += q;
  centroid /= static_cast<double>(points.size());

  const std::vector<Eigen::Vector3d> down = voxel_downsample(points, p.voxel_mm);
  const PointKdTree down_tree(down);
  // Towards the centroid: a rule that moves with the cloud (a fixed viewpoint would not).
  const RadiusNormals normals =
      estimate_normals_in_radius(down, down_tree, p.normal_radius_mm, centroid);

  std::vector<Eigen::Vector3d> oriented_points;
  std::vector<Eigen::Vector3d> oriented_normals;
  for (std::size_t i = 0; i < down.size(); ++i) {
    if (!normals.valid[i]) continue;
    oriented_points.push_back(down[i]);
    oriented_normals.push_back(normals.normals[i]);
  }
  const PointKdTree tree(oriented_points);
  const std::vector<Fpfh> features =
      compute_fpfh(oriented_points, oriented_normals, tree, p.feature_radius_mm);
  for (std::size_t i = 0; i < oriented_points.size(); ++i) {
    if (!has_feature(features[i])) continue;  // isolated point: no neighbours
    k.points.push_back(oriented_points[i]);
    k.features.push_back(features[i]);
  }
  return k;
}

}  // namespace

FeatureAlignment align_by_features(const std::vector<Eigen::Vector3d>& compared,
                                   const std::vector<Eigen::Vector3d>& reference,
                                   const FeatureAlignmentParams& params) {
  FeatureAlignment out;
  const Keypoints src = keypoints_of(compared, params);
  const Keypoints dst = keypoints_of(reference, params);
  out.compared_keypoints = src.points.size();
  out.reference_keypoints = dst.points.size();
  if (src.points.size() < kMinKeypoints || dst.points.size() < kMinKeypoints) return out;

  RansacParams r;
  r.iterations = params.iterations;
  r.samples = kSamples;
  r.randomness = kCorrespondenceRandomness;
  r.similarity = kEdgeSimilarity;
  r.max_correspondence_mm = params.max_correspondence_mm;
  r.inlier_fraction = kInlierFraction;
  r.seed = params.seed;
  const RansacResult ransac =
      ransac_prerejective(src.points, src.features, dst.points, dst.features, r);
  if (!ransac.found) return out;
  out.found = true;
  out.pose = ransac.pose;
  return out;
}

}  // namespace tactile::eval::detail
