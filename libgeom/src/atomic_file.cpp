#include "tactile/geom/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Creates a unique, empty temporary file next to `path` and returns its name.
std::string make_temporary_beside(const std::string& path) {
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = ::mkstemp(buffer.data());
  if (fd < 0) {
    throw Error(path, std::string("cannot create output file: ") + std::strerror(errno));
  }
  ::close(fd);
  return std::string(buffer.data());
}

void commit(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(path, "cannot move output into place: " + reason);
  }
}

}  // namespace

void write_file_atomically_via_path(const std::string& path,
                                    const std::function<void(const std::string&)>& write) {
  const std::string tmp = make_temporary_beside(path);
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  commit(tmp, path);
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  write_file_atomically_via_path(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, "cannot open output file for writing");
    write(out);
    out.flush();
    if (!out) throw Error(path, "write failed (disk full?)");
  });
}

}  // namespace tactile::geom
