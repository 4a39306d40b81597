// Entry point of libtactile_part_ros.so (tactile/geom/optional_part.hpp).
#include "sense_parts_api.hpp"

extern "C" __attribute__((visibility("default"))) const void* tactile_part_ros_v1() {
  using namespace tactile::sense;
  static const detail::RosPartApi api{&read_bag_point_cloud_message, &read_bag_point_cloud,
                                      &read_bag_recording, &salvage_bag, &describe_salvage};
  return &api;
}
