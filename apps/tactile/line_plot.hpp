#pragma once
// A small line chart as PNG (libgeom's raster layer), for the experiments' curves.
#include <string>
#include <vector>

namespace tactile::cli {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

struct LinePlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 900;
  int height_px = 600;
};

// Draws every series (markers joined by lines, one colour each, legend top left) on axes
// from 0 (y) and the data's x range, and writes a PNG atomically. Throws InputError when
// no series has a finite point or a series' x and y sizes differ.
void write_line_plot_png(const std::string& path, const std::vector<PlotSeries>& series,
                         const LinePlotOptions& options);

}  // namespace tactile::cli
