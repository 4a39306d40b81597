// MODEL/preprocess.json through the library (read_preprocess_file / write_preprocess_file).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tactile/classify/preprocess.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::classify {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(TACTILE_BINARY_DIR) / "classify_test_tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ClassifyPreprocessFile, WrittenOptionsReadBack) {
  const fs::path dir = fresh_dir("preprocess_round_trip");
  PreprocessOptions p;
  p.filter.motion_only = false;
  p.filter.min_joint_speed = 0.25;
  p.filter.baro_range = true;
  p.filter.baro_channel = "pressure";
  p.filter.baro_max = 300.0;
  p.filter.baro_min = 5.0;
  p.decimation = 3;
  p.window.center = true;
  write_preprocess_file(dir.string(), p);
  const PreprocessOptions q = read_preprocess_file(dir.string());
  EXPECT_EQ(q.filter.motion_only, false);
  EXPECT_EQ(q.filter.min_joint_speed, 0.25);
  EXPECT_EQ(q.filter.baro_channel, "pressure");
  EXPECT_EQ(q.filter.baro_max, 300.0);
  EXPECT_EQ(q.filter.baro_min, 5.0);
  EXPECT_EQ(q.decimation, 3);
  EXPECT_TRUE(q.window.center);
}

TEST(ClassifyPreprocessFile, InfiniteBaroMinIsStoredAsNullAndReadBackInfinite) {
  const fs::path dir = fresh_dir("preprocess_null_min");
  write_preprocess_file(dir.string(), PreprocessOptions{});
  const PreprocessOptions q = read_preprocess_file(dir.string());
  EXPECT_TRUE(std::isinf(q.filter.baro_min) && q.filter.baro_min < 0);
}

TEST(ClassifyPreprocessFile, MissingFileGivesTheDefaults) {
  const fs::path dir = fresh_dir("preprocess_missing");
  const PreprocessOptions q = read_preprocess_file(dir.string());
  const PreprocessOptions d;
  EXPECT_EQ(q.filter.motion_only, d.filter.motion_only);
  EXPECT_EQ(q.decimation, 1);
  EXPECT_FALSE(q.window.center);
}

TEST(ClassifyPreprocessFile, MalformedFileOrDecimationIsAnInputError) {
  const fs::path dir = fresh_dir("preprocess_malformed");
  std::ofstream(dir / "preprocess.json") << "{\"motion_only\": true}";
  EXPECT_THROW(read_preprocess_file(dir.string()), InputError);
  PreprocessOptions p;
  p.decimation = 0;
  write_preprocess_file(dir.string(), p);
  EXPECT_THROW(read_preprocess_file(dir.string()), InputError);
}

}  // namespace
}  // namespace tactile::classify
