#include "ring_stack_solid.hpp"

#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom::detail {
namespace {

void check_profile(const std::vector<Eigen::Vector2d>& section,
                   const std::vector<Eigen::Vector2d>& profile) {
  const char* const where = "ring stack solid";
  if (section.size() < 3) throw Error(where, "the section needs at least 3 points");
  if (profile.size() < 3) throw Error(where, "the profile needs at least 3 points");
  if (profile.front().x() != 0.0 || profile.back().x() != 0.0) {
    throw Error(where, "the profile must start and end on the axis (scale 0)");
  }
  for (std::size_t k = 1; k + 1 < profile.size(); ++k) {
    if (!(profile[k].x() > 0.0)) {
      throw Error(where, "profile point " + std::to_string(k) + " has a scale <= 0");
    }
  }
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    if (profile[k] == profile[k + 1]) {
      throw Error(where, "profile points " + std::to_string(k) + " and " + std::to_string(k + 1) +
                             " coincide");
    }
  }
}

}  // namespace

Mesh ring_stack_solid(const std::vector<Eigen::Vector2d>& section,
                      const std::vector<Eigen::Vector2d>& profile) {
  check_profile(section, profile);
  const int n = static_cast<int>(section.size());
  const int rings = static_cast<int>(profile.size()) - 2;
  Mesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(rings) * n + 2);
  mesh.vertices.emplace_back(0.0, 0.0, profile.front().y());
  for (int k = 1; k <= rings; ++k) {
    const double s = profile[k].x();
    for (const Eigen::Vector2d& p : section) {
      mesh.vertices.emplace_back(s * p.x(), s * p.y(), profile[k].y());
    }
  }
  const int bottom_pole = 0;
  const int top_pole = rings * n + 1;
  mesh.vertices.emplace_back(0.0, 0.0, profile.back().y());

  // Vertex j of ring k (1-based rings, as in the profile).
  const auto ring = [n](int k, int j) { return 1 + (k - 1) * n + (j % n); };
  mesh.triangles.reserve(2 * static_cast<std::size_t>(rings) * n);
  for (int j = 0; j < n; ++j) mesh.triangles.emplace_back(bottom_pole, ring(1, j + 1), ring(1, j));
  for (int k = 1; k < rings; ++k) {
    for (int j = 0; j < n; ++j) {
      mesh.triangles.emplace_back(ring(k, j), ring(k, j + 1), ring(k + 1, j + 1));
      mesh.triangles.emplace_back(ring(k, j), ring(k + 1, j + 1), ring(k + 1, j));
    }
  }
  for (int j = 0; j < n; ++j)
    mesh.triangles.emplace_back(ring(rings, j), ring(rings, j + 1), top_pole);
  return mesh;
}

}  // namespace tactile::geom::detail
