// Depth image files: PNG through libgeom's png_io (libpng), TIFF through libtiff (the one
// translation unit that includes it), PGM/PPM read here (a text header and raw samples).
#include "tactile/sense/depth_image_io.hpp"

#ifdef TACTILE_HAVE_TIFF
#include <tiffio.h>
#endif

#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/geom/raster_image.hpp"

namespace tactile::sense {
namespace {

void check_scale(double mm_per_unit, const std::string& path) {
  if (!(mm_per_unit > 0) || !std::isfinite(mm_per_unit)) {
    throw InputError(
        path, "bad scale " + std::to_string(mm_per_unit) + " (mm per unit must be finite and > 0)");
  }
}

std::string channels_message(int channels) {
  return std::to_string(channels) + " channels: expected one";
}

std::string sample_message(const std::string& kind) {
  return kind + " image: expected 16-bit or 32-bit float depth";
}

// Stored value * scale, or 0 when that is not a finite positive depth.
float to_mm(double stored, double mm_per_unit) {
  const double mm = stored * mm_per_unit;
  return (std::isfinite(mm) && mm > 0) ? static_cast<float>(mm) : 0.0f;
}

DepthImage read_png_depth(const std::string& path, double mm_per_unit) {
  const geom::PngInfo info = geom::read_png_info(path);
  if (info.channels != 1) throw InputError(path, channels_message(info.channels));
  if (info.bit_depth != 16) throw InputError(path, sample_message("8-bit"));
  const geom::Grey16Image stored = geom::read_png_grey16(path);
  DepthImage image{stored.width(), stored.height(), {}};
  image.depth_mm.reserve(stored.pixels().size());
  for (std::uint16_t v : stored.pixels()) image.depth_mm.push_back(to_mm(v, mm_per_unit));
  return image;
}

#ifdef TACTILE_HAVE_TIFF
// libtiff's messages go to the reader instead of stderr.
int keep_tiff_message(TIFF*, void* user_data, const char* module, const char* format,
                      va_list args) {
  auto* message = static_cast<std::string*>(user_data);
  if (message->empty()) {
    char buffer[256];
    std::vsnprintf(buffer, sizeof buffer, format, args);
    *message = buffer;
  }
  return 1;
}

int drop_tiff_message(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
  void operator()(TIFF* tiff) const { TIFFClose(tiff); }
};

// The first image of a TIFF file: one channel, uint16 or float32 samples, in strips.
DepthImage read_tiff_depth(const std::string& path, double mm_per_unit) {
  std::string message;
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, keep_tiff_message, &message);
  TIFFOpenOptionsSetWarningHandlerExtR(options, drop_tiff_message, nullptr);
  std::unique_ptr<TIFF, TiffCloser> tiff(TIFFOpenExt(path.c_str(), "r", options));
  TIFFOpenOptionsFree(options);
  const auto fail = [&]() {
    return InputError(path,
                      "cannot decode the image" + (message.empty() ? "" : " (" + message + ")"));
  };
  if (!tiff) throw fail();
  std::uint32_t width = 0, height = 0;
  std::uint16_t channels = 1, bits = 1, format = SAMPLEFORMAT_UINT;
  if (!TIFFGetField(tiff.get(), TIFFTAG_IMAGEWIDTH, &width) ||
      !TIFFGetField(tiff.get(), TIFFTAG_IMAGELENGTH, &height)) {
    throw fail();
  }
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLESPERPIXEL, &channels);
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLEFORMAT, &format);
  if (channels != 1) throw InputError(path, channels_message(channels));
  const bool u16 = bits == 16 && format == SAMPLEFORMAT_UINT;
  const bool f32 = bits == 32 && format == SAMPLEFORMAT_IEEEFP;
  if (!u16 && !f32) {
    std::string kind = "unsupported";
    if (bits <= 8) kind = "8-bit";
    if (bits == 16 && format == SAMPLEFORMAT_INT) kind = "signed 16-bit";
    if (bits == 32 && format == SAMPLEFORMAT_INT) kind = "32-bit integer";
    if (bits == 64 && format == SAMPLEFORMAT_IEEEFP) kind = "64-bit float";
    throw InputError(path, sample_message(kind));
  }
  if (width == 0 || height == 0 || width > (1u << 15) || height > (1u << 15)) throw fail();
  if (TIFFIsTiled(tiff.get())) {
    throw InputError(path, "cannot decode the image (tiled TIFF: expected strips)");
  }
  const tmsize_t row_bytes = TIFFScanlineSize(tiff.get());
  if (row_bytes != static_cast<tmsize_t>(width) * (bits / 8)) throw fail();
  DepthImage image{static_cast<int>(width), static_cast<int>(height), {}};
  image.depth_mm.resize(static_cast<std::size_t>(width) * height);
  std::vector<unsigned char> row(static_cast<std::size_t>(row_bytes));
  for (std::uint32_t v = 0; v < height; ++v) {
    if (TIFFReadScanline(tiff.get(), row.data(), v, 0) < 0) throw fail();
    for (std::uint32_t u = 0; u < width; ++u) {
      double stored = 0.0;
      if (u16) {
        std::uint16_t s = 0;
        std::memcpy(&s, row.data() + 2 * u, 2);  // libtiff gives host byte order
        stored = s;
      } else {
        float s = 0.0f;
        std::memcpy(&s, row.data() + 4 * u, 4);
        stored = s;
      }
      image.at(static_cast<int>(u), static_cast<int>(v)) = to_mm(stored, mm_per_unit);
    }
  }
  return image;
}
#else
// A build without libtiff (the core alone) reads PNG and PGM depth images only.
DepthImage read_tiff_depth(const std::string& path, double) {
  throw InputError(path,
                   "TIFF depth images need libtiff, which is not in this build "
                   "(install libtiff-dev and configure again)");
}
#endif

