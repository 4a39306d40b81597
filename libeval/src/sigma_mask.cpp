#include "tactile/eval/sigma_mask.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

geom::Mesh masked_mesh(const geom::Mesh& mesh, const std::vector<bool>& confident,
                       SigmaMaskReport& report) {
  constexpr int kUnused = -1;
  std::vector<int> new_index(mesh.vertices.size(), kUnused);
  const bool with_normals = mesh.normals.size() == mesh.vertices.size();
  geom::Mesh out;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    ++report.total;
    if (!(confident[static_cast<std::size_t>(t[0])] && confident[static_cast<std::size_t>(t[1])] &&
          confident[static_cast<std::size_t>(t[2])]))
      continue;
    ++report.kept;
    Eigen::Vector3i kept;
    for (int k = 0; k < 3; ++k) {
      int& slot = new_index[static_cast<std::size_t>(t[k])];
      if (slot == kUnused) {
        slot = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
        if (with_normals) out.normals.push_back(mesh.normals[static_cast<std::size_t>(t[k])]);
      }
      kept[k] = slot;
    }
    out.triangles.push_back(kept);
  }
  report.total_area = geom::surface_area(mesh);
  report.kept_area = geom::surface_area(out);
  return out;
}

geom::PointCloud masked_cloud(const geom::PointCloud& cloud, const std::vector<bool>& confident,
                              SigmaMaskReport& report) {
  geom::PointCloud out;
  const bool with_normals = cloud.has_normals();
  for (const auto& entry : cloud.scalars) out.scalars[entry.first];
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    ++report.total;
    if (!confident[i]) continue;
    ++report.kept;
    out.points.push_back(cloud.points[i]);
    if (with_normals) out.normals.push_back(cloud.normals[i]);
    for (const auto& [name, values] : cloud.scalars) out.scalars[name].push_back(values[i]);
  }
  return out;
}

}  // namespace

Geometry mask_by_sigma(const Geometry& geometry, const std::vector<double>& sigma, double max_sigma,
                       const std::string& where, SigmaMaskReport* report) {
  if (!(max_sigma >= 0)) throw InputError(where, "the sigma bound is negative or NaN");
  const std::size_t count =
      geometry.mesh ? geometry.mesh->vertices.size() : geometry.cloud.points.size();
  if (sigma.size() != count) {
    throw InputError(where, "has " + std::to_string(sigma.size()) + " sigma values for " +
                                std::to_string(count) + (geometry.mesh ? " vertices" : " points"));
  }
  std::vector<bool> confident(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!(std::isfinite(sigma[i]) && sigma[i] >= 0)) {
      throw InputError(where, "sigma of " + std::string(geometry.mesh ? "vertex " : "point ") +
                                  std::to_string(i) + " is negative or not finite");
    }
    confident[i] = sigma[i] <= max_sigma;
  }
  SigmaMaskReport local;
  SigmaMaskReport& r = report ? *report : local;
  r = {};
  Geometry out = geometry.mesh ? Geometry(masked_mesh(*geometry.mesh, confident, r))
                               : Geometry(masked_cloud(geometry.cloud, confident, r));
  if (r.kept == 0) {
    char bound[32];
    std::snprintf(bound, sizeof bound, "%g", max_sigma);
    throw InputError(where, std::string("no ") + (geometry.mesh ? "triangle" : "point") +
                                " has sigma <= " + bound + " mm");
  }
  return out;
}

}  // namespace tactile::eval
