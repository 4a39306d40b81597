#pragma once
// A grouped bar chart with error bars as PNG (libgeom's raster layer), for Figure 5.1-like
// comparisons.
#include <string>
#include <vector>

namespace tactile::cli {

// One bar per (group, series): value[g] ± error[g] (error NaN or 0: no error bar).
struct BarSeries {
  std::string label;
  std::vector<double> value;
  std::vector<double> error;
};

struct BarChartOptions {
  std::string title;
  std::string y_label;
  int width_px = 1100;
  int height_px = 600;
};

// Draws the groups left to right (labels under them), the series' bars side by side in a
// group (one colour each, legend in a row above the plot), the y axis over [min(0, v - e), max(v +
// e)], and writes a PNG atomically. Throws InputError when there is no group, a series' sizes
// differ from the groups', or no value is finite.
void write_bar_chart_png(const std::string& path, const std::vector<std::string>& groups,
                         const std::vector<BarSeries>& series, const BarChartOptions& options);

}  // namespace tactile::cli
