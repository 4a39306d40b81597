// Depth images, intrinsics, raw disparity and back-projection, checked on the real frames
// in ../shared/data/kinect (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/sense/depth_image_io.hpp"
#include "tactile/sense/depth_to_cloud.hpp"
#include "tactile/sense/kinect_disparity.hpp"
#include "tactile/sense/kinect_frame.hpp"
#include "tactile/sense/kinect_intrinsics.hpp"

namespace tactile::sense {
namespace {

namespace fs = std::filesystem;

const std::string kPclFrame =
    std::string(TACTILE_SHARED_DIR) + "/data/kinect/pcl/frame_20121214T142255.814212";
const std::string kTumDepth = std::string(TACTILE_SHARED_DIR) + "/data/kinect/tum/TUM_depth.png";

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tactile_kinect_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(KinectDisparity, ModelsAgreeWithTheirPublishedFormulas) {
  for (int raw : {400, 600, 800, 1000}) {
    EXPECT_NEAR(raw_disparity_to_depth_mm(raw), 1000.0 * 351.3 / (1092.5 - raw), 1e-9);
    EXPECT_NEAR(raw_disparity_to_depth_mm(raw, burrus_raw_disparity_model()),
                1000.0 / (-0.0030711016 * raw + 3.3309495161), 1e-9);
  }
}

TEST(KinectDisparity, InvalidRawGivesZeroAndInverseRoundTrips) {
  EXPECT_EQ(raw_disparity_to_depth_mm(kKinectRawInvalid), 0.0);
  EXPECT_EQ(raw_disparity_to_depth_mm(1100), 0.0);  // beyond the offset: "beyond infinity"
  for (double z : {500.0, 1234.5, 4000.0}) {
    EXPECT_NEAR(raw_disparity_to_depth_mm(depth_mm_to_raw_disparity(z)), z, 1e-9);
  }
}

TEST(KinectDisparity, ResolutionGrowsWithTheSquareOfDepth) {
  // One raw step is z^2 / 351.3 m: 2.85 mm at 1 m, four times that at 2 m.
  EXPECT_NEAR(depth_resolution_mm(1000.0), 1000.0 / 351.3, 1e-12);
  EXPECT_NEAR(depth_resolution_mm(2000.0) / depth_resolution_mm(1000.0), 4.0, 1e-12);
  const double raw = 800;
  const double step = raw_disparity_to_depth_mm(raw + 1) - raw_disparity_to_depth_mm(raw);
  EXPECT_NEAR(step, depth_resolution_mm(raw_disparity_to_depth_mm(raw)), 0.01 * step);
}

TEST(KinectFrame, RawFromDepthIsTheNearestRawValue) {
  DepthImage depth{3, 1, {0.0f, 1000.0f, 1e7f}};
  const std::vector<std::uint16_t> raw = raw_from_depth_image(depth);
  EXPECT_EQ(raw[0], kKinectRawInvalid);
  EXPECT_EQ(raw[1], static_cast<std::uint16_t>(std::lround(1092.5 - 351.3)));
  EXPECT_EQ(raw[2], 1092);  // 1e4 m is still below the offset
  const DepthImage back = depth_image_from_raw(raw, 3, 1);
  EXPECT_EQ(back.depth_mm[0], 0.0f);
  EXPECT_NEAR(back.depth_mm[1], 1000.0, depth_resolution_mm(1000.0) / 2);
}

TEST(KinectIntrinsics, ParsesFourOrSixValuesAndRejectsBadOnes) {
  const CameraIntrinsics k = parse_intrinsics("517.3,516.5,318.6,255.3", "--intrinsics");
  EXPECT_EQ(k.fx, 517.3);
  EXPECT_EQ(k.cy, 255.3);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(parse_intrinsics("300,300,160,120,320,240", "x").height, 240);
  EXPECT_THROW(parse_intrinsics("525,525,320", "x"), InputError);
  EXPECT_THROW(parse_intrinsics("525,abc,320,240", "x"), InputError);
  EXPECT_THROW(parse_intrinsics("-1,525,320,240", "x"), InputError);
  EXPECT_THROW(parse_intrinsics("525,525,320,240,64.5,48", "x"), InputError);
}

TEST(DepthToCloud, BackProjectsThroughThePinholeModel) {
  CameraIntrinsics k{100.0, 200.0, 1.0, 0.5, 3, 2};
  DepthImage image{3, 2, {0.0f, 1000.0f, 0.0f, 0.0f, 0.0f, 2000.0f}};
  const geom::PointCloud cloud = depth_to_cloud(image, k);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(0.0, -0.5 * 1000.0 / 200.0, 1000.0));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3d(1.0 * 2000.0 / 100.0, 0.5 * 2000.0 / 200.0, 2000.0));