// PGM (P2 text, P5 binary) and, to name it in the error, PBM/PPM. Binary 16-bit samples
// are big-endian (the Netpbm format).
DepthImage read_pnm_depth(const std::string& path, const std::string& bytes, double mm_per_unit) {
  std::size_t at = 2;
  const auto next_number = [&]() -> long {
    while (at < bytes.size()) {
      if (bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n') ++at;
      } else if (std::isspace(static_cast<unsigned char>(bytes[at]))) {
        ++at;
      } else {
        break;
      }
    }
    long value = 0;
    std::size_t digits = 0;
    while (at < bytes.size() && bytes[at] >= '0' && bytes[at] <= '9' && digits < 9) {
      value = 10 * value + (bytes[at++] - '0');
      ++digits;
    }
    return digits > 0 ? value : -1;
  };
  const char kind = bytes[1];
  const bool bitmap = kind == '1' || kind == '4', colour = kind == '3' || kind == '6';
  const long width = next_number(), height = next_number();
  const long maxval = bitmap ? 1 : next_number();
  if (width <= 0 || height <= 0 || maxval <= 0 || maxval > 65535 || width > (1 << 15) ||
      height > (1 << 15)) {
    throw InputError(path, "cannot decode the image (bad PNM header)");
  }
  if (colour) throw InputError(path, channels_message(3));
  if (maxval < 256) throw InputError(path, sample_message("8-bit"));
  DepthImage image{static_cast<int>(width), static_cast<int>(height), {}};
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  image.depth_mm.reserve(count);
  if (kind == '5') {
    ++at;  // the one whitespace byte after maxval
    if (bytes.size() < at + 2 * count)
      throw InputError(path, "cannot decode the image (truncated PGM)");
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned hi = static_cast<unsigned char>(bytes[at + 2 * i]);
      const unsigned lo = static_cast<unsigned char>(bytes[at + 2 * i + 1]);
      image.depth_mm.push_back(to_mm((hi << 8) | lo, mm_per_unit));
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const long v = next_number();
      if (v < 0 || v > maxval) throw InputError(path, "cannot decode the image (bad PGM sample)");
      image.depth_mm.push_back(to_mm(static_cast<double>(v), mm_per_unit));
    }
  }
  return image;
}

}  // namespace

DepthImage read_depth_image(const std::string& path, const DepthImageReadOptions& options) {
  check_scale(options.mm_per_unit, path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the file");
  char magic[4] = {};
  in.read(magic, 4);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  if (got >= 4 && std::memcmp(magic, "\x89PNG", 4) == 0) {
    return read_png_depth(path, options.mm_per_unit);
  }
  if (got >= 4 && (std::memcmp(magic, "II*\0", 4) == 0 || std::memcmp(magic, "MM\0*", 4) == 0)) {
    return read_tiff_depth(path, options.mm_per_unit);
  }
  if (got >= 2 && magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '6') {
    in.seekg(0);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return read_pnm_depth(path, bytes, options.mm_per_unit);
  }
  throw InputError(path, "cannot decode the image");
}

void write_depth_png(const std::string& path, const DepthImage& image, double mm_per_unit) {
  check_scale(mm_per_unit, path);
  check_depth_image(image, path.c_str());
  const std::filesystem::path p(path);
  if (p.extension() != ".png") throw InputError(path, "depth images are written as .png");
  geom::Grey16Image stored(image.width, image.height);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float d = image.at(u, v);
      const double units = is_valid_depth(d) ? std::round(d / mm_per_unit) : 0.0;
      if (units > 65535) {
        throw InputError(path, "depth " + std::to_string(d) + " mm exceeds 65535 units");
      }
      stored.at(u, v) = static_cast<std::uint16_t>(units);
    }
  }
  geom::write_png(path, stored);
}

}  // namespace tactile::sense
