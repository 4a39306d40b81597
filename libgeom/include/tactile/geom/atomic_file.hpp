#pragma once
// Outputs are never left half-written: write into `PATH.tmp-XXXXXX` beside the target,
// flush, then rename over the target. On any exception the temporary file is removed and
// the target is untouched.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace tactile::geom {

// Calls write(stream) on a binary stream and commits the file atomically.
// Throws Error(path, reason) when the file cannot be created, written or renamed; an
// exception thrown by `write` propagates after the temporary file has been removed.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

// For writers that need a file name (e.g. OpenCASCADE): write(tmp_path) must create the
// file at tmp_path; it is renamed to `path` when write returns normally.
void write_file_atomically_via_path(const std::string& path,
                                    const std::function<void(const std::string&)>& write);

// A command that writes several files commits them together: each is written to a
// temporary file beside its target (same extension, so writers that dispatch on it still
// work) and renamed into place by commit(). Destroyed without commit(), it removes them.
class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();

  // Calls write(tmp_path), which must create the file at tmp_path.
  void stage(const std::string& path, const std::function<void(const std::string&)>& write);
  // Renames every staged file into place.
  void commit();

 private:
  struct Staged {
    std::string tmp;
    std::string target;
  };
  std::vector<Staged> staged_;
};

}  // namespace tactile::geom
