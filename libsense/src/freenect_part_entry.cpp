// Entry point of libtactile_part_freenect.so (tactile/geom/optional_part.hpp): the real
// KinectCapture of kinect_capture.cpp behind an opaque session handle.
#include "sense_parts_api.hpp"

namespace {
using tactile::sense::KinectCapture;

void* open_session(const tactile::sense::KinectCaptureOptions& options) {
  return new KinectCapture(options);
}
tactile::sense::KinectFrame grab(void* session) {
  return static_cast<KinectCapture*>(session)->grab();
}
void close_session(void* session) { delete static_cast<KinectCapture*>(session); }
int device_count() { return KinectCapture::device_count(); }
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* tactile_part_freenect_v1() {
  static const tactile::sense::detail::FreenectPartApi api{&open_session, &grab, &close_session,
                                                           &device_count};
  return &api;
}
