#pragma once
// Pieces shared by the cloud readers and writers of libeval (not installed).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval::detail {

// One double property of a PLY vertex element, read in place: value i is values[i * stride]
// (stride 3 for one coordinate of a std::vector<Eigen::Vector3d>), or NaN where `valid` is
// given and valid[i] is 0 (CloudCompare shows NaN as "no value").
struct PlyColumn {
  std::string name;  // the property name as written ("x", "scalar_c2m")
  const double* values = nullptr;
  std::size_t stride = 1;
  const std::uint8_t* valid = nullptr;
  bool as_float = false;  // written as "float": only where every value is exactly a float

  double at(std::size_t i) const {
    return valid && !valid[i] ? std::numeric_limits<double>::quiet_NaN() : values[i * stride];
  }
};

// Coordinate `axis` of the first vector (stride 3), or nullptr for an empty vector.
const double* coordinates(const std::vector<Eigen::Vector3d>& v, int axis);

// The three coordinate columns of `v` under `names`, as float when every coordinate of
// `v` is exactly a float (a cloud read from a float file and left where it was), else as
// double: lossless either way, and the float file a quarter to a half smaller.
std::vector<PlyColumn> coordinate_columns(const std::vector<Eigen::Vector3d>& v,
                                          const char* const (&names)[3]);

// x, y, z, [nx, ny, nz,] then scalar_<name> for each scalar field (sorted by name).
std::vector<PlyColumn> cloud_columns(const geom::PointCloud& cloud);

// A PLY file of `count` vertices with these properties (float or double; no checks):
// write_ply_header, then write_ply_rows for all of them.
void write_ply_columns(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                       bool binary);
// The header alone, and rows 0 .. count-1 of the columns alone: a file written a block of
// rows at a time (tactile eval --chunk) is write_ply_columns' file byte for byte.
void write_ply_header(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                      bool binary);
void write_ply_rows(std::ostream& out, std::size_t count, const std::vector<PlyColumn>& columns,
                    bool binary);

// Whether every coordinate of `v` is exactly a float (writing it as float loses nothing).
bool exactly_floats(const std::vector<Eigen::Vector3d>& v);

// The coordinate columns of coordinate_columns with the float choice made by the caller.
std::vector<PlyColumn> coordinate_columns(const std::vector<Eigen::Vector3d>& v,
                                          const char* const (&names)[3], bool as_float);

// Throws InputError(path, "bad scale S: it must be finite and > 0") unless it is.
void check_scale(double scale, const std::string& path);

// Writes the PLY file of write_cloud_ply to `out` (no checks: see check_cloud_for_writing).
void write_ply_cloud(std::ostream& out, const geom::PointCloud& cloud, bool binary);

// What every writer requires: at least one point, normals empty or one per point, every
// scalar field one value per point and a name without whitespace, ',' or ';', finite
// coordinates. Throws InputError(path, reason).
void check_cloud_for_writing(const geom::PointCloud& cloud, const std::string& path);

}  // namespace tactile::eval::detail
