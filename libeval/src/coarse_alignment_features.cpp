// PCL lives here and nowhere else in the alignment code (compile cost: doc/alignment.md).
// GCC 12 reports -Warray-bounds inside Eigen's SSE code as instantiated by PCL's
// registration templates (a false positive in third-party code, not in this file).
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <cstdlib>

#include "feature_alignment.hpp"

namespace tactile::eval::detail {
namespace {

constexpr std::size_t kMinKeypoints = 10;

struct Keypoints {
  pcl::PointCloud<pcl::PointNormal>::Ptr points{new pcl::PointCloud<pcl::PointNormal>};
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr features{new pcl::PointCloud<pcl::FPFHSignature33>};
};

bool finite_histogram(const pcl::FPFHSignature33& f) {
  float sum = 0.0f;
  for (float v : f.histogram) {
    if (!std::isfinite(v)) return false;
    sum += v;
  }
  return sum > 0.0f;
}

Keypoints keypoints_of(const std::vector<Eigen::Vector3d>& points,
                       const FeatureAlignmentParams& p) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr full(new pcl::PointCloud<pcl::PointXYZ>);
  full->reserve(points.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : points) {
    full->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                  static_cast<float>(q.z())));
    centroid += q;
  }
  centroid /= static_cast<double>(points.size());

  pcl::PointCloud<pcl::PointXYZ>::Ptr down(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(p.voxel_mm);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(full);
  grid.filter(*down);

  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(p.threads));
  ne.setInputCloud(down);
  ne.setSearchMethod(
      pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch(p.normal_radius_mm);
  // Towards the centroid: a rule that moves with the cloud (a fixed viewpoint would not).
  ne.setViewPoint(static_cast<float>(centroid.x()), static_cast<float>(centroid.y()),
                  static_cast<float>(centroid.z()));
  ne.compute(*normals);

  pcl::PointCloud<pcl::PointNormal>::Ptr oriented(new pcl::PointCloud<pcl::PointNormal>);
  for (std::size_t i = 0; i < down->size(); ++i) {
    const pcl::Normal& n = (*normals)[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) {
      continue;
    }
    pcl::PointNormal pn;
    pn.x = (*down)[i].x;
    pn.y = (*down)[i].y;
    pn.z = (*down)[i].z;
    pn.normal_x = n.normal_x;
    pn.normal_y = n.normal_y;
    pn.normal_z = n.normal_z;
    pn.curvature = n.curvature;
    oriented->push_back(pn);
  }

  pcl::PointCloud<pcl::FPFHSignature33>::Ptr features(new pcl::PointCloud<pcl::FPFHSignature33>);
  pcl::FPFHEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fpfh(
      static_cast<unsigned>(p.threads));
  fpfh.setInputCloud(oriented);
  fpfh.setInputNormals(oriented);
  fpfh.setSearchMethod(
      pcl::search::KdTree<pcl::PointNormal>::Ptr(new pcl::search::KdTree<pcl::PointNormal>));
  fpfh.setRadiusSearch(p.feature_radius_mm);
  fpfh.compute(*features);

  Keypoints k;
  for (std::size_t i = 0; i < oriented->size(); ++i) {
    if (!finite_histogram((*features)[i])) continue;  // isolated point: no neighbours
    k.points->push_back((*oriented)[i]);
    k.features->push_back((*features)[i]);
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
  out.compared_keypoints = src.points->size();
  out.reference_keypoints = dst.points->size();
  if (src.points->size() < kMinKeypoints || dst.points->size() < kMinKeypoints) return out;

  pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> ransac;
  ransac.setInputSource(src.points);
  ransac.setSourceFeatures(src.features);
  ransac.setInputTarget(dst.points);
  ransac.setTargetFeatures(dst.features);
  ransac.setMaximumIterations(params.iterations);
  ransac.setNumberOfSamples(3);
  ransac.setCorrespondenceRandomness(5);
  ransac.setSimilarityThreshold(0.9f);
  ransac.setMaxCorrespondenceDistance(params.max_correspondence_mm);
  ransac.setInlierFraction(0.25f);
  // PCL draws its samples with std::rand: seed it so that runs repeat.
  std::srand(static_cast<unsigned>(params.seed));
  pcl::PointCloud<pcl::PointNormal> aligned;
  ransac.align(aligned);
  if (!ransac.hasConverged()) return out;
  out.found = true;
  out.pose = ransac.getFinalTransformation().cast<double>();
  return out;
}

}  // namespace tactile::eval::detail
