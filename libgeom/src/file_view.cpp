#include "tactile/geom/file_view.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "file_bytes.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Closes the descriptor on every way out of the constructor.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string system_reason(const char* what) { return std::string(what) + std::strerror(errno); }

// The rest of the file from fd, for pipes and other files without a size.
std::string read_all(int fd, const std::string& path) {
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) return bytes;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, system_reason("read error: "));
    }
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
}

}  // namespace

FileView::FileView(const std::string& path) {
  detail::check_is_file(path);
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(path, system_reason("cannot open file: "));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) throw InputError(path, system_reason("cannot stat file: "));
  if (S_ISREG(status.st_mode) && status.st_size > 0) {
    const auto size = static_cast<std::size_t>(status.st_size);
    // Pre-faulted: one system call maps every page instead of one fault per 4 KiB later.
    void* mapping = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
    if (mapping != MAP_FAILED) {
      mapping_ = mapping;
      mapped_ = size;
      return;
    }
  }
  // Not mappable (a pipe, /dev/stdin, an empty or special file): read it.
  owned_ = read_all(file.fd, path);
}

FileView::~FileView() { release(); }

FileView::FileView(FileView&& other) noexcept { *this = std::move(other); }

FileView& FileView::operator=(FileView&& other) noexcept {
  if (this == &other) return *this;
  release();
  mapping_ = std::exchange(other.mapping_, nullptr);
  mapped_ = std::exchange(other.mapped_, 0);
  owned_ = std::move(other.owned_);
  other.owned_.clear();
  return *this;
}

void FileView::release() noexcept {
  if (mapping_ != nullptr) ::munmap(mapping_, mapped_);
  mapping_ = nullptr;
  mapped_ = 0;
  owned_.clear();
}

}  // namespace tactile::geom
