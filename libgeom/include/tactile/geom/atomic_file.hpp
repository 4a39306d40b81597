#pragma once
// Outputs are never left half-written: write into `PATH.tmp-XXXXXX` beside the target,
// flush, then rename over the target. On any exception the temporary file is removed and
// the target is untouched.
#include <functional>
#include <ostream>
#include <string>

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

}  // namespace tactile::geom
