#pragma once
// Lattices of vertices (a tessellated top surface) and their closure into solids.
//
// A GridSurface is a rows x cols lattice of vertices; vertex (r, c) is at index
// r * cols + c. Cell (r, c) is the quad (r, c), (r, c+1), (r+1, c+1), (r+1, c); it is split
// into two triangles along the diagonal (r, c)-(r+1, c+1).
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// A rows x cols lattice of vertices (row-major, index r * cols + c), in mm.
struct GridSurface {
  int rows = 0;
  int cols = 0;
  std::vector<Eigen::Vector3d> vertices;

  const Eigen::Vector3d& at(int r, int c) const {
    return vertices[static_cast<std::size_t>(r) * cols + c];
  }
};

// Triangulates the lattice: two triangles per cell, (r,c)(r,c+1)(r+1,c+1) and
// (r,c)(r+1,c+1)(r+1,c) when flip is false, the same with reversed winding when flip is
// true. With columns running along +x and rows along +y (the height-field layout),
// flip = false gives normals towards +z.
// Output: an open mesh sharing the lattice's vertex indices; 2 (rows-1)(cols-1) triangles.
// Throws InputError("grid surface", reason) when rows < 2, cols < 2 or
// vertices.size() != rows * cols.
Mesh triangulate_grid(GridSurface grid, bool flip);  // by value: move a lattice in to reuse it

// Closes the lattice into a watertight, outward-oriented solid:
//  - top: the lattice, triangulated as triangulate_grid, with the winding chosen so that
//    the triangle normals point along `up`;
//  - base: a copy of the lattice projected onto the plane {x : x.dot(up) = base_level},
//    with the opposite winding (a projected copy, not a fan: correct for any outline,
//    convex or not, as long as the projected lattice does not overlap itself);
//  - side walls: two triangles per boundary edge joining the top boundary to its
//    projection.
// Output vertices: the rows*cols top vertices (same order as the lattice), then their
// rows*cols projections. Triangles: 4 (rows-1)(cols-1) + 4 ((rows-1) + (cols-1)).
// Inputs: up must be a unit vector (|norm - 1| <= 1e-9); base_level in mm along up.
// Throws InputError("grid surface", reason) when the lattice is malformed (as
// triangulate_grid), has a non-finite coordinate, `up` is not a unit vector, base_level is
// not strictly below every vertex (v.dot(up) > base_level), or the lattice is not a height
// field with respect to up (a triangle whose normal has dot(up) <= 0, e.g. a fold or a
// collapsed cell).
Mesh close_grid_to_solid(const GridSurface& top, const Eigen::Vector3d& up, double base_level);

}  // namespace tactile::geom
