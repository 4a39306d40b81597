#pragma once
// Depth images as files (libpng, libtiff): 16-bit single-channel PNG, TIFF or PGM, or a
// 32-bit float single-channel TIFF, with a scale in mm per stored unit. Common scales:
// OpenNI/PCL TIFF and Kinect "mm" modes 1.0; TUM RGB-D PNG 0.2 (5000 units per metre);
// float TIFF in metres 1000. See doc/formats.md, "Depth images".
#include <string>

#include "tactile/sense/depth_image.hpp"

namespace tactile::sense {

struct DepthImageReadOptions {
  double mm_per_unit = 1.0;  // finite, > 0
};

// Reads a depth image; stored 0 (and, for float images, NaN / inf / negative) becomes 0
// (invalid). Throws InputError(path, reason): "file not found", "cannot decode the image",
// "8-bit image: expected 16-bit or 32-bit float depth", "3 channels: expected one",
// "bad scale ...".
DepthImage read_depth_image(const std::string& path, const DepthImageReadOptions& options = {});

// Writes `image` as a 16-bit PNG with `mm_per_unit` mm per stored unit (rounded to the
// nearest unit; invalid -> 0), atomically. Throws InputError(path, reason) for a
// malformed image, a depth beyond 65535 units or a path that does not end in .png;
// Error(path, reason) when the file cannot be written.
void write_depth_png(const std::string& path, const DepthImage& image, double mm_per_unit = 1.0);

}  // namespace tactile::sense
