#include "tactile/eval/heatmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "tactile/geom/error.hpp"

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
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  // Plot area starts at the 50 px margin; sample a quarter and three quarters across.
  const cv::Vec3b left = image.at<cv::Vec3b>(50 + 100, 50 + 100);
  const cv::Vec3b right = image.at<cv::Vec3b>(50 + 100, 50 + 300);
  EXPECT_GT(left[0], 200);  // blue channel high
  EXPECT_LT(left[2], 60);
  EXPECT_GT(right[2], 200);  // red channel high
  EXPECT_LT(right[0], 60);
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
