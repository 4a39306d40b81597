#pragma once
// Pieces shared by the cloud readers and writers of libeval (not installed).
#include <ostream>
#include <string>

#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval::detail {

// The whole file as bytes. Throws InputError(path, "file not found" | "is a directory" |
// "cannot read the file").
std::string read_file_bytes(const std::string& path);

// Lower-case extension with its dot (".ply"), or "" when there is none.
std::string lower_case_extension(const std::string& path);

// Writes the PLY file of write_cloud_ply to `out` (no checks: see check_cloud_for_writing).
void write_ply_cloud(std::ostream& out, const geom::PointCloud& cloud, bool binary);

// What every writer requires: at least one point, normals empty or one per point, every
// scalar field one value per point and a name without whitespace, ',' or ';', finite
// coordinates. Throws InputError(path, reason).
void check_cloud_for_writing(const geom::PointCloud& cloud, const std::string& path);

}  // namespace tactile::eval::detail
