#pragma once
// Zero level set of a scalar field sampled on a regular lattice, as a triangle mesh
// (marching cubes, Lorensen & Cline 1987, with each cube cut into six tetrahedra).
//
// Every lattice cube is split into the six tetrahedra of its Kuhn (Freudenthal)
// subdivision, all sharing the cube's main diagonal; neighbouring cubes then cut their
// common face along the same diagonal, so the triangulation of space is consistent and
// the 256-case table's ambiguous faces do not arise. In each tetrahedron the level set is
// linear between the edge crossings (one triangle or one quad). Crossings are placed by
// linear interpolation on the lattice edges (and the cube diagonals) and shared by every
// tetrahedron using that edge, so the mesh has no cracks: a level set that closes inside
// the lattice gives a watertight mesh. Vertex error for a smooth field with step h is
// O(h^2) (linear interpolation).
//
// A value v < 0 is "inside", v >= 0 "outside"; triangles are oriented so that their
// normal points from inside to outside (towards increasing values).
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// Lattice point (i, j, k) is at origin + rotation * (i step.x, j step.y, k step.z), 0 <= i < nx,
// ..., its value values[(k * ny + j) * nx + i].
struct ScalarLattice {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // orthonormal columns: lattice axes
  Eigen::Vector3d step = Eigen::Vector3d::Ones();          // mm along each lattice axis
  int nx = 0;
  int ny = 0;
  int nz = 0;
  std::vector<double> values;

  Eigen::Vector3d point(int i, int j, int k) const {
    return origin + rotation * Eigen::Vector3d(i * step.x(), j * step.y(), k * step.z());
  }
  double at(int i, int j, int k) const {
    return values[(static_cast<std::size_t>(k) * ny + j) * nx + i];
  }
};

// Samples f at every lattice point (in parallel). Throws InputError("marching cubes", ...)
// when a size is < 2, a step is not finite and positive, or the lattice would exceed
// 50,000,000 points.
ScalarLattice sample_lattice(const std::function<double(const Eigen::Vector3d&)>& f,
                             const Eigen::Vector3d& origin, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& step, int nx, int ny, int nz);

// The zero level set of `lattice`, one shared vertex per crossed edge. Throws
// InputError("marching cubes", ...) when the lattice is malformed (sizes < 2, values of
// the wrong count, non-finite values). An empty mesh when the field does not change sign.
Mesh marching_cubes(const ScalarLattice& lattice);

}  // namespace tactile::geom
