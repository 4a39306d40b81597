#pragma once
// Private to libgeom: PLY reading and writing (own code). read_mesh/write_mesh dispatch
// here for ".ply"; see doc/formats.md, section "PLY".
//
// Why not assimp for PLY: Debian's assimp 5.2 is built with single-precision ai_real, so
// a double PLY would lose its precision; it also loops forever on a truncated header,
// crashes on truncated binary data and silently rewires out-of-range face indices.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom::detail {

// Parses PLY bytes (ascii, binary_little_endian or binary_big_endian, any scalar types).
// Uses element "vertex" (x, y, z required; nx, ny, nz kept as per-vertex normals when all
// three exist) and element "face" (list "vertex_indices" or "vertex_index"); other
// elements and properties are skipped. Polygons are fan-triangulated (exact for convex
// polygons). Vertices are kept as in the file (no merging): PLY is already indexed.
// Throws InputError(where, reason) for any malformed, truncated or inconsistent file, a
// non-finite coordinate or normal, an out-of-range index, or a file without faces.
Mesh parse_ply(std::string_view bytes, const std::string& where);

// Binary little-endian PLY: double x, y, z (and nx, ny, nz when the mesh has one normal per
// vertex), then one double `scalar_<name>` per entry of `vertex_scalars` (name order),
// faces as "list uchar int vertex_indices". The mesh and the scalars (one value per
// vertex, names without whitespace) must be valid (checked by the caller).
std::string ply_to_bytes(const Mesh& mesh,
                         const std::map<std::string, std::vector<double>>& vertex_scalars = {});

}  // namespace tactile::geom::detail
