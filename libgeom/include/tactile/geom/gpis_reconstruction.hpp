#pragma once
// Surface, uncertainty and CAD patch from a Gaussian-process implicit surface over the
// probed footprint (doc/reconstruction.md, section "GPIS").
//
// The footprint is the rectangle spanned by the contacts in the prior plane's tangents
// (GpImplicitSurface::tangent_u/v); the lattice covers it exactly, and along the plane
// normal reaches from the lowest to the highest contact plus a margin. Marching cubes
// (marching_cubes.hpp) over the posterior mean gives the mesh, cut by the footprint's
// sides (an open surface unless the level set closes inside the box); each vertex carries
// the posterior standard deviation and the unit gradient of the mean as its normal.
// Above each lattice column the mean's zero crossing (the highest one along the plane
// normal, refined by regula falsi on the GP mean) samples the surface as a height field;
// a bicubic B-spline least-squares fit of those samples (nurbs_fit.hpp) is the NURBS
// surface for IGES / STEP.
//
// With the sphere prior (contacts all around an object) the lattice is the contacts'
// bounding box grown by 15 % of its largest side on every side, the mesh is closed
// (watertight when the level set closes inside it) and there is no NURBS fit.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/geom/nurbs_fit.hpp"

namespace tactile::geom {

struct GpisReconstructionOptions {
  double step = 1.0;                // mm, largest lattice step
  double margin = 0.0;              // mm, extra lattice beyond the footprint's sides
  double nurbs_knot_spacing = 5.0;  // mm, largest knot interval of the NURBS fit
  // Points the footprint must cover besides the contacts (e.g. the corners of a planned
  // probing area, so that reconstructions of different contact sets cover the same area:
  // the GP extrapolates where no contact is).
  std::vector<Eigen::Vector3d> footprint_points;
  bool sigma = true;  // posterior std at every vertex (O(n^2) per vertex; off: sigma empty)
  bool nurbs = true;  // the NURBS fit (plane prior; off: no fit, no height-field check)
};

struct GpisReconstruction {
  Mesh mesh;                        // marching cubes of the posterior mean, vertex normals set
  std::vector<double> sigma;        // posterior std of the signed distance at each vertex (mm)
  std::optional<SurfaceFit> nurbs;  // least-squares NURBS over the footprint (plane prior)
  int nx = 0, ny = 0, nz = 0;       // lattice size
  double mesh_seconds = 0.0;        // lattice + marching cubes + sigma
  double fit_seconds = 0.0;         // height samples + NURBS fit
};

// Throws InputError("GPIS", reason) for a non-positive step, a lattice above 50,000,000
// points, a footprint of zero width, a mean without zero level set, or (plane prior) a
// lattice column above which the mean has no zero crossing (the contacts do not form a
// height field over their mean plane: the NURBS fit needs one).
GpisReconstruction reconstruct_gpis(const GpImplicitSurface& surface,
                                    const GpisReconstructionOptions& options = {});

}  // namespace tactile::geom
