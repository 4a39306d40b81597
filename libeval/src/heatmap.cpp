#include "tactile/eval/heatmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr int kMargin = 50;
constexpr int kBarWidth = 24;
constexpr int kBarSpace = 110;

// Colour of t in [0, 1] as BGR: a diverging blue-white-red map, or a sequential one.
cv::Vec3b colour(double t, bool diverging) {
  t = std::clamp(t, 0.0, 1.0);
  if (diverging) {
    const double s = 2.0 * t - 1.0;  // -1 blue .. 0 white .. +1 red
    const auto fade = [](double x) { return static_cast<uchar>(std::lround(255.0 * (1.0 - x))); };
    if (s < 0) return {255, fade(-s * 0.8), fade(-s)};
    return {fade(s), fade(s * 0.8), 255};
  }
  // Sequential: dark blue -> green -> yellow (viridis-like, three linear segments).
  const cv::Vec3d stops[] = {{84, 1, 68}, {140, 145, 33}, {37, 231, 253}};
  const double x = t * 2.0;
  const int i = std::min(static_cast<int>(x), 1);
  const double f = x - i;
  const cv::Vec3d c = stops[i] * (1.0 - f) + stops[i + 1] * f;
  return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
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

void draw_colour_bar(cv::Mat& image, const Range& range, bool diverging, int top, int height) {
  const int x0 = image.cols - kBarSpace + 10;
  for (int y = 0; y < height; ++y) {
    const cv::Vec3b c = colour(1.0 - static_cast<double>(y) / (height - 1), diverging);
    cv::line(image, {x0, top + y}, {x0 + kBarWidth, top + y}, cv::Scalar(c[0], c[1], c[2]));
  }
  cv::rectangle(image, {x0, top}, {x0 + kBarWidth, top + height}, cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 4; ++k) {
    const double value = range.high - (range.high - range.low) * k / 4.0;
    const int y = top + (height - 1) * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%+.3f", value);
    cv::line(image, {x0 + kBarWidth, y}, {x0 + kBarWidth + 4, y}, cv::Scalar(0, 0, 0));
    cv::putText(image, label, {x0 + kBarWidth + 6, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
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
  cv::Mat sum(plot_h, plot_w, CV_64F, cv::Scalar(0)), count(plot_h, plot_w, CV_32S, cv::Scalar(0));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid.empty() && !valid[i]) continue;
    const int px =
        std::min(plot_w - 1, static_cast<int>((points[i].x() - lo.x()) / extent.x() * plot_w));
    const int py =
        std::min(plot_h - 1, static_cast<int>((hi.y() - points[i].y()) / extent.y() * plot_h));
    sum.at<double>(py, px) += values[i];
    count.at<int>(py, px) += 1;
  }
  // Sparse clouds leave empty pixels between points: an empty pixel takes the mean of the
  // points within `radius` pixels (box filters of sum and count), so the map reads as a
  // surface while pixels far from any point stay white.
  const double points_per_pixel =
      static_cast<double>(points.size()) / (static_cast<double>(plot_w) * plot_h);
  const int radius =
      std::clamp(static_cast<int>(std::ceil(1.5 / std::sqrt(points_per_pixel + 1e-12))), 1, 25);
  cv::Mat count_f;
  count.convertTo(count_f, CV_64F);
  cv::Mat sum_near, count_near;
  const cv::Size box(2 * radius + 1, 2 * radius + 1);
  cv::boxFilter(sum, sum_near, CV_64F, box, {-1, -1}, false);
  cv::boxFilter(count_f, count_near, CV_64F, box, {-1, -1}, false);

  cv::Mat image(plot_h + 2 * kMargin, plot_w + 2 * kMargin + kBarSpace, CV_8UC3,
                cv::Scalar(255, 255, 255));
  cv::Mat plot = image(cv::Rect(kMargin, kMargin, plot_w, plot_h));
  for (int y = 0; y < plot_h; ++y) {
    for (int x = 0; x < plot_w; ++x) {
      const int n = count.at<int>(y, x);
      const double near = count_near.at<double>(y, x);
      if (n == 0 && near < 0.5) continue;
      const double v = n > 0 ? sum.at<double>(y, x) / n : sum_near.at<double>(y, x) / near;
      plot.at<cv::Vec3b>(y, x) =
          colour((v - range.low) / (range.high - range.low), options.diverging);
    }
  }
  cv::rectangle(image, {kMargin - 1, kMargin - 1}, {kMargin + plot_w, kMargin + plot_h},
                cv::Scalar(0, 0, 0));
  cv::putText(image, options.title, {kMargin, kMargin - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  char extent_label[96];
  std::snprintf(extent_label, sizeof extent_label, "x %.1f..%.1f mm, y %.1f..%.1f mm (top view)",
                lo.x(), hi.x(), lo.y(), hi.y());
  cv::putText(image, extent_label, {kMargin, kMargin + plot_h + 30}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  draw_colour_bar(image, range, options.diverging, kMargin, plot_h);

  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw Error(path, "PNG encoding failed");
  geom::write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace tactile::eval
