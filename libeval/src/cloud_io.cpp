// read_cloud / read_geometry: the choice of reader by extension and what every reader
// shares (file access, the scale to mm, the non-finite policy, the empty check).
#include "tactile/eval/cloud_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cloud_io_common.hpp"
#include "ply_header.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_extension.hpp"
#include "tactile/geom/file_view.hpp"
#include "tactile/geom/mesh_io.hpp"

namespace tactile::eval {
namespace detail {

void check_cloud_for_writing(const geom::PointCloud& cloud, const std::string& path) {
  if (cloud.empty()) throw InputError(path, "no points to write");
  if (cloud.has_normals() && cloud.normals.size() != cloud.size()) {
    throw InputError(path, std::to_string(cloud.normals.size()) + " normals for " +
                               std::to_string(cloud.size()) + " points");
  }
  for (const auto& [field, values] : cloud.scalars) {
    if (field.empty() || std::any_of(field.begin(), field.end(), [](unsigned char c) {
          return std::isspace(c) || c == ',' || c == ';' || !std::isprint(c);
        })) {
      throw InputError(path, "scalar field name '" + printable_excerpt(field) +
                                 "' is empty or contains whitespace, ',' or ';'");
    }
    if (values.size() != cloud.size()) {
      throw InputError(path, "scalar field '" + field + "' has " + std::to_string(values.size()) +
                                 " values for " + std::to_string(cloud.size()) + " points");
    }
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) {
      throw InputError(path, "point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

void check_scale(double scale, const std::string& path) {
  if (!(std::isfinite(scale) && scale > 0.0)) {
    std::ostringstream reason;
    reason << "bad scale " << scale << ": it must be finite and > 0";
    throw InputError(path, reason.str());
  }
}

}  // namespace detail

namespace {

using detail::check_scale;

bool is_text_cloud_extension(const std::string& ext) {
  return ext == ".xyz" || ext == ".asc" || ext == ".txt" || ext == ".pts";
}

// Applies the non-finite policy and the scale in place, keeping the order of the points.
void finish_cloud(geom::PointCloud* cloud, const std::string& path, const CloudReadOptions& options,
                  CloudReadReport* report) {
  const std::size_t n = cloud->size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite_point = cloud->points[i].allFinite();
    const bool finite_normal = !cloud->has_normals() || cloud->normals[i].allFinite();
    if (!finite_point || !finite_normal) {
      if (options.drop_non_finite) continue;
      throw InputError(path, "point " + std::to_string(i) + " has a non-finite " +
                                 (finite_point ? "normal" : "coordinate"));
    }
    const Eigen::Vector3d scaled = cloud->points[i] * options.scale;
    if (!scaled.allFinite()) {
      std::ostringstream reason;
      reason << "point " << i << " overflows when scaled by " << options.scale;
      throw InputError(path, reason.str());
    }
    cloud->points[kept] = scaled;
    if (cloud->has_normals()) cloud->normals[kept] = cloud->normals[i];
    for (auto& [field, values] : cloud->scalars) values[kept] = values[i];
    ++kept;
  }
  cloud->points.resize(kept);
  if (cloud->has_normals()) cloud->normals.resize(kept);
  for (auto& [field, values] : cloud->scalars) values.resize(kept);
  if (report != nullptr) report->dropped_non_finite = n - kept;
  if (kept == 0) {
    throw InputError(path, n == 0 ? "no points"
                                  : "no points (all " + std::to_string(n) +
                                        " points have a non-finite coordinate or normal)");
  }
}

bool ply_has_faces(std::string_view bytes, const std::string& path) {
  // Keep the header alive while `face` points into it (find returns a pointer into the
  // header's elements: calling it on the temporary was a heap-use-after-free).
  const detail::PlyHeader header = detail::parse_ply_header(bytes, path);
  const detail::PlyElement* face = header.find("face");
  return face != nullptr && face->count > 0;
}

Geometry mesh_geometry(geom::Mesh mesh, const std::string& path, double scale) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    mesh.vertices[i] *= scale;
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream reason;
      reason << "vertex " << i << " overflows when scaled by " << scale;
      throw InputError(path, reason.str());
    }
  }
  return Geometry(std::move(mesh));
}

}  // namespace

Geometry::Geometry(geom::Mesh m) {
  cloud.points = m.vertices;
  if (m.normals.size() == m.vertices.size()) cloud.normals = m.normals;
  mesh = std::move(m);
}

Geometry::Geometry(geom::PointCloud c) : cloud(std::move(c)) {}

geom::PointCloud read_cloud(const std::string& path, const CloudReadOptions& options,
                            CloudReadReport* report) {
  check_scale(options.scale, path);
  const std::string ext = geom::lowercase_extension(path);
  geom::PointCloud cloud;
  if (ext == ".ply") {
    cloud = parse_ply_cloud(geom::FileView(path).bytes(), path);
  } else if (ext == ".pcd") {
    cloud = parse_pcd_cloud(geom::FileView(path).bytes(), path);
  } else if (is_text_cloud_extension(ext)) {
    cloud = parse_xyz_cloud(geom::FileView(path).bytes(), path);
  } else {
    if (!std::filesystem::exists(path)) throw InputError(path, "file not found");
    throw InputError(path, "unknown cloud extension '" + detail::printable_excerpt(ext) +
                               "' (expected .ply, .pcd, .xyz, .asc, .txt or .pts)");
  }
  finish_cloud(&cloud, path, options, report);
  return cloud;
}

Geometry read_geometry(const std::string& path, const CloudReadOptions& options) {
  check_scale(options.scale, path);
  const std::string ext = geom::lowercase_extension(path);
  if (ext == ".stl" || ext == ".obj" || ext == ".off") {
    return mesh_geometry(geom::read_mesh(path), path, options.scale);
  }
  Geometry geometry;
  CloudReadReport report;
  if (ext == ".ply") {
    // Read once: the header decides, the same bytes give the cloud.
    const geom::FileView file(path);
    if (ply_has_faces(file.bytes(), path)) {
      return mesh_geometry(geom::parse_ply_mesh(file.bytes(), path), path, options.scale);
    }
    geometry.cloud = parse_ply_cloud(file.bytes(), path);
    finish_cloud(&geometry.cloud, path, options, &report);
  } else {
    geometry.cloud = read_cloud(path, options, &report);
  }
  geometry.dropped_non_finite = report.dropped_non_finite;
  return geometry;
}

}  // namespace tactile::eval
