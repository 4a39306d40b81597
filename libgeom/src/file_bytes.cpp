#include "file_bytes.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "tactile/geom/error.hpp"

namespace tactile::geom::detail {

namespace {

namespace fs = std::filesystem;

// Status of an existing, non-directory path, or InputError.
fs::file_status status_of_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(path, "file not found");
  if (ec) throw InputError(path, "cannot access file: " + ec.message());
  // An ifstream opens a directory without complaint and then reads nothing.
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a file");
  return status;
}

std::ifstream open_for_reading(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open file: ") + std::strerror(errno));
  return in;
}

}  // namespace

void check_readable_file(const std::string& path) {
  status_of_file(path);
  std::ifstream in = open_for_reading(path);
  if (in.peek() == std::ifstream::traits_type::eof()) throw InputError(path, "empty file");
}

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = status_of_file(path);
  std::ifstream in = open_for_reading(path);
  std::string bytes;
  if (fs::is_regular_file(status)) {
    // One read of the known size: several times faster than an istreambuf_iterator.
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw InputError(path, "cannot determine file size: " + ec.message());
    bytes.resize(static_cast<std::size_t>(size));
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (in.bad()) throw InputError(path, "read error");
  return bytes;
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace tactile::geom::detail
