#pragma once
// Private to libgeom: whole-file reading shared by the mesh readers.
#include <string>

namespace tactile::geom::detail {

// Returns the bytes of the file at `path`.
// Throws InputError(path, reason) when it does not exist, is a directory, cannot be opened
// or cannot be read.
std::string read_file_bytes(const std::string& path);

// Throws as read_file_bytes would, or InputError(path, "empty file"), without reading it.
void check_readable_file(const std::string& path);

// Lower-case extension of `path` including the dot (".stl"), or "" when there is none.
std::string lowercase_extension(const std::string& path);

}  // namespace tactile::geom::detail
