#include "tactile/eval/heatmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/geom/raster_draw.hpp"

namespace tactile::eval {

// Colour of t in [0, 1]: a diverging blue-white-red map, or a sequential one.
std::array<std::uint8_t, 3> heatmap_colour(double t, bool diverging) {
  t = std::clamp(t, 0.0, 1.0);
  if (diverging) {
    const double s = 2.0 * t - 1.0;  // -1 blue .. 0 white .. +1 red
    const auto fade = [](double x) {
      return static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - x)));
    };
    if (s < 0) return {fade(-s), fade(-s * 0.8), 255};
    return {255, fade(s * 0.8), fade(s)};
  }
  // Sequential: dark blue -> green -> yellow (viridis-like, three linear segments), RGB.
  const Eigen::Vector3d stops[] = {{68, 1, 84}, {33, 145, 140}, {253, 231, 37}};
  const double x = t * 2.0;
  const int i = std::min(static_cast<int>(x), 1);
  const double f = x - i;
  const Eigen::Vector3d c = stops[i] * (1.0 - f) + stops[i + 1] * f;
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
          static_cast<std::uint8_t>(c[2])};
}

namespace {

using geom::Rgb8;
using geom::RgbImage;

constexpr int kMargin = 50;
constexpr int kBarWidth = 24;
constexpr int kBarSpace = 110;

const Rgb8 kBlack{0, 0, 0};

Rgb8 colour(double t, bool diverging) {
  const std::array<std::uint8_t, 3> c = heatmap_colour(t, diverging);
  return {c[0], c[1], c[2]};
}

// Sums of `values` (h x w, row-major) over the (2r + 1)^2 box about each pixel, the image
// padded with zeros (the box filter without normalisation), through a summed-area table.
std::vector<double> box_sums(const std::vector<double>& values, int w, int h, int r) {
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * (w + 1) + x; };
  std::vector<double> table(static_cast<std::size_t>(w + 1) * (h + 1), 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      table[at(x + 1, y + 1)] = values[static_cast<std::size_t>(y) * w + x] + table[at(x, y + 1)] +
                                table[at(x + 1, y)] - table[at(x, y)];
    }
  }
  std::vector<double> sums(values.size());
  for (int y = 0; y < h; ++y) {
    const int y0 = std::max(0, y - r), y1 = std::min(h, y + r + 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(w, x + r + 1);
      sums[static_cast<std::size_t>(y) * w + x] =
          table[at(x1, y1)] - table[at(x0, y1)] - table[at(x1, y0)] + table[at(x0, y0)];
    }
  }
  return sums;
}

struct Range {
  double low;
  double high;
};

Range colour_range(const std::vector<double>& values, const std::vector<std::uint8_t>& valid,
                   const HeatmapOptions& options) {
  std::vector<double> v;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (valid.empty() || valid[i]) v.push_back(options.diverging ? std::abs(values[i]) : values[i]);
  }
  if (v.empty()) throw InputError("heat map", "no valid distances to draw");
  if (options.diverging) {
    double half = options.range_mm;
    if (half <= 0.0) {
      const std::size_t k = static_cast<std::size_t>(0.99 * (v.size() - 1));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      half = v[k];
    }
    if (!(half > 0.0)) half = 1e-3;
    return {-half, half};
  }
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, *hi > *lo ? *hi : *lo + 1e-3};
}

void draw_colour_bar(RgbImage& image, const Range& range, bool diverging, int top, int height) {
  const int x0 = image.width() - kBarSpace + 10;
  for (int y = 0; y < height; ++y) {
    const Rgb8 c = colour(1.0 - static_cast<double>(y) / (height - 1), diverging);
    geom::fill_rect(image, x0, top + y, x0 + kBarWidth, top + y, c);
  }
  geom::draw_rect(image, x0, top, x0 + kBarWidth, top + height, kBlack);
  for (int k = 0; k <= 4; ++k) {
    const double value = range.high - (range.high - range.low) * k / 4.0;
    const int y = top + (height - 1) * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%+.3f", value);
    geom::fill_rect(image, x0 + kBarWidth, y, x0 + kBarWidth + 4, y, kBlack);
    geom::draw_text(image, label, {x0 + kBarWidth + 6, y + 4}, 8.5, kBlack);
  }
}

}  // namespace

void write_heatmap_png(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                       const std::vector<double>& values, const std::vector<std::uint8_t>& valid,
                       const HeatmapOptions& options) {
  if (points.size() != values.size() || (!valid.empty() && valid.size() != values.size())) {
    throw Error("heat map", "points and values differ in size");
  }
  const Range range = colour_range(values, valid, options);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid.empty() && !valid[i]) continue;
    lo = lo.cwiseMin(points[i].head<2>());
    hi = hi.cwiseMax(points[i].head<2>());
  }
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-9));
  const int plot_w = options.width_px;
  const int plot_h =
      std::clamp(static_cast<int>(plot_w * extent.y() / extent.x()), 100, 4 * plot_w);
  const std::size_t pixels = static_cast<std::size_t>(plot_w) * plot_h;
  std::vector<double> sum(pixels, 0.0), count(pixels, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid.empty() && !valid[i]) continue;
    const int px =
        std::min(plot_w - 1, static_cast<int>((points[i].x() - lo.x()) / extent.x() * plot_w));
    const int py =
        std::min(plot_h - 1, static_cast<int>((hi.y() - points[i].y()) / extent.y() * plot_h));
    const std::size_t k = static_cast<std::size_t>(py) * plot_w + px;
    sum[k] += values[i];
    count[k] += 1.0;
  }
  // Sparse clouds leave empty pixels between points: an empty pixel takes the mean of the
  // points within `radius` pixels (box sums of sum and count), so the map reads as a
  // surface while pixels far from any point stay white.
  const double points_per_pixel = static_cast<double>(points.size()) / static_cast<double>(pixels);
  const int radius =
      std::clamp(static_cast<int>(std::ceil(1.5 / std::sqrt(points_per_pixel + 1e-12))), 1, 25);
  const std::vector<double> sum_near = box_sums(sum, plot_w, plot_h, radius);
  const std::vector<double> count_near = box_sums(count, plot_w, plot_h, radius);

  RgbImage image(plot_w + 2 * kMargin + kBarSpace, plot_h + 2 * kMargin, Rgb8{255, 255, 255});
  for (int y = 0; y < plot_h; ++y) {
    for (int x = 0; x < plot_w; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * plot_w + x;
      const double n = count[k];
      const double near = count_near[k];
      if (n == 0 && near < 0.5) continue;
      const double v = n > 0 ? sum[k] / n : sum_near[k] / near;
      image.at(kMargin + x, kMargin + y) =
          colour((v - range.low) / (range.high - range.low), options.diverging);
    }
  }
  geom::draw_rect(image, kMargin - 1, kMargin - 1, kMargin + plot_w, kMargin + plot_h, kBlack);
  geom::draw_text(image, options.title, {kMargin, kMargin - 18}, 12.5, kBlack);
  char extent_label[96];
  std::snprintf(extent_label, sizeof extent_label, "x %.1f..%.1f mm, y %.1f..%.1f mm (top view)",
                lo.x(), hi.x(), lo.y(), hi.y());
  geom::draw_text(image, extent_label, {kMargin, kMargin + plot_h + 30}, 9.5, Rgb8{60, 60, 60});
  draw_colour_bar(image, range, options.diverging, kMargin, plot_h);
  geom::write_png(path, image);
}

}  // namespace tactile::eval
