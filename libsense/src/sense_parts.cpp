// libsense's public functions whose work needs a heavy library: each call goes to the
// optional part that holds it, loaded on the first call (tactile/geom/optional_part.hpp).
// A program that never reads a bag maps no ROS library, and so on.
#include "sense_parts_api.hpp"
#include "tactile/geom/optional_part.hpp"

namespace tactile::sense {
namespace {

const detail::RosPartApi& ros(const std::string& what) {
  return geom::load_part<detail::RosPartApi>("ros", what + ": ROS bags");
}
const detail::PclPartApi& pcl(const std::string& what) {
  return geom::load_part<detail::PclPartApi>("pcl", what + " (PCL)");
}
const detail::FreenectPartApi& freenect() {
  return geom::load_part<detail::FreenectPartApi>("freenect", "Kinect capture (libfreenect)");
}

}  // namespace

BagPointCloud read_bag_point_cloud_message(const std::string& path, const std::string& topic,
                                           std::size_t message_index) {
  return ros(path).read_bag_point_cloud_message(path, topic, message_index);
}

geom::PointCloud read_bag_point_cloud(const std::string& path, const std::string& topic,
                                      std::size_t message_index) {
  return ros(path).read_bag_point_cloud(path, topic, message_index);
}

Recording read_bag_recording(const std::string& path, const BagTopics& topics) {
  return ros(path).read_bag_recording(path, topics);
}

BagSalvageReport salvage_bag(const std::string& path, const std::string& out) {
  return ros(path).salvage_bag(path, out);
}

std::string describe_salvage(const BagSalvageReport& report) {
  return ros("bag salvage").describe_salvage(report);
}

geom::PointCloud crop_box(const geom::PointCloud& cloud, const CropBox& box) {
  return pcl("crop box").crop_box(cloud, box);
}

PlaneRemovalResult remove_dominant_plane(const geom::PointCloud& cloud,
                                         const PlaneRemovalOptions& options) {
  return pcl("plane removal").remove_dominant_plane(cloud, options);
}

geom::PointCloud extract_cluster(const geom::PointCloud& cloud, const ClusterOptions& options) {
  return pcl("cluster extraction").extract_cluster(cloud, options);
}

geom::PointCloud remove_statistical_outliers(const geom::PointCloud& cloud,
                                             const OutlierRemovalOptions& options) {
  return pcl("outlier removal").remove_statistical_outliers(cloud, options);
}

RoiResult isolate_roi(const geom::PointCloud& cloud, const RoiOptions& options) {
  return pcl("region of interest").isolate_roi(cloud, options);
}

geom::PointCloud select_points(const geom::PointCloud& cloud,
                               const std::vector<std::size_t>& indices) {
  return pcl("point selection").select_points(cloud, indices);
}

// KinectCapture here holds the module's session; the module's own KinectCapture (the real
// one, kinect_capture.cpp) lives behind it.
struct KinectCapture::Impl {
  const detail::FreenectPartApi* api = nullptr;
  void* session = nullptr;
};

KinectCapture::KinectCapture(const KinectCaptureOptions& options) : impl_(new Impl) {
  impl_->api = &freenect();
  impl_->session = impl_->api->open(options);
}

KinectCapture::~KinectCapture() {
  if (impl_ && impl_->session) impl_->api->close(impl_->session);
}

KinectFrame KinectCapture::grab() { return impl_->api->grab(impl_->session); }

int KinectCapture::device_count() { return freenect().device_count(); }

}  // namespace tactile::sense
