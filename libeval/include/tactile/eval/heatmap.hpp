#pragma once
// Top-view heat map of a per-point distance (PNG), with a colour bar in mm.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tactile::eval {

struct HeatmapOptions {
  std::string title = "signed distance (mm)";
  int width_px = 900;  // plot area; the colour bar is added on the right
  // Colour range: symmetric about 0 (diverging map, blue < 0 < red) with half-width
  // `range_mm`, or, when range_mm <= 0, the 99th percentile of |value|.
  double range_mm = 0.0;
  bool diverging = true;  // false: sequential map over [min, max] (unsigned values)
};

// Rasterises the points seen from +z (x to the right, y up), each pixel the mean value of
// the points falling into it, empty pixels white; writes a PNG atomically.
// Throws InputError when there is no valid point, Error when the file cannot be written.
void write_heatmap_png(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                       const std::vector<double>& values, const std::vector<std::uint8_t>& valid,
                       const HeatmapOptions& options = {});

// The heat map's colour (R, G, B) of t in [0, 1]: diverging blue (0) - white (0.5) - red
// (1), or sequential dark blue - green - yellow. For other views of the same values (the
// ROS marker of tactile_probing_node) to read like the PNG.
std::array<std::uint8_t, 3> heatmap_colour(double t, bool diverging);

}  // namespace tactile::eval
