#pragma once
// Private: the everyday objects of Figure 4.13 as closed solids (doc/surfaces.md). Each
// stands on z = 0, centred on the z axis. `step` (mm, > 0) bounds chord lengths.
#include "tactile/geom/mesh.hpp"

namespace tactile::geom::detail {

// Truncated cone: bottom radius 40, top radius 30, height 130, flat caps.
Mesh make_mug(double step);
// Superellipse prism |x/40|^4 + |y/15|^4 <= 1, 0 <= z <= 110, flat caps.
Mesh make_shampoo_bottle(double step);
// Comb extruded along y: spine 110 x 70 x 15, eleven 4 mm teeth up to z = 50. Polygonal, so
// exact at any step (step is ignored).
Mesh make_hair_comb(double step);
// Cylinder radius 20 up to z = 125 with a half-ellipsoid dome (semi-axes 20, 20, 25) on top:
// height 150.
Mesh make_aerosol_can(double step);

}  // namespace tactile::geom::detail
