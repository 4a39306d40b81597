#include "tactile/eval/heatmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;

TEST(Heatmap, PositiveRegionIsRedNegativeBlueAndNothingElseIsWritten) {
  const fs::path dir = fs::temp_directory_path() / "tactile_heatmap_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> values;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 50; ++j) {
      points.emplace_back(i, j, 0);
      values.push_back(i < 50 ? -0.5 : 0.5);  // left half below, right half above
    }
  }
  const std::string path = (dir / "map.png").string();
  HeatmapOptions options;
  options.width_px = 400;
  write_heatmap_png(path, points, values, {}, options);
  const geom::RgbImage image = geom::read_png_rgb(path);
  // 400 px plot, 50 px margins, 110 px colour bar; 100 x 50 mm -> 400 x 200 px.
  EXPECT_EQ(image.width(), 400 + 2 * 50 + 110);
  EXPECT_EQ(image.height(), 200 + 2 * 50);
  // Plot area starts at the 50 px margin; sample a quarter and three quarters across.
  const geom::Rgb8 left = image.at(50 + 100, 50 + 100);
  const geom::Rgb8 right = image.at(50 + 300, 50 + 100);
  EXPECT_GT(left.b, 200);  // blue channel high
  EXPECT_LT(left.r, 60);
  EXPECT_GT(right.r, 200);  // red channel high
  EXPECT_LT(right.b, 60);
  EXPECT_EQ(image.at(5, 5), (geom::Rgb8{255, 255, 255}));  // the margin stays white
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  fs::remove_all(dir);
}

TEST(Heatmap, NoValidPointIsAnInputError) {
  EXPECT_THROW(write_heatmap_png("/tmp/never.png", {{0, 0, 0}}, {1.0}, {0}), InputError);
  EXPECT_FALSE(fs::exists("/tmp/never.png"));
}

}  // namespace
}  // namespace tactile::eval
