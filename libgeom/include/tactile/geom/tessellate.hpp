#pragma once
// Tessellation of a PatchGrid into one shared-vertex triangle mesh.
#include "tactile/geom/grid_solid.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom {

struct TessellationOptions {
  int samples_per_side = 16;    // k >= 2 samples per patch side, uniform in u and v
  bool vertex_normals = true;   // fill Mesh::normals from the patches
  bool solid = false;           // close into a solid (side walls and a flat base)
  double base_thickness = 2.0;  // mm from the lowest surface point to the base (solid only)
};

// The surface sampled on one lattice of ((rows * (k - 1) + 1) x (cols * (k - 1) + 1))
// points: a vertex on a boundary between patches is evaluated once (from the patch with
// the lower index) and shared, so there are no cracks and no T-junctions.
GridSurface sample_lattice(const PatchGrid& patches, int samples_per_side);

// Triangulated lattice, triangles oriented like the contact normals. With `solid`, the
// surface is closed by walls down to a base plane perpendicular to the mean contact normal,
// `base_thickness` below the lowest point; the result is watertight and outward-oriented.
// Throws InputError for k < 2, or (solid) when the surface is not a height field over the
// base plane.
Mesh tessellate(const PatchGrid& patches, const TessellationOptions& options = {});

}  // namespace tactile::geom
