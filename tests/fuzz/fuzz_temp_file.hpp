#pragma once
// For fuzz targets whose parser reads a file by name (assimp, rosbag, the YAML/JSON
// readers): the input bytes in a temporary file of a given extension, one per process,
// removed when the object goes.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace tactile::fuzz {

class TempFile {
 public:
  TempFile(const std::uint8_t* data, std::size_t size, const std::string& extension)
      : path_((std::filesystem::temp_directory_path() /
               ("tactile-fuzz-" + std::to_string(::getpid()) + extension))
                  .string()) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace tactile::fuzz
