#include "tactile/geom/png_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

namespace fs = std::filesystem;

class PngIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tactile_png_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::size_t file_count() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file();
    return n;
  }
  fs::path dir_;
};

RgbImage random_rgb(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  RgbImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.at(x, y) =
          Rgb8{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
               static_cast<std::uint8_t>(byte(rng))};
    }
  }
  return image;
}

// Reads back the exception's where() and reason(), or fails.
template <class F>
std::pair<std::string, std::string> input_error_of(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return {e.where(), e.reason()};
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}

TEST_F(PngIo, RgbRoundTripIsExact) {
  const RgbImage image = random_rgb(37, 23, 11);  // odd sizes: no row padding assumed
  write_png(path("a.png"), image);
  const PngInfo info = read_png_info(path("a.png"));
  EXPECT_EQ(info.width, 37);
  EXPECT_EQ(info.height, 23);
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.bit_depth, 8);
  const RgbImage back = read_png_rgb(path("a.png"));
  ASSERT_EQ(back.width(), 37);
  ASSERT_EQ(back.height(), 23);
  EXPECT_EQ(back.pixels(), image.pixels());
  EXPECT_EQ(file_count(), 1u);  // no temporary file left
}

TEST_F(PngIo, Grey16RoundTripIsExactOverTheWholeRange) {
  Grey16Image image(257, 3);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> sample(0, 65535);
  for (int x = 0; x < 257; ++x) {
    image.at(x, 0) = static_cast<std::uint16_t>(x == 256 ? 65535 : x * 256 + x);  // both bytes
    image.at(x, 1) = static_cast<std::uint16_t>(sample(rng));
    image.at(x, 2) = static_cast<std::uint16_t>(x);  // high byte 0 (or 1): byte order shows
  }
  write_png(path("d.png"), image);
  const PngInfo info = read_png_info(path("d.png"));
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.bit_depth, 16);
  const Grey16Image back = read_png_grey16(path("d.png"));
  ASSERT_EQ(back.width(), 257);
  ASSERT_EQ(back.height(), 3);
  EXPECT_EQ(back.pixels(), image.pixels());
  // As RGB, a 16-bit sample keeps its high byte.
  const RgbImage rgb = read_png_rgb(path("d.png"));
  EXPECT_EQ(rgb.at(1, 0), (Rgb8{1, 1, 1}));  // 257
  EXPECT_EQ(rgb.at(200, 2), (Rgb8{0, 0, 0}));
}

TEST_F(PngIo, MissingFileAndBadPathAreInputErrorsNamingTheFile) {
  const std::string missing = path("none.png");
  EXPECT_EQ(input_error_of([&] { read_png_rgb(missing); }),
            std::make_pair(missing, std::string("file not found")));
  const std::string below_a_file = path("none.png/x.png");
  EXPECT_EQ(input_error_of([&] { read_png_grey16(below_a_file); }).first, below_a_file);
  EXPECT_EQ(input_error_of([&] { read_png_info(dir_.string()); }).second, "file not found");
}

TEST_F(PngIo, TruncatedPngIsAnInputErrorNamingTheFile) {
  write_png(path("full.png"), random_rgb(64, 64, 3));  // random: does not compress
  std::ifstream in(path("full.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 10000u);
  for (std::size_t keep : {bytes.size() / 2, std::size_t{20}, std::size_t{8}, std::size_t{3}}) {
    const std::string cut = path("cut" + std::to_string(keep) + ".png");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    const auto [where, reason] = input_error_of([&] { read_png_rgb(cut); });
    EXPECT_EQ(where, cut);
    if (keep >= 8) {
      EXPECT_EQ(reason.rfind("truncated or corrupt PNG (", 0), 0u) << keep << ": " << reason;
    } else {
      EXPECT_EQ(reason, "not a PNG file");
    }
  }
  // A flipped byte in the image data fails the CRC or the zlib stream.
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] = static_cast<char>(corrupt[bytes.size() / 2] ^ 0x5a);
  std::ofstream(path("corrupt.png"), std::ios::binary) << corrupt;
  EXPECT_EQ(input_error_of([&] { read_png_rgb(path("corrupt.png")); }).first, path("corrupt.png"));
}

TEST_F(PngIo, OtherFilesAndOtherKindsAreRefused) {
  std::ofstream(path("text.png")) << "not an image at all\n";
  EXPECT_EQ(input_error_of([&] { read_png_rgb(path("text.png")); }).second, "not a PNG file");
  write_png(path("rgb.png"), random_rgb(4, 4, 1));
  EXPECT_EQ(input_error_of([&] { read_png_grey16(path("rgb.png")); }).second,
            "8-bit RGB PNG: expected 16-bit grey");
}

TEST_F(PngIo, EmptyImageAndUnwritablePathWriteNothing) {
  EXPECT_EQ(input_error_of([&] { write_png(path("e.png"), RgbImage()); }).second, "empty image");
  try {
    write_png(path("no/such/dir/a.png"), random_rgb(2, 2, 1));
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path("no/such/dir/a.png"));
  }
  EXPECT_EQ(file_count(), 0u);
}

}  // namespace
}  // namespace tactile::geom
