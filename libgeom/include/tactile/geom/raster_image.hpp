#pragma once
// In-memory raster images: 8-bit RGB (figures) and 16-bit grey (depth maps). Row-major,
// pixel (x, y) is column x, row y counted from the top-left corner. PNG files: png_io.hpp;
// lines, shapes and text: raster_draw.hpp.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {

struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
  friend bool operator!=(Rgb8 a, Rgb8 b) { return !(a == b); }
};
static_assert(sizeof(Rgb8) == 3, "Rgb8 pixels are stored as packed r, g, b bytes");

// A width x height array of pixels. Pixel is Rgb8 or std::uint16_t (see the aliases below).
template <class Pixel>
class RasterImage {
 public:
  RasterImage() = default;
  // Throws Error("raster image", ...) for a negative size.
  RasterImage(int width, int height, Pixel fill = Pixel{}) : width_(width), height_(height) {
    if (width < 0 || height < 0) throw Error("raster image", "negative size");
    pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return pixels_.empty(); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  // Unchecked: (x, y) must be inside the image.
  Pixel& at(int x, int y) { return pixels_[index(x, y)]; }
  const Pixel& at(int x, int y) const { return pixels_[index(x, y)]; }

  // Row-major, width() pixels per row, no padding.
  Pixel* data() { return pixels_.data(); }
  const Pixel* data() const { return pixels_.data(); }
  const std::vector<Pixel>& pixels() const { return pixels_; }

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }

  int width_ = 0;
  int height_ = 0;
  std::vector<Pixel> pixels_;
};

using RgbImage = RasterImage<Rgb8>;              // figures; new images default to black
using Grey16Image = RasterImage<std::uint16_t>;  // depth images in stored units

}  // namespace tactile::geom
