#include "file_bytes.hpp"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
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
  check_is_file(path);
  std::ifstream in = open_for_reading(path);
  if (in.peek() == std::ifstream::traits_type::eof()) throw InputError(path, "empty file");
}

void check_is_file(const std::string& path) { status_of_file(path); }

}  // namespace tactile::geom::detail
