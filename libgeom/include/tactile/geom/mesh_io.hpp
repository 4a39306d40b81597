#pragma once
// Mesh files by extension: STL, PLY and OBJ (plus the other formats assimp reads) in;
// STL, PLY and OBJ out. Coordinates in mm. Formats, precision and error messages are
// documented in doc/formats.md.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// Reads the mesh at `path`, choosing the reader from the extension (case-insensitive):
//   .stl  read_stl (float precision, equal positions merged);
//   .ply  own reader: ascii and binary, float or double kept exactly, vertices as in the
//         file, polygons fan-triangulated, per-vertex normals nx/ny/nz kept;
//   other (.obj, .off, ...) assimp with aiProcess_Triangulate and
//         aiProcess_JoinIdenticalVertices only (nothing that moves vertices). Every mesh
//         of the scene is appended (node transforms are not applied: OBJ and OFF have
//         none); points and lines are dropped; equal positions are merged so that faces
//         with different normals or texture coordinates still share vertices. assimp
//         stores float, so these formats come back with float precision. Normals are
//         kept only when the file gives every merged vertex one unambiguous normal.
// Output: an indexed mesh, triangles in file order.
// Throws InputError(path, reason): missing or unreadable file, unknown extension, a file
// the reader rejects (assimp's message on one line), a non-finite coordinate, no
// triangles ("no triangles"), or vertices without faces ("has no faces (a point cloud?)").
Mesh read_mesh(const std::string& path);

// The bytes of a PLY file (any encoding) as a mesh, as read_mesh reads a ".ply": for a
// caller that has already looked at the bytes (e.g. a header, to decide mesh or cloud).
// `name` is the InputError's `where`.
Mesh parse_ply_mesh(std::string_view bytes, const std::string& name);

// Writes `mesh` through write_file_atomically, format by extension:
//   .stl  binary STL (write_stl, float);
//   .ply  binary little-endian PLY, double x y z (exact), nx ny nz when the mesh has one
//         normal per vertex, faces as "list uchar int vertex_indices";
//   .obj  "v x y z" with %.17g (exact), "vn" and "f a//a b//b c//c" when the mesh has
//         one normal per vertex, else "f a b c"; indices 1-based.
// Throws InputError(path, reason) for an unknown extension, an empty mesh, an index out
// of range or a non-finite coordinate; Error(path, reason) when the file cannot be
// written. On any failure no file is created and an existing one is left untouched.
void write_mesh(const std::string& path, const Mesh& mesh);

// Writes `mesh` as binary PLY like write_mesh, with one extra vertex property
// `double scalar_<name>` per entry of `vertex_scalars` (name order; CloudCompare opens
// them as scalar fields, libeval's read_cloud reads them back under <name>).
// Throws as write_mesh, and InputError(path, reason) when `path` does not end in .ply, a
// field has not one value per vertex, a value is not finite, or a name is empty or holds
// whitespace, ',' or ';'.
void write_mesh_ply(const std::string& path, const Mesh& mesh,
                    const std::map<std::string, std::vector<double>>& vertex_scalars);

}  // namespace tactile::geom
