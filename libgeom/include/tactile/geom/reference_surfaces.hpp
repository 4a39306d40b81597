#pragma once
// The ground-truth solids of the thesis (Section 4.1.7, Figures 4.12, 4.13 and 4.22) as
// closed, watertight, outward-oriented triangle meshes in millimetres, and the analytic
// height fields behind the synthetic ones. Formulas, dimensions and volumes: doc/surfaces.md.
//
// Names: "1".."5" (synthetic surfaces, Figure 4.12), "mug", "shampoo", "comb", "aerosol"
// (everyday objects, Figure 4.13), "3a".."3d" (surface 3 with textures, Figure 4.22).
//
// Height fields z = f(x, y) live on x in [0, width], y in [0, depth] with the solid's base
// at z = 0; the objects stand on z = 0 centred on the z axis.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/grid_solid.hpp"
#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// All valid names, in the order of the thesis: 1..5, mug, shampoo, comb, aerosol, 3a..3d.
std::vector<std::string> reference_surface_names();

// One line for `tactile make-surface --list`: what the surface is and its bounding box in
// mm. Throws InputError("reference surface", ...) for an unknown name (listing the names).
std::string reference_surface_description(const std::string& name);

// True for "1".."5" and "3a".."3d" (those with a reference_height_field), false for the
// objects. Throws InputError for an unknown name.
bool is_height_field_surface(const std::string& name);

struct ReferenceSurfaceOptions {
  // Largest sampling step (mm): the top-lattice spacing of height fields (each side is cut
  // into ceil(length / step) equal intervals), the chord length of the objects' sections
  // and profiles. Textured surfaces are sampled at least 8 times per texture period
  // whatever this says (see HeightField::shortest_period).
  double resolution_mm = 1.0;
};

// The closed solid. Deterministic: the same name and options give the same bits.
// Throws InputError("reference surface", reason) for an unknown name (the reason lists the
// valid names), for a resolution that is not a finite positive number, or for one so fine
// that the mesh would need more than 4,000,000 vertices.
Mesh make_reference_surface(const std::string& name, const ReferenceSurfaceOptions& options = {});

// Analytic height field z = f(x, y) over [0, width()] x [0, depth()] (mm). f is smooth
// (C-infinity) and positive; the solid is {0 <= z <= f(x, y)}.
class HeightField {
 public:
  virtual ~HeightField();
  virtual double width() const = 0;  // extent along x (mm)
  virtual double depth() const = 0;  // extent along y (mm)
  // f(x, y) in mm. Defined (by the same formula) outside the footprint too.
  virtual double height(double x, double y) const = 0;
  // (df/dx, df/dy), dimensionless.
  virtual Eigen::Vector2d gradient(double x, double y) const = 0;
  // Exact volume of the solid, the integral of f over the footprint (mm^3).
  virtual double volume() const = 0;
  // Shortest spatial period of the surface's features (mm), +infinity when the surface
  // has no fine texture; meshes sample at least 8 points per period.
  virtual double shortest_period() const;
  // Unit upward normal (-fx, -fy, 1) / |(-fx, -fy, 1)|.
  Eigen::Vector3d normal(double x, double y) const;
  // The point (x, y, f(x, y)).
  Eigen::Vector3d point(double x, double y) const;
};

// The analytic height field of "1".."5" or "3a".."3d".
// Throws InputError("reference surface", reason) for an object ("mug", ...) or an unknown
// name.
std::unique_ptr<HeightField> reference_height_field(const std::string& name);

// Samples f on a lattice over the footprint: columns along x (c = 0..cols-1, x = W c /
// (cols-1)), rows along y (y = D r / (rows-1)), with cols-1 = ceil(W / step) and
// rows-1 = ceil(D / step) so that the borders are sampled exactly.
// Throws InputError("height field", reason) when step is not finite and positive, or when
// the lattice would exceed 4,000,000 vertices.
GridSurface sample_height_field(const HeightField& field, double step_mm);

// The exact contacts a probing session would make: a grid with the given spacing (mm),
// centred in the footprint inset by margin_mm on every side. Along x there are
// cols = floor((W - 2 margin) / spacing) + 1 contacts at x = x0 + c spacing, centred
// (x0 = (W - (cols-1) spacing) / 2); likewise rows along y. Row r, column c is the contact
// at (x0 + c s, y0 + r s, f): rows run along y, columns along x (index r * cols + c).
// Positions lie on the analytic surface, normals are the analytic unit upward normals,
// orientation is left empty, flags 0.
// At 20 mm: surface 5 gives 9 rows x 11 cols (x 0..200, y 0..160), surface 3 3 x 9,
// surface 4 3 x 10, surfaces 1 and 2 5 x 5.
// Throws InputError("contact grid", reason) when spacing is not finite and positive, the
// margin is negative or non-finite, or fewer than 2 contacts fit along a side.
ContactGrid sample_contact_grid(const HeightField& field, double spacing_mm,
                                double margin_mm = 0.0);

}  // namespace tactile::geom
