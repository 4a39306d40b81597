#include "tactile/eval/mesh_sampling.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

const char* const kWhere = "mesh sampling";
constexpr double kMaxDensityPoints = 2147483648.0;  // 2^31

// Uniform double in [0, 1) from the top 53 bits: the same on every standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void check_options(const SamplingOptions& options) {
  if (!(options.density >= 0.0) || !std::isfinite(options.density)) {
    throw InputError(kWhere, "the density must be finite and >= 0 (points per mm^2)");
  }
  const bool by_count = options.count > 0;
  const bool by_density = options.density > 0.0;
  if (by_count == by_density) {
    throw InputError(kWhere, "give exactly one of a point count and a density");
  }
}

// Triangle areas, after checking every index and every vertex used.
std::vector<double> triangle_areas(const geom::Mesh& mesh) {
  if (mesh.triangles.empty()) throw InputError(kWhere, "the mesh has no triangles");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw InputError(kWhere, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  std::vector<double> areas(mesh.triangles.size());
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if ((tri.array() < 0).any() || (tri.cast<long long>().array() >= n).any()) {
      throw InputError(kWhere,
                       "triangle " + std::to_string(t) + " has a vertex index out of range");
    }
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    areas[t] = 0.5 * (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
  }
  return areas;
}

// Osada, Funkhouser, Chazelle & Dobkin, "Shape distributions" (ACM TOG 2002), Sec. 4.2:
// with r1, r2 uniform in [0, 1), this point is uniform over the triangle's area.
Eigen::Vector3d point_in_triangle(const geom::Mesh& mesh, std::size_t t, std::mt19937_64& rng) {
  const double s = std::sqrt(uniform01(rng));
  const double r2 = uniform01(rng);
  const Eigen::Vector3i& tri = mesh.triangles[t];
  return (1.0 - s) * mesh.vertices[tri[0]] + s * (1.0 - r2) * mesh.vertices[tri[1]] +
         s * r2 * mesh.vertices[tri[2]];
}

class CloudBuilder {
 public:
  CloudBuilder(const geom::Mesh& mesh, bool normals) : mesh_(mesh), normals_(normals) {}
  void reserve(std::size_t n) {
    cloud_.points.reserve(n);
    if (normals_) cloud_.normals.reserve(n);
  }
  void add(std::size_t t, std::mt19937_64& rng) {
    cloud_.points.push_back(point_in_triangle(mesh_, t, rng));
    if (normals_) cloud_.normals.push_back(geom::triangle_normal(mesh_, t));
  }
  geom::PointCloud take() { return std::move(cloud_); }

 private:
  const geom::Mesh& mesh_;
  bool normals_;
  geom::PointCloud cloud_;
};

geom::PointCloud sample_by_count(const geom::Mesh& mesh, const std::vector<double>& areas,
                                 const SamplingOptions& options) {
  std::vector<double> cumulative(areas.size());
  double total = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t t = 0; t < areas.size(); ++t) {
    total += areas[t];
    cumulative[t] = total;
    if (areas[t] > 0.0) last_positive = t;
  }
  std::mt19937_64 rng(options.seed);
  CloudBuilder builder(mesh, options.normals);
  builder.reserve(options.count);
  for (std::size_t i = 0; i < options.count; ++i) {
    // The first triangle whose cumulative area exceeds u: never a zero-area one, since
    // its cumulative value equals its predecessor's. Rounding can put u at the total.
    const double u = uniform01(rng) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t t =
        it == cumulative.end() ? last_positive : static_cast<std::size_t>(it - cumulative.begin());
    builder.add(t, rng);
  }
  return builder.take();
}

geom::PointCloud sample_by_density(const geom::Mesh& mesh, const std::vector<double>& areas,
                                   const SamplingOptions& options) {
  double expected = 0.0;
  for (const double a : areas) expected += a * options.density;
  if (!(expected <= kMaxDensityPoints)) {
    throw InputError(kWhere, "the density would give about " + std::to_string(expected) +
                                 " points (more than 2^31): check the units (mm) and density");
  }
  std::mt19937_64 rng(options.seed);
  CloudBuilder builder(mesh, options.normals);
  builder.reserve(static_cast<std::size_t>(expected * 1.01) + 16);
  for (std::size_t t = 0; t < areas.size(); ++t) {
    if (areas[t] <= 0.0) continue;
    const double n = areas[t] * options.density;
    const double whole = std::floor(n);
    // One more point with probability equal to the fractional part: the expected count is
    // exactly area x density, triangle by triangle.
    const std::size_t count =
        static_cast<std::size_t>(whole) + (uniform01(rng) < n - whole ? 1u : 0u);
    for (std::size_t k = 0; k < count; ++k) builder.add(t, rng);
  }
  return builder.take();
}

}  // namespace

geom::PointCloud sample_mesh(const geom::Mesh& mesh, const SamplingOptions& options) {
  check_options(options);
  const std::vector<double> areas = triangle_areas(mesh);
  double total = 0.0;
  for (const double a : areas) total += a;
  if (!std::isfinite(total)) throw InputError(kWhere, "the total area overflows");
  if (!(total > 0.0)) throw InputError(kWhere, "every triangle is degenerate (zero total area)");
  return options.count > 0 ? sample_by_count(mesh, areas, options)
                           : sample_by_density(mesh, areas, options);
}

}  // namespace tactile::eval
