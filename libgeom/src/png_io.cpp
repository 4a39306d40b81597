// The one translation unit that includes libpng. libpng reports errors by longjmp out of
// its C frames: the functions that call setjmp below create every C++ object before it
// (or own none), so that no destructor is skipped, and turn libpng's message into an
// exception only after they have returned.
#include "tactile/geom/png_io.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <ostream>

#include "tactile/geom/atomic_file.hpp"

namespace tactile::geom {
namespace {

// Refuse images whose pixels would not fit in memory (libpng's own limit is 10^6 x 10^6).
constexpr png_uint_32 kMaxSide = 1u << 15;
constexpr std::size_t kMaxPixels = std::size_t{1} << 28;

struct Messages {
  char error[200] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* messages = static_cast<Messages*>(png_get_error_ptr(png));
  std::snprintf(messages->error, sizeof messages->error, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

bool little_endian_host() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

enum class Target { header, rgb8, grey16 };

// What decode() found and, unless only the header was asked for, the samples: rows of
// width * 3 bytes (rgb8) or width host-order uint16 (grey16).
struct Decoded {
  PngInfo info;
  std::vector<unsigned char> bytes;
  std::vector<png_bytep> rows;
};

// Reads `file` (positioned after the 8-byte signature) into `out`, whose buffers live
// outside this frame. Returns false with the message in `messages` when libpng fails. For
// Target::grey16, a PNG of another kind stops after the header (out->rows stays empty).
bool decode(std::FILE* file, Target target, Decoded* out, Messages* messages) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, messages, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(messages->error, sizeof messages->error, "cannot start libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(messages->error, sizeof messages->error, "cannot start libpng");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_set_user_limits(png, kMaxSide, kMaxSide);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int colour_type = png_get_color_type(png, info);
  out->info.width = static_cast<int>(width);
  out->info.height = static_cast<int>(height);
  out->info.channels = colour_type == PNG_COLOR_TYPE_PALETTE ? 3 : png_get_channels(png, info);
  out->info.bit_depth = png_get_bit_depth(png, info);
  out->info.palette = colour_type == PNG_COLOR_TYPE_PALETTE;
  if (target == Target::header) {
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
  }
  if (target == Target::grey16 &&
      (colour_type != PNG_COLOR_TYPE_GRAY || out->info.bit_depth != 16)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
  }
  if (static_cast<std::size_t>(width) * height > kMaxPixels) png_error(png, "image too large");
  if (target == Target::rgb8) {
    png_set_expand(png);  // palette -> RGB, 1/2/4-bit grey -> 8-bit, tRNS -> alpha
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    png_set_gray_to_rgb(png);
  } else if (little_endian_host()) {
    png_set_swap(png);  // PNG stores 16-bit samples big-endian
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  if (row_bytes != static_cast<std::size_t>(width) * (target == Target::rgb8 ? 3 : 2)) {
    png_error(png, "unexpected row layout");
  }
  bool allocated = true;
  try {
    out->bytes.resize(row_bytes * height);
    out->rows.resize(height);
  } catch (const std::bad_alloc&) {
    allocated = false;
  }
  if (!allocated) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < height; ++y) out->rows[y] = out->bytes.data() + y * row_bytes;
  png_read_image(png, out->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

Decoded read(const std::string& path, Target target) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "file not found");
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(path, "cannot open the file");
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw InputError(path, "not a PNG file");
  }
  Decoded decoded;
  Messages messages;
  if (!decode(file.get(), target, &decoded, &messages)) {
    throw InputError(path, std::string("truncated or corrupt PNG (") + messages.error + ")");
  }
  return decoded;
}

std::string describe(const PngInfo& info) {
  const char* kinds[] = {"", "grey", "grey + alpha", "RGB", "RGBA"};
  const char* kind = info.palette ? "palette" : kinds[info.channels];
  return std::to_string(info.bit_depth) + "-bit " + kind + " PNG";
}

// Encodes `samples` (rows of width pixels, no padding; `rows` is sized to the height) into
// `out`. Returns false with the message in `messages` when libpng fails.
bool encode(const unsigned char* samples, int width, int height, int colour_type, int bit_depth,
            std::vector<png_bytep>* rows, std::vector<unsigned char>* out, Messages* messages) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, messages, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(messages->error, sizeof messages->error, "cannot start libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(messages->error, sizeof messages->error, "cannot start libpng");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  const auto write = [](png_structp p, png_bytep data, png_size_t length) {
    auto* bytes = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
    bool stored = true;
    try {
      bytes->insert(bytes->end(), data, data + length);
    } catch (const std::bad_alloc&) {
      stored = false;
    }
    if (!stored) png_error(p, "out of memory");
  };
  png_set_write_fn(png, out, write, [](png_structp) {});
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, colour_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16 && little_endian_host()) png_set_swap(png);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * (bit_depth / 8) *
                                (colour_type == PNG_COLOR_TYPE_RGB ? 3 : 1);
  for (int y = 0; y < height; ++y) {
    (*rows)[static_cast<std::size_t>(y)] =
        const_cast<png_bytep>(samples) + static_cast<std::size_t>(y) * row_bytes;
  }
  png_write_image(png, rows->data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

void write(const std::string& path, const unsigned char* samples, int width, int height,
           int colour_type, int bit_depth) {
  if (width <= 0 || height <= 0) throw InputError(path, "empty image");
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  std::vector<unsigned char> bytes;
  Messages messages;
  if (!encode(samples, width, height, colour_type, bit_depth, &rows, &bytes, &messages)) {
    throw Error(path, std::string("PNG encoding failed (") + messages.error + ")");
  }
  write_file_atomically(path, [&](std::ostream& stream) {
    stream.write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace

PngInfo read_png_info(const std::string& path) { return read(path, Target::header).info; }

RgbImage read_png_rgb(const std::string& path) {
  const Decoded decoded = read(path, Target::rgb8);
  RgbImage image(decoded.info.width, decoded.info.height);
  std::memcpy(image.data(), decoded.bytes.data(), decoded.bytes.size());
  return image;
}

Grey16Image read_png_grey16(const std::string& path) {
  const Decoded decoded = read(path, Target::grey16);
  if (decoded.rows.empty())
    throw InputError(path, describe(decoded.info) + ": expected 16-bit grey");
  Grey16Image image(decoded.info.width, decoded.info.height);
  std::memcpy(image.data(), decoded.bytes.data(), decoded.bytes.size());
  return image;
}

void write_png(const std::string& path, const RgbImage& image) {
  write(path, reinterpret_cast<const unsigned char*>(image.data()), image.width(), image.height(),
        PNG_COLOR_TYPE_RGB, 8);
}

void write_png(const std::string& path, const Grey16Image& image) {
  write(path, reinterpret_cast<const unsigned char*>(image.data()), image.width(), image.height(),
        PNG_COLOR_TYPE_GRAY, 16);
}

}  // namespace tactile::geom
