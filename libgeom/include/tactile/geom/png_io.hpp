#pragma once
// PNG files of raster_image.hpp's images (libpng, kept in the .cpp): 8-bit RGB figures and
// 16-bit grey depth images, both exact (lossless; 16-bit samples as stored).
#include <string>

#include "tactile/geom/raster_image.hpp"

namespace tactile::geom {

// The image header of a PNG file as stored.
struct PngInfo {
  int width = 0;
  int height = 0;
  int channels = 0;   // 1 grey, 2 grey + alpha, 3 RGB or palette, 4 RGB + alpha
  int bit_depth = 0;  // bits per sample: 1, 2, 4, 8 or 16
  bool palette = false;
};

// Reads the header only. Throws InputError(path, reason) for a missing file ("file not
// found"), a file that is not a PNG ("not a PNG file") or a corrupt header.
PngInfo read_png_info(const std::string& path);

// Any PNG as 8-bit RGB: grey and palette images are expanded, alpha is dropped, 16-bit
// samples keep their high byte. Throws InputError(path, reason) as read_png_info, and for a
// truncated or corrupt file ("truncated or corrupt PNG (...)").
RgbImage read_png_rgb(const std::string& path);

// A 16-bit single-channel PNG, samples exactly as stored. Throws InputError(path, reason)
// as read_png_rgb, and for any other kind of PNG ("8-bit RGB PNG: expected 16-bit grey").
Grey16Image read_png_grey16(const std::string& path);

// Writes 8-bit RGB or 16-bit grey through write_file_atomically. Throws InputError(path,
// "empty image") for a 0-pixel image, Error(path, reason) when the file cannot be written.
void write_png(const std::string& path, const RgbImage& image);
void write_png(const std::string& path, const Grey16Image& image);

}  // namespace tactile::geom
