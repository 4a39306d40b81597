#pragma once
// Point-cloud files in and out: PLY, PCD and XYZ/ASC text, chosen by extension.
// Coordinates are returned in the file's units times CloudReadOptions::scale (the toolkit
// works in mm: pass scale = 1000 for data in metres). Formats, the supported PLY subset,
// the `scalar_` naming rule and every error message are documented in doc/cloud_formats.md.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "tactile/geom/mesh.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct CloudReadOptions {
  double scale = 1.0;  // multiplies coordinates (e.g. 1000 for metres -> mm); finite, > 0
  // A point with a NaN or infinite coordinate or normal component is an error by default
  // (a metric over it would be meaningless). With drop_non_finite such points are removed
  // (e.g. the invalid pixels of an organized Kinect cloud) and counted in CloudReadReport.
  bool drop_non_finite = false;
};

// What read_cloud did besides returning the points.
struct CloudReadReport {
  std::size_t dropped_non_finite = 0;  // points removed by drop_non_finite
};

// Reads the cloud at `path`, the reader chosen from the extension (case-insensitive):
//   .ply                  own reader: ascii, binary_little_endian, binary_big_endian;
//                         element "vertex" with x, y, z of any numeric type, optional
//                         nx ny nz (or normal_x normal_y normal_z); every other scalar
//                         vertex property becomes a scalar field named like the property
//                         without a leading "scalar_" (CloudCompare's export convention);
//                         list properties, faces and other elements are skipped;
//   .pcd                  own strict validation, then PCL's decoder (ascii, binary,
//                         binary_compressed; any field types); x y z
//                         required, normal_x normal_y normal_z optional, rgb/rgba unpacked
//                         into scalars red, green, blue (alpha), other fields -> scalars
//                         (a field with COUNT n > 1 -> name_0 .. name_{n-1});
//   .xyz .asc .txt .pts   text, whitespace/comma/semicolon separated, optional header line
//                         (column names, may start with "//" or "#"); columns 1-3 are
//                         x y z, columns 4-6 are normals when named nx ny nz, any other
//                         column is a scalar named by the header or "col<k>" (1-based).
// Full rules and messages: doc/cloud_formats.md.
// The file is mapped, not copied (geom::FileView).
// Output: points (mm after scaling; normals and scalar fields are not scaled). Scalar
// fields may hold NaN (CloudCompare's "invalid value"); coordinates and normals never do.
// `report`, when given, receives what drop_non_finite removed.
// Throws InputError(path, reason) with a one-line reason: "file not found", "unknown
// cloud extension '.foo'", "no points", "bad header: ...", "expected N vertices, file ends
// after K", "point K has a non-finite coordinate" (K 0-based, in file order), "line L has
// M fields, expected N", "no x, y, z fields", "bad scale ...", "is a directory, not a
// file", "cannot open file: <system reason>".
geom::PointCloud read_cloud(const std::string& path, const CloudReadOptions& options = {},
                            CloudReadReport* report = nullptr);

// Parses the bytes of a PLY file (any of the three encodings) into a cloud, coordinates
// as stored (no scale, no finiteness check: read_cloud adds those). `name` is used as the
// InputError's `where`. This is the entry point of the PLY fuzz target.
// Throws InputError(name, reason) for anything malformed, truncated or unsupported.
geom::PointCloud parse_ply_cloud(std::string_view bytes, const std::string& name);

// Parses the bytes of a PCD file: strict validation of the header and of the body's size
// (PCL itself would silently read a malformed ASCII line as zeros), then PCL's decoder.
// Coordinates as stored. Throws InputError(name, reason). Entry point of the PCD fuzzer.
geom::PointCloud parse_pcd_cloud(std::string_view bytes, const std::string& name);

// Parses the text of an XYZ/ASC file (see read_cloud), coordinates as stored.
// Throws InputError(name, reason).
geom::PointCloud parse_xyz_cloud(std::string_view text, const std::string& name);

// Reference or compared data of `tactile eval`: a mesh (then `cloud` holds its vertices,
// with its vertex normals if it has them) or a cloud (then `mesh` is empty).
//   eval::Geometry truth(geom::read_mesh("truth.stl"));     // a mesh
//   eval::Geometry scan(eval::read_cloud("kinect.pcd"));    // a cloud
//   eval::Geometry any = eval::read_geometry("file.ply");   // either, by extension
struct Geometry {
  std::optional<geom::Mesh> mesh;
  geom::PointCloud cloud;
  std::size_t dropped_non_finite = 0;  // clouds read with drop_non_finite only

  Geometry() = default;
  // A mesh: `cloud` gets its vertices (and its vertex normals when there is one per vertex).
  explicit Geometry(geom::Mesh mesh);
  // A cloud (no mesh).
  explicit Geometry(geom::PointCloud cloud);
};

// Reads a mesh or a cloud by extension: .stl .obj .off, and .ply with a non-empty face
// element, are meshes; .pcd .xyz .asc .txt .pts, and .ply without faces, are clouds.
// Meshes are read by geom::read_mesh (tactile/geom/mesh_io.hpp, doc/formats.md).
// options.scale applies to mesh vertices too (drop_non_finite does not: a mesh with a
// non-finite vertex is rejected). Throws what read_cloud or geom::read_mesh throws, and
// InputError(path, "vertex K overflows when scaled by S").
Geometry read_geometry(const std::string& path, const CloudReadOptions& options = {});

// Writes `cloud` as PLY through write_file_atomically: binary_little_endian (or ascii
// with %.17g when binary is false), "property double x/y/z" (exact), nx ny nz when the
// cloud has normals, and every scalar field as "property double scalar_<name>" so that
// CloudCompare 2.11 opens it as a scalar field called <name>.
// Throws InputError(path, reason) when normals or a scalar field do not have one entry
// per point, a scalar name is empty or contains whitespace, or a coordinate is not
// finite; Error(path, reason) when the file cannot be written. No partial file remains.
void write_cloud_ply(const std::string& path, const geom::PointCloud& cloud, bool binary = true);

// Writes `cloud` as text, one point per line, values separated by one space, %.17g
// (exact round trip), after a header line "x y z [nx ny nz] [scalar names...]".
// Throws as write_cloud_ply.
void write_cloud_xyz(const std::string& path, const geom::PointCloud& cloud);

}  // namespace tactile::eval
