#include "tactile/geom/raster_draw.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tactile::geom {
namespace {

const Rgb8 kWhite{255, 255, 255};
const Rgb8 kBlack{0, 0, 0};

bool touched(const RgbImage& image, int x, int y) { return image.at(x, y) != kWhite; }

// How much of pixel (x, y) was painted black over white, 0..1 (from the red channel).
double coverage(const RgbImage& image, int x, int y) { return 1.0 - image.at(x, y).r / 255.0; }

TEST(RasterDraw, HorizontalOnePixelLineCoversExactlyItsRowSpan) {
  RgbImage image(64, 24, kWhite);
  draw_line(image, {5, 10}, {50, 10}, kBlack);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool on = y == 10 && x >= 5 && x <= 50;
      EXPECT_EQ(image.at(x, y), on ? kBlack : kWhite) << x << ", " << y;
    }
  }
}

TEST(RasterDraw, ButtCapsStopAtTheEndPointsAndWidthGrowsAboutTheCentre) {
  RgbImage image(64, 40, kWhite);
  // 3 px wide, centred on row 20 (rows 19..21); flush ends at x = 10 and 30 cover half
  // of the end pixels.
  draw_line(image, {10, 20}, {30, 20}, kBlack, 3.0, LineCap::butt);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool row = y >= 19 && y <= 21;
      const double expected = !row || x < 10 || x > 30 ? 0.0 : (x == 10 || x == 30 ? 0.5 : 1.0);
      EXPECT_NEAR(coverage(image, x, y), expected, 0.01) << x << ", " << y;
    }
  }
}

TEST(RasterDraw, SlantedLineDarkensOnlyPixelsNearTheSegment) {
  RgbImage image(80, 80, kWhite);
  const Eigen::Vector2d a(8, 12), b(70, 55);
  const double width = 2.0;
  draw_line(image, a, b, kBlack, width, LineCap::butt);
  const Eigen::Vector2d d = (b - a).normalized();
  int on_centre = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Eigen::Vector2d p(x, y);
      const double t = (p - a).dot(d), along = (b - a).norm();
      const double across = std::abs(d.x() * (p - a).y() - d.y() * (p - a).x());
      // Pixel square: half-diagonal 0.71 px beyond the stroke's edge at the most.
      const bool near = across <= width / 2 + 0.71 && t >= -0.71 && t <= along + 0.71;
      if (!near) {
        EXPECT_FALSE(touched(image, x, y)) << x << ", " << y;
      }
      // A pixel the stroke covers whole: black.
      if (across <= width / 2 - 0.71 && t >= 0.71 && t <= along - 0.71) {
        EXPECT_NEAR(coverage(image, x, y), 1.0, 0.01) << x << ", " << y;
        ++on_centre;
      }
    }
  }
  EXPECT_GT(on_centre, 20);
  // Total ink is the stroke's area, width * length.
  double ink = 0.0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) ink += coverage(image, x, y);
  EXPECT_NEAR(ink, width * (b - a).norm(), 0.02 * width * (b - a).norm());
}

TEST(RasterDraw, RectanglesAreInclusiveAndClipped) {
  RgbImage image(20, 10, kWhite);
  fill_rect(image, 15, 8, 3, 2, kBlack);             // corners in either order
  draw_rect(image, -5, -5, 30, 4, Rgb8{255, 0, 0});  // mostly outside: bottom edge y = 4
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 20; ++x) {
      Rgb8 expected = kWhite;
      if (x >= 3 && x <= 15 && y >= 2 && y <= 8) expected = kBlack;
      if (y == 4) expected = Rgb8{255, 0, 0};
      EXPECT_EQ(image.at(x, y), expected) << x << ", " << y;
    }
  }
}

