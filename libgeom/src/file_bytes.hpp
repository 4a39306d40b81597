#pragma once
// Private to libgeom: file checks shared by the readers (the bytes: tactile/geom/file_view.hpp).
#include <string>

namespace tactile::geom::detail {

// Throws InputError(path, reason) when `path` does not exist, cannot be examined or is a
// directory (which an ifstream would open without complaint and then read nothing from).
void check_is_file(const std::string& path);

// Throws as check_is_file, or InputError(path, reason) when the file cannot be opened or is
// empty, without reading it.
void check_readable_file(const std::string& path);

// The extension rule: tactile/geom/file_extension.hpp.

}  // namespace tactile::geom::detail
