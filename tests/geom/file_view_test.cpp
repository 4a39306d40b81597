#include "tactile/geom/file_view.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("tactile_file_view_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string error_of(const std::string& path) {
  try {
    FileView view(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FileView, GivesTheBytesOfARegularFile) {
  std::string bytes = "ply\nformat binary_little_endian 1.0\n";
  bytes.push_back('\0');  // binary content, embedded NUL
  bytes += std::string(100000, '\x7f');
  const fs::path path = scratch("regular.bin");
  write(path, bytes);
  const FileView view(path.string());
  EXPECT_EQ(view.bytes(), bytes);
}

TEST(FileView, EmptyFileGivesNoBytes) {
  const fs::path path = scratch("empty.ply");
  write(path, "");
  EXPECT_TRUE(FileView(path.string()).bytes().empty());
}

TEST(FileView, MovedViewKeepsTheBytesAndTheSourceIsEmpty) {
  const fs::path path = scratch("moved.txt");
  write(path, "0 0 0\n1 2 3\n");
  FileView first(path.string());
  FileView second(std::move(first));
  EXPECT_EQ(second.bytes(), "0 0 0\n1 2 3\n");
  EXPECT_TRUE(first.bytes().empty());  // NOLINT(bugprone-use-after-move): the documented state
  FileView third(path.string());
  third = std::move(second);
  EXPECT_EQ(third.bytes(), "0 0 0\n1 2 3\n");
}

// A named pipe has no size to map: it is read to its end.
TEST(FileView, ReadsAPipeToItsEnd) {
  const fs::path path = scratch("pipe.xyz");
  fs::remove(path);
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  const std::string bytes(300000, 'p');  // more than a pipe buffer
  std::thread writer([&] { write(path, bytes); });
  const FileView view(path.string());
  writer.join();
  EXPECT_EQ(view.bytes(), bytes);
}

TEST(FileView, MissingFileAndDirectoryAreInputErrorsNamingThePath) {
  const fs::path missing = scratch("missing.ply");
  fs::remove(missing);
  EXPECT_NE(error_of(missing.string()).find("missing.ply"), std::string::npos);
  EXPECT_NE(error_of(missing.string()).find("file not found"), std::string::npos);
  const fs::path dir = scratch("a_directory.ply");
  fs::create_directories(dir);
  EXPECT_NE(error_of(dir.string()).find("is a directory"), std::string::npos);
}

}  // namespace
}  // namespace tactile::geom
