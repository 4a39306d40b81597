#pragma once
// Private to libgeom: reading OFF meshes (own code). read_mesh dispatches here for ".off";
// see doc/formats.md, section "Meshes".
//
// Why not assimp for OFF: Debian's assimp 5.2 reads an OFF face's vertex indices without
// checking them against the vertex count and crashes (SEGV) on one that is out of range,
// and a vertex line holding more numbers than it expects shifts every later line into
// out-of-range faces that abort its post-processing (both found by fuzz_mesh_assimp).
#include <string>
#include <string_view>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom::detail {

// Parses OFF text (Geomview's format; also its COFF, NOFF, CNOFF, STOFF, STCOFF headers):
// the keyword line, then "vertex_count face_count edge_count" (on the keyword's line or
// the next), one vertex per line (x y z; what follows on the line, colours or normals, is
// ignored), one face per line (n, then n vertex indices counted from 0; trailing colour
// values ignored). '#' starts a comment. Polygons are fan-triangulated (exact for convex
// polygons); vertices are kept as in the file. Throws InputError(where, "line N: ...") for
// a missing keyword or count, a vertex of fewer than three finite numbers, a face of fewer
// than three vertices or an index out of range, fewer lines than the counts say, and a file
// without faces.
Mesh parse_off(std::string_view bytes, const std::string& where);

}  // namespace tactile::geom::detail
