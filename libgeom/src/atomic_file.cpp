#include "tactile/geom/atomic_file.hpp"

#include <sys/stat.h>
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

// Creates a unique, empty temporary file next to `path` and returns its name:
// `dir/name.tmp-XXXXXX.ext`, keeping the extension of `path`.
std::string make_temporary_beside(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_extension =
      dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string stem = has_extension ? path.substr(0, dot) : path;
  const std::string extension = has_extension ? path.substr(dot) : "";
  std::string pattern = stem + ".tmp-XXXXXX" + extension;
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = ::mkstemps(buffer.data(), static_cast<int>(extension.size()));
  if (fd < 0) {
    // A path the user gave that cannot be created is bad input (exit 2), not a crash.
    throw InputError(path, std::string("cannot create output file: ") + std::strerror(errno));
  }
  // mkstemp creates 0600; outputs get the usual 0666 & ~umask like any other new file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  return std::string(buffer.data());
}

void move_into_place(const std::string& tmp, const std::string& path) {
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
  move_into_place(tmp, path);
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

StagedOutputs::~StagedOutputs() {
  for (const Staged& s : staged_) std::remove(s.tmp.c_str());
}

void StagedOutputs::stage(const std::string& path,
                          const std::function<void(const std::string&)>& write) {
  const std::string tmp = make_temporary_beside(path);
  staged_.push_back({tmp, path});  // from here on the destructor cleans it up
  write(tmp);
}

void StagedOutputs::commit() {
  for (const Staged& s : staged_) move_into_place(s.tmp, s.target);
  staged_.clear();
}

}  // namespace tactile::geom
