#pragma once
// The one rule by which the readers and writers tell formats apart: a file's extension,
// lower-cased, with its dot (".stl", ".ply"), or "" when its name has none.
#include <string>

namespace tactile::geom {

std::string lowercase_extension(const std::string& path);

}  // namespace tactile::geom
