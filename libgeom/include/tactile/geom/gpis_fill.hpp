#pragma once
// Holes in a contact grid filled from a Gaussian-process implicit surface, so that the
// patch methods (which need every contact of the m x n grid) still run when some contacts
// failed (`tactile reconstruct --method hermite --fill gpis`).
//
// The grid is m x n with m, n = 1 + the largest row, column present. The contacts' plane
// coordinates (GpImplicitSurface::tangent_u/v) are fitted as an affine function of
// (row, col) by least squares; a missing (row, col) is placed where that function puts it,
// then moved along the plane normal onto the zero set of the posterior mean (bracketing,
// then bisection); its normal is the normalised gradient of the mean there.
#include <string>
#include <utility>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"

namespace tactile::geom {

struct FilledGrid {
  ContactGrid grid;
  std::vector<std::pair<int, int>> filled;  // (row, col) of each filled contact
  std::vector<double> sigma;                // posterior std (mm) at each filled contact
};

// Throws InputError(name, reason) for a duplicate (row, col), fewer than 2 x 2 rows and
// columns, contacts whose indices do not span a plane (all in one row or column), or a
// hole whose line along the plane normal meets no zero of the mean within 1000 mm; and
// as GpImplicitSurface.
FilledGrid fill_grid_with_gpis(const std::vector<Contact>& contacts, const std::string& name,
                               const GpImplicitSurfaceOptions& options = {});

}  // namespace tactile::geom
