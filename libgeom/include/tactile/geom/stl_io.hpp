#pragma once
// STL reading and writing (own code, no library). STL stores each triangle as three
// single-precision (float) vertices; coordinates are millimetres by project convention.
// The full format description, the binary/ASCII detection rule and every error message
// are in doc/formats.md, section "STL".
//
// Precision: write_stl rounds each coordinate to the nearest float. A mesh whose
// coordinates are all float-representable therefore survives write_stl -> read_stl bit for
// bit, in both binary and ASCII (ASCII prints %.9g, enough digits to recover a float).
#include <cstddef>
#include <string>
#include <string_view>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

enum class StlFormat { Binary, Ascii };

// Reads an STL file, binary or ASCII (detected from the content, not the extension).
// Output: an indexed mesh. Vertices with equal coordinates (after rounding to float; -0 and
// +0 count as equal) are merged into one, keeping the first occurrence, so shared edges are
// shared indices and edge_report works. Triangle order and winding are those of the file;
// the normals stored in the file are ignored (Mesh::normals stays empty). Degenerate
// triangles are kept (see count_degenerate_triangles).
// Throws InputError(path, reason) when the file is missing or unreadable, empty, a
// truncated or over-long binary STL, an ASCII STL with a syntax error (reason starts with
// "line N:"), has a non-finite coordinate, or has no triangles.
Mesh read_stl(const std::string& path);

// As read_stl, on the bytes of a file already in memory; name_for_errors is the `where` of
// the InputError thrown.
Mesh parse_stl(std::string_view bytes, const std::string& name_for_errors);

// Writes `mesh` as an STL file through write_file_atomically (no partial file on failure).
// Each facet normal is computed from the triangle's winding (unit vector, zero for a
// degenerate triangle) and stored as float. Binary: `header` truncated or zero-padded to
// 80 bytes, attribute word 0. ASCII: `header` is the solid name (line breaks become
// spaces), numbers printed as %.9g in the C locale.
// Throws InputError(path, reason) when the mesh is empty, a triangle index is out of range,
// or a coordinate is non-finite or outside the float range; Error(path, reason) when the
// file cannot be written.
void write_stl(const std::string& path, const Mesh& mesh, StlFormat format = StlFormat::Binary,
               const std::string& header = "tactile");

// The bytes write_stl would write (for tests and benchmarks). Throws InputError("STL", ...)
// under the same conditions as write_stl.
std::string stl_to_bytes(const Mesh& mesh, StlFormat format = StlFormat::Binary,
                         const std::string& header = "tactile");

// Number of degenerate triangles: two equal indices, or three vertices whose edge cross
// product is exactly the zero vector (collinear or coincident points). STL allows them;
// read_stl keeps them, callers that need a clean surface can count and report them.
std::size_t count_degenerate_triangles(const Mesh& mesh);

}  // namespace tactile::geom
