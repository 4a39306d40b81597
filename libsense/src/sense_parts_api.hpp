#pragma once
// Entry tables of libsense's optional parts (tactile/geom/optional_part.hpp):
//   "ros"      libtactile_part_ros.so: bag_*.cpp on rosbag_storage (ROS bags);
//   "pcl"      libtactile_part_pcl.so: cloud_roi.cpp on PCL (Kinect cloud filters);
//   "freenect" libtactile_part_freenect.so: kinect_capture.cpp on libfreenect.
// sense_parts.cpp forwards the public functions to them; *_part_entry.cpp fill the tables
// inside the modules.
#include <cstddef>
#include <string>

#include "tactile/geom/point_cloud.hpp"
#include "tactile/sense/bag_point_cloud.hpp"
#include "tactile/sense/bag_recording.hpp"
#include "tactile/sense/bag_salvage.hpp"
#include "tactile/sense/cloud_roi.hpp"
#include "tactile/sense/kinect_capture.hpp"

namespace tactile::sense::detail {

struct RosPartApi {
  BagPointCloud (*read_bag_point_cloud_message)(const std::string& path, const std::string& topic,
                                                std::size_t message_index);
  geom::PointCloud (*read_bag_point_cloud)(const std::string& path, const std::string& topic,
                                           std::size_t message_index);
  Recording (*read_bag_recording)(const std::string& path, const BagTopics& topics);
  BagSalvageReport (*salvage_bag)(const std::string& path, const std::string& out);
  std::string (*describe_salvage)(const BagSalvageReport& report);
};

struct PclPartApi {
  geom::PointCloud (*crop_box)(const geom::PointCloud& cloud, const CropBox& box);
  PlaneRemovalResult (*remove_dominant_plane)(const geom::PointCloud& cloud,
                                              const PlaneRemovalOptions& options);
  geom::PointCloud (*extract_cluster)(const geom::PointCloud& cloud, const ClusterOptions& options);
  geom::PointCloud (*remove_statistical_outliers)(const geom::PointCloud& cloud,
                                                  const OutlierRemovalOptions& options);
  RoiResult (*isolate_roi)(const geom::PointCloud& cloud, const RoiOptions& options);
  geom::PointCloud (*select_points)(const geom::PointCloud& cloud,
                                    const std::vector<std::size_t>& indices);
};

// A capture session is an opaque handle owned by the module.
struct FreenectPartApi {
  void* (*open)(const KinectCaptureOptions& options);
  KinectFrame (*grab)(void* session);
  void (*close)(void* session);
  int (*device_count)();
};

}  // namespace tactile::sense::detail
