#pragma once
// Antialiased drawing on an RgbImage for the toolkit's figures (Anti-Grain Geometry, kept
// in the .cpp): lines and polylines of a given width, rectangles, filled circles and text.
//
// Coordinates are pixels with the centre of pixel (x, y) at (x, y): a pixel covers
// [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5], y grows downwards. So a 1-px line from (5, 10)
// to (50, 10) with square caps covers exactly row 10, columns 5..50. Everything is clipped
// to the image; colours are painted opaque, partial coverage blends with what is there.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/geom/raster_image.hpp"

namespace tactile::geom {

// How a line ends: flush at the end point, extended by half the width (default: the end
// pixels are covered, as with pixel-based line drawing), or rounded.
enum class LineCap { butt, square, round };

// A straight line from a to b, `width` px wide.
void draw_line(RgbImage& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb8 colour,
               double width = 1.0, LineCap cap = LineCap::square);

// Points joined by one stroke with round joins and caps (no darker overlaps at the joins).
void draw_polyline(RgbImage& image, const std::vector<Eigen::Vector2d>& points, Rgb8 colour,
                   double width = 1.0);

// The pixels x0..x1, y0..y1 (inclusive, either order), not antialiased.
void fill_rect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb8 colour);
// The 1-px border of the same pixel rectangle.
void draw_rect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb8 colour);

// A disc of `radius` px about `centre` (radius r + 0.5 covers the pixels within r of it).
void fill_circle(RgbImage& image, const Eigen::Vector2d& centre, double radius, Rgb8 colour);

// Text in a single-stroke vector font (AGG's gsv font; printable ASCII, other bytes are
// skipped). `height_px` is the height of capitals and digits; descenders reach height_px / 3
// below the baseline, brackets and '$' 1.2 height_px above it (plus half the stroke). The
// anchor is on the baseline, at the left end, the middle or the right end of the label.
enum class TextAlign { left, centre, right };
void draw_text(RgbImage& image, const std::string& text, const Eigen::Vector2d& anchor,
               double height_px, Rgb8 colour, TextAlign align = TextAlign::left,
               double stroke_px = 1.0);

// The advance width of `text` at `height_px` (the ink lies within it, give or take half the
// stroke), for placing labels.
double text_width(const std::string& text, double height_px);

}  // namespace tactile::geom