TEST(RasterDraw, FilledCircleHasTheDiscsAreaAndNothingOutside) {
  RgbImage image(40, 40, kWhite);
  const Eigen::Vector2d c(19.3, 20.6);
  const double r = 7.5;
  fill_circle(image, c, r, kBlack);
  double ink = 0.0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      const double d = (Eigen::Vector2d(x, y) - c).norm();
      if (d > r + 0.71) {
        EXPECT_FALSE(touched(image, x, y)) << x << ", " << y;
      }
      if (d < r - 0.71) {
        EXPECT_NEAR(coverage(image, x, y), 1.0, 0.01) << x << ", " << y;
      }
      ink += coverage(image, x, y);
    }
  }
  EXPECT_NEAR(ink, M_PI * r * r, 0.01 * M_PI * r * r);
}

TEST(RasterDraw, TextDarkensPixelsInsideItsBoxOnly) {
  RgbImage image(400, 100, kWhite);
  const std::string label = "Tactile 42 (mm) gjpqy";
  const double height = 20.0, stroke = 1.0;
  const Eigen::Vector2d anchor(30, 60);  // left end of the baseline
  draw_text(image, label, anchor, height, kBlack, TextAlign::left, stroke);
  const double width = text_width(label, height);
  ASSERT_GT(width, 10 * height * 0.5);  // 21 characters, none narrower than a space
  // The box: brackets rise 1.2 `height` above the baseline (capitals `height`), descenders
  // height / 3 below; the stroke adds half its width, antialiasing one pixel.
  const double margin = stroke / 2 + 1.0;
  int inside = 0, low_ink = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (!touched(image, x, y)) continue;
      EXPECT_GE(x, anchor.x() - margin) << x << ", " << y;
      EXPECT_LE(x, anchor.x() + width + margin) << x << ", " << y;
      EXPECT_GE(y, anchor.y() - 1.2 * height - margin) << x << ", " << y;
      EXPECT_LE(y, anchor.y() + height / 3 + margin) << x << ", " << y;
      ++inside;
      low_ink += y > anchor.y() + 1;  // descenders of g, j, p, q, y
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(low_ink, 20);
}

TEST(RasterDraw, TextWidthScalesWithHeightAndAlignmentShiftsTheLabel) {
  EXPECT_NEAR(text_width("0.125", 20.0), 2.0 * text_width("0.125", 10.0), 1e-9);
  EXPECT_GT(text_width("0.1250", 10.0), text_width("0.125", 10.0));
  EXPECT_EQ(text_width("", 10.0), 0.0);
  EXPECT_EQ(text_width("\xc2\xb1", 10.0), 0.0);  // non-ASCII bytes are skipped
  // Right-aligned at x = 300: the ink ends at 300.
  RgbImage image(400, 40, kWhite);
  draw_text(image, "HH", {300, 30}, 12.0, kBlack, TextAlign::right);
  int right_most = -1, left_most = 1000;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 400; ++x) {
      if (touched(image, x, y))
        right_most = std::max(right_most, x), left_most = std::min(left_most, x);
    }
  }
  EXPECT_LE(right_most, 301);
  EXPECT_GE(left_most, 300 - text_width("HH", 12.0) - 1);
  EXPECT_GT(right_most - left_most, 12);
}

TEST(RasterDraw, ShapesOutsideTheImageAreClipped) {
  RgbImage image(10, 10, kWhite);
  draw_line(image, {-100, -100}, {1000, 1000}, kBlack, 3.0);
  draw_polyline(image, {{-5, 5}, {5, -5}, {15, 5}}, kBlack, 2.0);
  fill_circle(image, {-50, 5}, 4.0, kBlack);
  draw_text(image, "outside", {500, 500}, 10.0, kBlack);
  EXPECT_EQ(image.at(5, 5), kBlack);  // the diagonal
  EXPECT_EQ(image.at(0, 9), kWhite);
  RgbImage empty;
  draw_line(empty, {0, 0}, {5, 5}, kBlack);  // no pixels: nothing to do
  draw_text(empty, "x", {0, 0}, 10.0, kBlack);
}

}  // namespace
}  // namespace tactile::geom
