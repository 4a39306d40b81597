#include "tactile/geom/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tactile_atomic_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t file_count() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file();
    return n;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(AtomicFile, ExceptionWhileWritingLeavesNoFile) {
  EXPECT_THROW(write_file_atomically(path("a.txt"),
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw std::runtime_error("boom");
                                     }),
               std::runtime_error);
  EXPECT_EQ(file_count(), 0u);
}

TEST_F(AtomicFile, ExistingTargetSurvivesAFailedWrite) {
  write_file_atomically(path("a.txt"), [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(write_file_atomically(path("a.txt"), [](std::ostream&) { throw Error("x", "y"); }),
               Error);
  std::ifstream in(path("a.txt"));
  std::string content;
  in >> content;
  EXPECT_EQ(content, "old");
  EXPECT_EQ(file_count(), 1u);
}

TEST_F(AtomicFile, UnwritableDirectoryIsAnError) {
  EXPECT_THROW(write_file_atomically("/nonexistent/dir/a.txt", [](std::ostream&) {}), Error);
}

TEST_F(AtomicFile, StagedOutputsAppearTogetherOrNotAtAll) {
  {
    StagedOutputs outputs;
    outputs.stage(path("one.stl"), [](const std::string& tmp) {
      EXPECT_EQ(fs::path(tmp).extension(), ".stl");  // writers may dispatch on it
      std::ofstream(tmp) << "1";
    });
    EXPECT_THROW(
        outputs.stage(path("two.igs"), [](const std::string&) { throw Error("two", "failed"); }),
        Error);
  }  // destroyed without commit
  EXPECT_EQ(file_count(), 0u);

  StagedOutputs outputs;
  outputs.stage(path("one.stl"), [](const std::string& tmp) { std::ofstream(tmp) << "1"; });
  outputs.stage(path("two.igs"), [](const std::string& tmp) { std::ofstream(tmp) << "2"; });
  outputs.commit();
  EXPECT_TRUE(fs::exists(path("one.stl")));
  EXPECT_TRUE(fs::exists(path("two.igs")));
  EXPECT_EQ(file_count(), 2u);
}

}  // namespace
}  // namespace tactile::geom
