#pragma once
// Point cloud in millimetres with optional normals and named per-point scalar fields
// (e.g. "c2m_signed"), the exchange type of libeval and the Kinect code.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace tactile::geom {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;                 // mm
  std::vector<Eigen::Vector3d> normals;                // empty or one per point (unit)
  std::map<std::string, std::vector<double>> scalars;  // each one value per point

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_normals() const { return !normals.empty(); }
};

}  // namespace tactile::geom
