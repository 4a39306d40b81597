#include "bar_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plot_ticks.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/geom/raster_draw.hpp"

namespace tactile::cli {
namespace {

double error_of(const BarSeries& s, std::size_t g) {
  return g < s.error.size() && std::isfinite(s.error[g]) ? std::abs(s.error[g]) : 0.0;
}

}  // namespace

void write_bar_chart_png(const std::string& path, const std::vector<std::string>& groups,
                         const std::vector<BarSeries>& series, const BarChartOptions& o) {
  if (groups.empty() || series.empty()) throw InputError(path, "nothing to plot");
  double y0 = 0.0, y1 = -INFINITY;
  for (const BarSeries& s : series) {
    if (s.value.size() != groups.size() || (!s.error.empty() && s.error.size() != groups.size())) {
      throw InputError(path, "series '" + s.label + "' does not have one value per group");
    }
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (!std::isfinite(s.value[g])) continue;
      y0 = std::min(y0, s.value[g] - error_of(s, g));
      y1 = std::max(y1, s.value[g] + error_of(s, g));
    }
  }
  if (!std::isfinite(y1)) throw InputError(path, "nothing to plot");
  y1 = std::max(y1, 0.0);
  if (y1 - y0 <= 0.0) y1 = y0 + 1.0;
  const double step = tick_step(y1 - y0, 6);
  y0 = std::floor(y0 / step) * step;
  y1 = std::ceil(y1 / step) * step;

  const int left = 80, right = 20, top = 80, bottom = 60;
  geom::RgbImage image(o.width_px, o.height_px, geom::Rgb8{255, 255, 255});
  const int w = o.width_px - left - right;
  const int h = o.height_px - top - bottom;
  auto ypx = [&](double y) {
    return top + h - static_cast<int>(std::lround((y - y0) / (y1 - y0) * h));
  };
  const geom::Rgb8 black{0, 0, 0}, grey{220, 220, 220};
  // Label heights (px of a capital), the sizes of the figures' earlier Hershey labels.
  const double tick_px = 9.5, label_px = 10.5, title_px = 12.5;
  for (double y = y0; y <= y1 + 1e-9; y += step) {
    geom::fill_rect(image, left, ypx(y), left + w, ypx(y), grey);
    geom::draw_text(image, format_tick(y), {left - 55, ypx(y) + 5}, tick_px, black);
  }
  geom::fill_rect(image, left, ypx(0.0), left + w, ypx(0.0), black);

  const geom::Rgb8 palette[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
  const double group_w = static_cast<double>(w) / groups.size();
  const double bar_w = 0.8 * group_w / series.size();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double gx = left + g * group_w + 0.1 * group_w;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const BarSeries& s = series[k];
      if (!std::isfinite(s.value[g])) continue;
      const int x0 = static_cast<int>(std::lround(gx + k * bar_w));
      const int x1 = static_cast<int>(std::lround(gx + (k + 1) * bar_w)) - 2;
      geom::fill_rect(image, x0, ypx(0.0), x1, ypx(s.value[g]), palette[k % 6]);
      const double e = error_of(s, g);
      if (e > 0.0) {
        const int xm = (x0 + x1) / 2;
        geom::draw_line(image, {xm, ypx(s.value[g] - e)}, {xm, ypx(s.value[g] + e)}, black);
        for (double end : {s.value[g] - e, s.value[g] + e}) {
          geom::fill_rect(image, xm - 4, ypx(end), xm + 4, ypx(end), black);
        }
      }
    }
    geom::draw_text(image, groups[g], {left + (g + 0.5) * group_w, top + h + 25}, label_px, black,
                    geom::TextAlign::centre);
  }
  geom::draw_rect(image, left, top, left + w, top + h, black);
  geom::draw_text(image, o.title, {left + 140, 24}, title_px, black);
  geom::draw_text(image, o.y_label, {10, top - 8}, label_px, black);
  for (std::size_t k = 0; k < series.size(); ++k) {
    // One row between the title and the plot, so that no bar is hidden.
    const int column = (w - 60) / static_cast<int>(series.size());
    const int x = left + 60 + column * static_cast<int>(k), y = top - 22;
    geom::fill_rect(image, x, y - 10, x + 18, y + 2, palette[k % 6]);
    geom::draw_text(image, series[k].label, {x + 25, y}, tick_px, black);
  }
  geom::write_png(path, image);
}

}  // namespace tactile::cli
