#include "tactile/geom/file_extension.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace tactile::geom {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace tactile::geom
