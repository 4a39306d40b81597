#pragma once
// TODO(merge): replace by geom::write_stl / geom::stl_to_bytes (tactile/geom/stl_io.hpp)
// once the STL writer is merged, then delete this file. It exists only so that
// `tactile make-surface` and the byte-for-byte tests of testdata/surfaces/ can write binary
// STL before that.
//
// Binary STL: 80-byte header (the text, truncated or zero-padded), uint32 triangle count,
// then per triangle: facet normal (unit, from the winding, zero when degenerate), three
// vertices, each as 3 little-endian float32, and a uint16 attribute word 0.
#include <string>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// The bytes of the binary STL of `mesh`. Coordinates are rounded to the nearest float.
// Throws InputError("STL", reason) when a triangle index is out of range or a coordinate is
// non-finite or outside the float range.
std::string binary_stl_bytes_for_now(const Mesh& mesh, const std::string& header);

// Writes binary_stl_bytes_for_now(mesh, header) to `path` through write_file_atomically.
// Throws as binary_stl_bytes_for_now, and Error(path, reason) when the file cannot be
// written.
void write_binary_stl_for_now(const std::string& path, const Mesh& mesh, const std::string& header);

}  // namespace tactile::geom
