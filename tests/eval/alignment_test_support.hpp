#pragma once
// Shared by the alignment tests: thesis surfaces as point sets, seeded random poses, and
// the PCD files of ../shared/data (metres -> mm).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/point_cloud.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::eval::testing {

constexpr double kPi = 3.14159265358979323846;

// The vertices of a thesis reference solid (closed mesh, mm).
inline std::vector<Eigen::Vector3d> surface_vertices(const std::string& name,
                                                     double resolution_mm) {
  geom::ReferenceSurfaceOptions options;
  options.resolution_mm = resolution_mm;
  return geom::make_reference_surface(name, options).vertices;
}

inline geom::PointCloud as_cloud(std::vector<Eigen::Vector3d> points) {
  geom::PointCloud cloud;
  cloud.points = std::move(points);
  return cloud;
}

// A rotation by an angle in [min_deg, max_deg] about a uniformly random axis, then a
// translation of length translation_mm in a uniformly random direction.
inline Eigen::Matrix4d random_pose(std::mt19937_64& rng, double min_deg, double max_deg,
                                   double translation_mm) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(min_deg, max_deg);
  const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  const double angle = uniform(rng) * kPi / 180.0;
  return make_transform(Eigen::AngleAxisd(angle, axis).toRotationMatrix(), translation_mm * dir);
}

// Points of a cloud file of ../shared/data, scaled by `scale` (1000 for metres -> mm),
// through libeval's reader. std::nullopt when the file does not exist.
inline std::optional<std::vector<Eigen::Vector3d>> read_shared_cloud(const std::string& path,
                                                                     double scale) {
  if (!std::ifstream(path)) return std::nullopt;
  CloudReadOptions options;
  options.scale = scale;
  return read_cloud(path, options).points;
}

inline std::string shared_pcl_meshes() {
  return std::string(TACTILE_SHARED_DIR) + "/data/meshes/pcl";
}

}  // namespace tactile::eval::testing
