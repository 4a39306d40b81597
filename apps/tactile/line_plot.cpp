#include "line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plot_ticks.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/geom/raster_draw.hpp"

namespace tactile::cli {

void write_line_plot_png(const std::string& path, const std::vector<PlotSeries>& series,
                         const LinePlotOptions& o) {
  double x0 = INFINITY, x1 = -INFINITY, y1 = 0.0;
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size())
      throw InputError(path, "series '" + s.label + "': x and y differ");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!(x1 >= x0)) throw InputError(path, "nothing to plot");
  if (x1 == x0) x1 = x0 + 1.0;
  if (y1 <= 0.0) y1 = 1.0;
  const double ystep = tick_step(y1, 5);
  y1 = std::ceil(y1 / ystep) * ystep;

  const int left = 90, right = 30, top = 50, bottom = 70;
  geom::RgbImage image(o.width_px, o.height_px, geom::Rgb8{255, 255, 255});
  const int w = o.width_px - left - right;
  const int h = o.height_px - top - bottom;
  auto px = [&](double x, double y) {
    return Eigen::Vector2d(left + std::lround((x - x0) / (x1 - x0) * w),
                           top + h - std::lround(y / y1 * h));
  };
  const geom::Rgb8 black{0, 0, 0}, grey{220, 220, 220};
  // Label heights (px of a capital), the sizes of the figures' earlier Hershey labels.
  const double tick_px = 9.5, label_px = 10.5, title_px = 12.5;
  for (double y = 0.0; y <= y1 + 1e-9; y += ystep) {
    geom::draw_line(image, px(x0, y), px(x1, y), grey);
    geom::draw_text(image, format_tick(y), px(x0, y) + Eigen::Vector2d(-60, 5), tick_px, black);
  }
  const double xstep = tick_step(x1 - x0, 6);
  for (double x = std::ceil(x0 / xstep) * xstep; x <= x1 + 1e-9; x += xstep) {
    geom::draw_line(image, px(x, 0.0), px(x, 0.0) + Eigen::Vector2d(0, 5), black);
    geom::draw_text(image, format_tick(x), px(x, 0.0) + Eigen::Vector2d(-12, 22), tick_px, black);
  }
  geom::draw_rect(image, left, top, left + w, top + h, black);
  geom::draw_text(image, o.title, {left + 140, 24}, title_px, black);
  geom::draw_text(image, o.x_label, {left + w / 2 - 80, o.height_px - 20}, label_px, black);
  geom::draw_text(image, o.y_label, {10, top - 8}, label_px, black);

  const geom::Rgb8 palette[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const geom::Rgb8 colour = palette[k % 6];
    const PlotSeries& s = series[k];
    std::vector<Eigen::Vector2d> points;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) points.push_back(px(s.x[i], s.y[i]));
    }
    geom::draw_polyline(image, points, colour, 2.0);
    for (const Eigen::Vector2d& p : points) geom::fill_circle(image, p, 4.5, colour);
    const Eigen::Vector2d legend(left + 15, top + 22 + 22 * static_cast<int>(k));
    geom::draw_line(image, legend, legend + Eigen::Vector2d(25, 0), colour, 2.0,
                    geom::LineCap::round);
    geom::draw_text(image, s.label, legend + Eigen::Vector2d(32, 5), label_px, black);
  }
  geom::write_png(path, image);
}

}  // namespace tactile::cli
