#pragma once
// Helpers shared by libeval's tests that read and write files or check error messages.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::eval::testing {

// The reason of the InputError that f throws; "(no InputError)" when it throws none.
inline std::string reason_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.reason();
  }
  return "(no InputError)";
}

// A fresh directory per test (named after the test and the process), removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("tactile_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
  std::filesystem::path dir_;
};

}  // namespace tactile::eval::testing
