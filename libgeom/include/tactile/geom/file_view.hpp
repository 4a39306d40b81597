#pragma once
// The bytes of an input file, read-only, for the parsers (PLY, STL, PCD, XYZ).
//
// Why not a std::string: reading a file into one zero-fills and then copies every byte into
// freshly faulted memory. For a 1M-point PLY (12 MB) that was a third of the read, and the
// mesh reader of `tactile eval` paid it twice. A regular file is mapped instead
// (mmap, pre-faulted), so the parser reads the page cache directly.
//
//   tactile::geom::FileView file("scan.ply");   // throws InputError("scan.ply", reason)
//   const std::string_view bytes = file.bytes();
//
// Pipes and other special files are read into memory the ordinary way. Truncating a file
// while it is mapped makes the reader fault (SIGBUS), as with any mapped file.
#include <cstddef>
#include <string>
#include <string_view>

namespace tactile::geom {

class FileView {
 public:
  // Throws InputError(path, reason) when the file does not exist, is a directory, or cannot
  // be opened or read.
  explicit FileView(const std::string& path);
  ~FileView();
  FileView(FileView&& other) noexcept;
  FileView& operator=(FileView&& other) noexcept;
  FileView(const FileView&) = delete;
  FileView& operator=(const FileView&) = delete;

  std::string_view bytes() const {
    return mapping_ != nullptr ? std::string_view(static_cast<const char*>(mapping_), mapped_)
                               : std::string_view(owned_);
  }

 private:
  void release() noexcept;

  void* mapping_ = nullptr;  // the mapped file (mapped_ bytes), or nullptr
  std::size_t mapped_ = 0;
  std::string owned_;  // the bytes when they were read rather than mapped
};

}  // namespace tactile::geom
