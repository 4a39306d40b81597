// Example 03: orientation of the tactile module from a MARG recording (accelerometer,
// gyroscope, magnetometer) with Madgwick's filter (thesis Section 3.1.2, Eq 3.2).
//
//   example_03_orientation RECORDING.csv|RECORDING.bag [GAIN]
//
// RECORDING: t,ax,ay,az,gx,gy,gz[,mx,my,mz,...] (s, m/s^2, rad/s, uT; doc/formats.md) or a
// ROS 1 bag. With a magnetometer the filter runs the MARG update (heading from the field),
// without one the IMU update (heading drifts with the gyroscope).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tactile/geom/error.hpp"
#include "tactile/sense/orientation.hpp"
#include "tactile/sense/recording_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s RECORDING.csv [GAIN]\n", argv[0]);
    return 2;
  }
  using namespace tactile::sense;
  try {
    const Recording recording = read_recording(argv[1]);
    OrientationOptions options;  // Madgwick, sample period from the time stamps
    options.beta = argc == 3 ? std::atof(argv[2]) : 0.05;  // gain (rad/s)
    const std::vector<Eigen::Quaterniond> q = estimate_orientation(recording, options, argv[1]);

    // One line per second: the orientation (sensor -> Earth, w x y z) and its yaw.
    const double rate = recording.mean_rate();
    const std::size_t every = rate > 0 ? static_cast<std::size_t>(std::lround(rate)) : 1;
    for (std::size_t i = 0; i < q.size(); i += every) {
      const Eigen::Quaterniond& r = q[i];
      const double yaw =
          std::atan2(2 * (r.w() * r.z() + r.x() * r.y()), 1 - 2 * (r.y() * r.y() + r.z() * r.z()));
      std::printf("t %6.2f s  q (%.4f %.4f %.4f %.4f)  yaw %.4f rad\n", recording.frames[i].t,
                  r.w(), r.x(), r.y(), r.z(), yaw);
    }
    const Eigen::Quaterniond& last = q.back();
    std::printf(
        "final yaw %.4f rad, tilt %.4f rad\n",
        std::atan2(2 * (last.w() * last.z() + last.x() * last.y()),
                   1 - 2 * (last.y() * last.y() + last.z() * last.z())),
        std::acos(std::min(1.0, std::abs(1 - 2 * (last.x() * last.x() + last.y() * last.y())))));
  } catch (const tactile::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
