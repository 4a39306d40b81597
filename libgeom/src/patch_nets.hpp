#pragma once
// Private: control nets of the patch methods, before they become NurbsSurface objects.
// A net is (degree + 1)^2 points, a-major: net[i * (degree + 1) + j], i along the grid rows.
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom::detail {

using ControlNet = std::vector<Eigen::Vector3d>;

// Thesis and Coons (degree 2): one net per cell, row-major over cells.
std::vector<ControlNet> quadratic_nets(const ContactGrid& grid, bool coons_centre,
                                       const ControlPointOptions& options,
                                       PatchGridReport& report);

// Hermite (degree 3).
std::vector<ControlNet> hermite_nets(const ContactGrid& grid);

}  // namespace tactile::geom::detail
