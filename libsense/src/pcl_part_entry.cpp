// Entry point of libtactile_part_pcl.so (tactile/geom/optional_part.hpp).
#include "sense_parts_api.hpp"

extern "C" __attribute__((visibility("default"))) const void* tactile_part_pcl_v1() {
  using namespace tactile::sense;
  static const detail::PclPartApi api{&crop_box,        &remove_dominant_plane,
                                      &extract_cluster, &remove_statistical_outliers,
                                      &isolate_roi,     &select_points};
  return &api;
}