  DepthToCloudOptions organized;
  organized.organized = true;
  organized.add_pixel_scalars = true;
  const geom::PointCloud all = depth_to_cloud(image, k, organized);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all.points[0], Eigen::Vector3d::Zero());
  EXPECT_EQ(all.scalars.at("valid"), (std::vector<double>{0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(all.scalars.at("u")[5], 2.0);
  EXPECT_EQ(all.scalars.at("v")[5], 1.0);
}

TEST(DepthToCloud, RejectsAnImageOfTheWrongSize) {
  DepthImage image{320, 240, std::vector<float>(320 * 240, 1000.0f)};
  try {
    depth_to_cloud(image, ros_default_intrinsics());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "depth_to_cloud: depth image is 320x240, intrinsics are for 640x480");
  }
}

TEST(DepthToCloud, ReproducesPclOpenNiFrameTo1e6m) {
  if (!fs::exists(kPclFrame + "_depth.tiff") || !fs::exists(kPclFrame + ".pcd")) {
    GTEST_SKIP() << "../shared/data/kinect/pcl not present";
  }
  const DepthImage depth = read_depth_image(kPclFrame + "_depth.tiff");  // mm per unit 1
  ASSERT_EQ(depth.width, 640);
  ASSERT_EQ(depth.height, 480);
  const geom::PointCloud cloud = depth_to_cloud(depth, pcl_openni_intrinsics());  // .xml
  eval::CloudReadOptions read;
  read.scale = 1000.0;  // metres -> mm
  read.drop_non_finite = true;
  const geom::PointCloud reference = eval::read_cloud(kPclFrame + ".pcd", read);
  ASSERT_EQ(cloud.size(), reference.size());  // same valid pixels, same row-major order
  EXPECT_EQ(cloud.size(), 271575u);
  double worst = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    worst = std::max(worst, (cloud.points[i] - reference.points[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-3) << "mm";  // 1e-6 m
  RecordProperty("max_abs_difference_mm", std::to_string(worst));
}

TEST(DepthToCloud, TumFrameHasTheExpectedValidPixelsAndRange) {
  if (!fs::exists(kTumDepth)) GTEST_SKIP() << "../shared/data/kinect/tum not present";
  DepthImageReadOptions tum;
  tum.mm_per_unit = 0.2;  // 5000 units per metre
  const DepthImage depth = read_depth_image(kTumDepth, tum);
  // Independent figures (PIL 9.4 + NumPy on the same PNG): 248,250 non-zero pixels,
  // stored 7320..46655, mean 12385.564 units.
  EXPECT_EQ(valid_pixel_count(depth), 248250u);
  const geom::PointCloud cloud = depth_to_cloud(depth, ros_default_intrinsics());
  ASSERT_EQ(cloud.size(), 248250u);
  double zmin = 1e9, zmax = 0, zsum = 0;
  for (const Eigen::Vector3d& p : cloud.points) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
    zsum += p.z();
  }
  EXPECT_NEAR(zmin, 1464.0, 1e-3);
  EXPECT_NEAR(zmax, 9331.0, 1e-3);
  EXPECT_NEAR(zsum / cloud.size(), 12385.564209466263 * 0.2, 1e-3);
}

TEST(DepthImageIo, PngRoundTripsMillimetres) {
  const fs::path dir = temp_dir("png");
  DepthImage image{4, 2, {0.0f, 1.0f, 65535.0f, 812.0f, 1000.4f, 3.0f, 0.0f, 7.0f}};
  write_depth_png((dir / "d.png").string(), image);
  const DepthImage back = read_depth_image((dir / "d.png").string());
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.depth_mm, (std::vector<float>{0, 1, 65535, 812, 1000, 3, 0, 7}));
  DepthImageReadOptions tenth;
  tenth.mm_per_unit = 0.1;
  EXPECT_FLOAT_EQ(read_depth_image((dir / "d.png").string(), tenth).depth_mm[3], 81.2f);
  fs::remove_all(dir);
}

TEST(DepthImageIo, PngRoundTripsEverySixteenBitValueExactly) {
  const fs::path dir = temp_dir("png16");
  DepthImage image{256, 256, std::vector<float>(65536)};
  for (int i = 0; i < 65536; ++i) image.depth_mm[static_cast<std::size_t>(i)] = i;
  write_depth_png((dir / "all.png").string(), image);
  const geom::Grey16Image stored = geom::read_png_grey16((dir / "all.png").string());
  ASSERT_EQ(stored.pixels().size(), 65536u);
  for (int i = 0; i < 65536; ++i) ASSERT_EQ(stored.pixels()[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(read_depth_image((dir / "all.png").string()).depth_mm, image.depth_mm);
  fs::remove_all(dir);
}

// A little-endian, uncompressed, one-strip TIFF of `bits`-bit samples (format 1 unsigned,
// 3 float), written field by field as TIFF 6.0 lays it out.
std::string tiff_file(int width, int height, int bits, int format, const std::string& samples) {
  std::string out = "II";
  const auto u16 = [&](unsigned v) {
    out.push_back(static_cast<char>(v & 255));
    out.push_back(static_cast<char>(v >> 8));
  };
  const auto u32 = [&](unsigned v) {
    u16(v & 0xffff);
    u16(v >> 16);
  };
  u16(42);
  u32(8);  // the directory follows the header
  const unsigned entries = 10, data = 8 + 2 + entries * 12 + 4;
  u16(entries);
  const auto entry = [&](unsigned tag, unsigned type, unsigned value) {
    u16(tag);
    u16(type);
    u32(1);
    if (type == 3) {  // a SHORT value is left-justified in the 4-byte field
      u16(value);
      u16(0);
    } else {
      u32(value);
    }
  };
  entry(256, 4, width);                                  // ImageWidth
  entry(257, 4, height);                                 // ImageLength
  entry(258, 3, bits);                                   // BitsPerSample
  entry(259, 3, 1);                                      // Compression: none
  entry(262, 3, 1);                                      // PhotometricInterpretation: black is zero
  entry(273, 4, data);                                   // StripOffsets
  entry(277, 3, 1);                                      // SamplesPerPixel
  entry(278, 4, height);                                 // RowsPerStrip
  entry(279, 4, static_cast<unsigned>(samples.size()));  // StripByteCounts
  entry(339, 3, format);                                 // SampleFormat
  u32(0);                                                // no further directory
  return out + samples;
}

TEST(DepthImageIo, ReadsFloatTiffAndSixteenBitPgm) {
  const fs::path dir = temp_dir("formats");
  const std::vector<float> metres{0.0f, 1.5f, NAN, -2.0f, 0.25f, INFINITY};
  std::string samples(metres.size() * 4, '\0');
  std::memcpy(samples.data(), metres.data(), samples.size());  // x86: little-endian floats
  std::ofstream(dir / "m.tiff", std::ios::binary) << tiff_file(3, 2, 32, 3, samples);
  DepthImageReadOptions metre;
  metre.mm_per_unit = 1000;
  const DepthImage tiff = read_depth_image((dir / "m.tiff").string(), metre);
  EXPECT_EQ(tiff.width, 3);
  EXPECT_EQ(tiff.height, 2);
  EXPECT_EQ(tiff.depth_mm, (std::vector<float>{0, 1500, 0, 0, 250, 0}));
  std::ofstream(dir / "eight.tiff", std::ios::binary) << tiff_file(2, 1, 8, 1, "\x01\x02");
  try {
    read_depth_image((dir / "eight.tiff").string());
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(), "8-bit image: expected 16-bit or 32-bit float depth");
  }
  // Netpbm 16-bit samples are big-endian; a comment may sit in the header.
  std::ofstream(dir / "d.pgm", std::ios::binary) << "P5\n# depth\n2 1\n65535\n"
                                                 << std::string("\x01\x02\xff\xfe", 4);
  EXPECT_EQ(read_depth_image((dir / "d.pgm").string()).depth_mm, (std::vector<float>{258, 65534}));
  std::ofstream(dir / "t.pgm") << "P2 3 1 1000\n0 7 1000\n";
  EXPECT_EQ(read_depth_image((dir / "t.pgm").string()).depth_mm, (std::vector<float>{0, 7, 1000}));
  std::ofstream(dir / "short.pgm", std::ios::binary) << "P5 2 2 65535\n" << std::string(5, '\x01');
  EXPECT_THROW(read_depth_image((dir / "short.pgm").string()), InputError);
  fs::remove_all(dir);
}

TEST(DepthImageIo, RejectsEightBitAndColourImagesAndMissingFiles) {
  const fs::path dir = temp_dir("bad");
  {
    std::ofstream pgm(dir / "eight.pgm", std::ios::binary);
    pgm << "P5 2 2 255\n" << std::string("\x01\x02\x03\x04", 4);
    std::ofstream ppm(dir / "colour.ppm", std::ios::binary);
    ppm << "P6 1 1 65535\n" << std::string(6, '\x01');
  }
  auto message = [](const std::string& path) {
    try {
      read_depth_image(path);
    } catch (const InputError& e) {
      return e.reason();
    }
    return std::string("no error");
  };
  EXPECT_EQ(message((dir / "eight.pgm").string()),
            "8-bit image: expected 16-bit or 32-bit float depth");
  EXPECT_EQ(message((dir / "colour.ppm").string()), "3 channels: expected one");
  geom::write_png((dir / "colour.png").string(), geom::RgbImage(2, 2));
  EXPECT_EQ(message((dir / "colour.png").string()), "3 channels: expected one");
  std::ofstream(dir / "text.png") << "neither PNG nor TIFF nor PGM\n";
  EXPECT_EQ(message((dir / "text.png").string()), "cannot decode the image");
  EXPECT_EQ(message((dir / "none.png").string()), "file not found");
  DepthImageReadOptions bad;
  bad.mm_per_unit = 0;
  EXPECT_THROW(read_depth_image((dir / "eight.pgm").string(), bad), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tactile::sense
