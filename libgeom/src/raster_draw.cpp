// The one translation unit that includes Anti-Grain Geometry (static library): scanline
// rasterisation with exact area coverage, strokes, and the gsv single-stroke font.
#include "tactile/geom/raster_draw.hpp"

// GCC reports AGG's vertex loop (agg_rasterizer_scanline_aa.h, add_path) as possibly using
// uninitialised coordinates after a stop command, which it never reads; AGG's headers only.
// Clang has no such warning (and warns about the unknown name), so GCC only.
#pragma GCC diagnostic push
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <agg_basics.h>
#include <agg_conv_stroke.h>
#include <agg_ellipse.h>
#include <agg_gsv_text.h>
#include <agg_path_storage.h>
#include <agg_pixfmt_rgb.h>
#include <agg_rasterizer_scanline_aa.h>
#include <agg_renderer_base.h>
#include <agg_renderer_scanline.h>
#include <agg_rendering_buffer.h>
#include <agg_scanline_u.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <string>

namespace tactile::geom {
namespace {

// AGG's pixel (x, y) covers [x, x + 1] x [y, y + 1]; ours is centred on (x, y).
constexpr double kToAgg = 0.5;

class Canvas {
 public:
  explicit Canvas(RgbImage& image)
      : buffer_(reinterpret_cast<agg::int8u*>(image.data()), static_cast<unsigned>(image.width()),
                static_cast<unsigned>(image.height()), image.width() * 3),
        format_(buffer_),
        base_(format_) {}

  template <class VertexSource>
  void fill(VertexSource& path, Rgb8 colour) {
    rasterizer_.reset();
    rasterizer_.add_path(path);
    agg::render_scanlines_aa_solid(rasterizer_, scanline_, base_,
                                   agg::rgba8(colour.r, colour.g, colour.b));
  }

 private:
  agg::rendering_buffer buffer_;
  agg::pixfmt_rgb24 format_;  // bytes r, g, b: the layout of Rgb8
  agg::renderer_base<agg::pixfmt_rgb24> base_;
  agg::rasterizer_scanline_aa<> rasterizer_;
  agg::scanline_u8 scanline_;
};

agg::line_cap_e agg_cap(LineCap cap) {
  switch (cap) {
    case LineCap::butt:
      return agg::butt_cap;
    case LineCap::round:
      return agg::round_cap;
    case LineCap::square:
    default:
      return agg::square_cap;
  }
}

// Printable ASCII only: the gsv font has no other glyphs.
std::string printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c >= 32 && c < 127) out.push_back(c);
  }
  return out;
}

void stroke(RgbImage& image, agg::path_storage& path, Rgb8 colour, double width, LineCap cap,
            agg::line_join_e join) {
  if (image.empty() || !(width > 0.0)) return;
  agg::conv_stroke<agg::path_storage> outline(path);
  outline.width(width);
  outline.line_cap(agg_cap(cap));
  outline.line_join(join);
  Canvas(image).fill(outline, colour);
}

}  // namespace

void draw_line(RgbImage& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb8 colour,
               double width, LineCap cap) {
  agg::path_storage path;
  path.move_to(a.x() + kToAgg, a.y() + kToAgg);
  path.line_to(b.x() + kToAgg, b.y() + kToAgg);
  stroke(image, path, colour, width, cap, agg::miter_join);
}

void draw_polyline(RgbImage& image, const std::vector<Eigen::Vector2d>& points, Rgb8 colour,
                   double width) {
  if (points.size() < 2) return;
  agg::path_storage path;
  path.move_to(points[0].x() + kToAgg, points[0].y() + kToAgg);
  for (std::size_t i = 1; i < points.size(); ++i) {
    path.line_to(points[i].x() + kToAgg, points[i].y() + kToAgg);
  }
  stroke(image, path, colour, width, LineCap::round, agg::round_join);
}

void fill_rect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb8 colour) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width() - 1);
  y1 = std::min(y1, image.height() - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) image.at(x, y) = colour;
  }
}

void draw_rect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb8 colour) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  fill_rect(image, x0, y0, x1, y0, colour);
  fill_rect(image, x0, y1, x1, y1, colour);
  fill_rect(image, x0, y0, x0, y1, colour);
  fill_rect(image, x1, y0, x1, y1, colour);
}

void fill_circle(RgbImage& image, const Eigen::Vector2d& centre, double radius, Rgb8 colour) {
  if (image.empty() || !(radius > 0.0)) return;
  // Enough polygon sides that the outline departs from the circle by 0.01 px at most (AGG's
  // own count leaves the inscribed polygon 2% short of the disc's area).
  const double sides = std::ceil(M_PI / std::acos(std::max(0.0, 1.0 - 0.01 / radius)));
  agg::ellipse disc(centre.x() + kToAgg, centre.y() + kToAgg, radius, radius,
                    static_cast<unsigned>(std::clamp(sides, 16.0, 4096.0)));
  Canvas(image).fill(disc, colour);
}

double text_width(const std::string& text, double height_px) {
  const std::string shown = printable(text);
  if (shown.empty() || !(height_px > 0.0)) return 0.0;
  agg::gsv_text glyphs;
  glyphs.size(height_px);
  glyphs.text(shown.c_str());
  return glyphs.text_width();
}

void draw_text(RgbImage& image, const std::string& text, const Eigen::Vector2d& anchor,
               double height_px, Rgb8 colour, TextAlign align, double stroke_px) {
  const std::string shown = printable(text);
  if (image.empty() || shown.empty() || !(height_px > 0.0) || !(stroke_px > 0.0)) return;
  double x = anchor.x();
  if (align != TextAlign::left) {
    const double width = text_width(shown, height_px);
    x -= align == TextAlign::centre ? width / 2.0 : width;
  }
  agg::gsv_text glyphs;
  glyphs.flip(true);  // y grows downwards, as in the image
  glyphs.size(height_px);
  glyphs.start_point(x + kToAgg, anchor.y() + kToAgg);
  glyphs.text(shown.c_str());
  agg::conv_stroke<agg::gsv_text> outline(glyphs);
  outline.width(stroke_px);
  outline.line_cap(agg::round_cap);
  outline.line_join(agg::round_join);
  Canvas(image).fill(outline, colour);
}

}  // namespace tactile::geom
