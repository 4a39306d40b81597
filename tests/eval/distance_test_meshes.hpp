#pragma once
// Small meshes and point sets with known distances for the libeval distance tests.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::eval::testing {

using Eigen::Vector3d;
using geom::Mesh;

// Square [0, size]^2 in the plane z = 0, two triangles, normal +z.
inline Mesh plane_square(double size) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {size, 0, 0}, {size, size, 0}, {0, size, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// Closed axis-aligned cube [0, size]^3, 12 triangles, outward normals.
inline Mesh cube(double size) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) * size, ((i >> 1) & 1) * size, ((i >> 2) & 1) * size);
  }
  // Each face as a quad (counter-clockwise seen from outside), split along a diagonal.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

// Icosphere of the given radius: the icosahedron subdivided `levels` times, vertices
// pushed onto the sphere; outward normals.
inline Mesh icosphere(double radius, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vector3d& p : v) p.normalize();
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> middle;
    const auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return middle[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const Eigen::Vector3i& tri : f) {
      const int ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      next.emplace_back(tri[0], ab, ca);
      next.emplace_back(tri[1], bc, ab);
      next.emplace_back(tri[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    f = std::move(next);
  }
  Mesh m;
  for (const Vector3d& p : v) m.vertices.push_back(radius * p);
  for (Eigen::Vector3i& tri : f) {  // outward winding
    const Vector3d n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
    if (n.dot(v[tri[0]] + v[tri[1]] + v[tri[2]]) < 0) std::swap(tri[1], tri[2]);
  }
  m.triangles = f;
  return m;
}

// Closed prism along x (length 10) whose cross-section is an equilateral triangle of side
// 10 with its lowest corner on the x axis: a sharp ridge (dihedral angle 60 degrees, face
// normals at 120 degrees) along the x axis from (0,0,0) to (10,0,0). Triangle 0 is the ridge
// triangle of the y < 0 side, triangle 2 the ridge triangle of the y > 0 side.
inline Mesh sharp_prism() {
  const double h = 5 * std::sqrt(3.0);
  Mesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, -5, h}, {10, -5, h}, {0, 5, h}, {10, 5, h}};
  m.triangles = {
      {0, 1, 2}, {1, 3, 2},  // side y < 0 (ridge 0-1, top edge 2-3)
      {0, 4, 1}, {1, 4, 5},  // side y > 0
      {2, 3, 5}, {2, 5, 4},  // top z = h
      {0, 2, 4},             // end cap x = 0
      {1, 5, 3},             // end cap x = 10
  };
  return m;
}

// The same surface with every triangle given its own three vertices (an STL soup).
inline Mesh unwelded(const Mesh& mesh) {
  Mesh soup;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(mesh.vertices[t[k]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

inline Eigen::Isometry3d some_rigid_motion() {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.rotate(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()));
  motion.pretranslate(Vector3d(12.5, -40.25, 7.0));
  return motion;
}

inline Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& motion) {
  Mesh out = mesh;
  for (Vector3d& p : out.vertices) p = motion * p;
  return out;
}

inline std::vector<Vector3d> transformed(const std::vector<Vector3d>& points,
                                         const Eigen::Isometry3d& motion) {
  std::vector<Vector3d> out;
  for (const Vector3d& p : points) out.push_back(motion * p);
  return out;
}

inline std::vector<Vector3d> random_points(std::size_t count, double half_extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half_extent, half_extent);
  std::vector<Vector3d> points;
  for (std::size_t i = 0; i < count; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

// Barycentric grid samples of every triangle (subdivision m: (m + 1)(m + 2) / 2 points a
// triangle). Every point of the surface lies within longest_edge / m of a sample.
inline std::vector<Vector3d> grid_samples(const Mesh& mesh, int m) {
  std::vector<Vector3d> samples;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d& a = mesh.vertices[t[0]];
    const Vector3d& b = mesh.vertices[t[1]];
    const Vector3d& c = mesh.vertices[t[2]];
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; i + j <= m; ++j) {
        samples.push_back(a + (b - a) * (static_cast<double>(i) / m) +
                          (c - a) * (static_cast<double>(j) / m));
      }
    }
  }
  return samples;
}

inline double longest_edge(const Mesh& mesh) {
  double longest = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      longest = std::max(longest, (mesh.vertices[t[k]] - mesh.vertices[t[(k + 1) % 3]]).norm());
    }
  }
  return longest;
}

}  // namespace tactile::eval::testing
