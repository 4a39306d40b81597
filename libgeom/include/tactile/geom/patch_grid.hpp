#pragma once
// The surface through an m x n contact grid: (m - 1) x (n - 1) NURBS patches, one per grid
// cell, that share their boundary curves exactly (thesis Section 4.1.5, Figure 4.7).
//
// Methods (doc/reconstruction.md compares them):
//  - Thesis:  degree 2 x 2, knots [0,0,0,1,1,1]; corners = contacts, edge midpoints =
//             control points between neighbours (control_point.hpp), centre = mean of the
//             four edge control points. Reproduces the thesis' tables.
//  - Coons:   the same edges, centre = (sum of edge points) / 2 - (sum of corners) / 4, the
//             bilinearly blended (Coons) interior, which keeps quadrics' centres in place.
//  - Hermite: (default) C1 bicubic Hermite patches, written as degree 3 x 3 Bezier
//             patches. At every contact the tangents along the two grid directions lie in
//             the measured tangent plane (the chord to the neighbours projected onto it),
//             with the length of a circular arc through the neighbours; twists by central
//             differences of the tangents. Neighbouring patches share positions, tangents
//             and twists at common contacts, so the surface is C1 in grid parameters (hence
//             tangent-plane continuous) and its normal at each contact is the measured one.
//             Uses no "vertical": invariant under every rigid motion.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/control_point.hpp"
#include "tactile/geom/nurbs_surface.hpp"

namespace tactile::geom {

enum class PatchMethod { Thesis, Coons, Hermite };

// "hermite", "thesis", "coons" <-> PatchMethod. parse_patch_method throws
// InputError(where, "unknown patch method 'X' (valid: hermite, thesis, coons)").
PatchMethod parse_patch_method(const std::string& name, const std::string& where = "--method");
const char* to_string(PatchMethod method);
// The names parse_patch_method accepts, default (Hermite) first.
std::vector<std::string> patch_method_names();

struct PatchGridOptions {
  PatchMethod method = PatchMethod::Hermite;
  ControlPointOptions control_points;  // Thesis and Coons only
};

// How the control points of the quadratic methods came out (all zero for Hermite).
struct PatchGridReport {
  int control_points = 0;
  int regular = 0;
  int parallel_planes = 0;
  int coincident_contacts = 0;
  int opposing_normals = 0;
  int corrected = 0;    // Algorithm 1 applied
  int unprojected = 0;  // vertical p1p2, no vertical-plane projection
};

class PatchGrid {
 public:
  // Throws InputError for contacts with non-finite data or zero normals.
  explicit PatchGrid(const ContactGrid& contacts, const PatchGridOptions& options = {});

  int rows() const { return rows_; }  // patch rows: contact rows - 1
  int cols() const { return cols_; }
  PatchMethod method() const { return method_; }
  const PatchGridReport& report() const { return report_; }

  // Patch of grid cell (r, c), and all of them row-major. Each patch is parameterised on
  // [0, 1]^2 and oriented so that Su x Sv agrees with the contact normals.
  const NurbsSurface& patch(int r, int c) const { return patches_[r * cols_ + c]; }
  const std::vector<NurbsSurface>& patches() const { return patches_; }

  // True when a patch's u runs along the grid's columns (chosen so that Su x Sv points
  // the way the contact normals do).
  bool uv_swapped() const { return uv_swapped_; }

  // Point of cell (r, c) at local grid coordinates: a along the rows (contact (r, c) to
  // (r + 1, c)), b along the columns, both in [0, 1].
  Eigen::Vector3d point(int r, int c, double a, double b) const;
  // Unit normal there, oriented like the contacts.
  Eigen::Vector3d normal(int r, int c, double a, double b) const;
  // Both from one evaluation of the patch (what tessellation needs).
  struct Sample {
    Eigen::Vector3d point;
    Eigen::Vector3d normal;
  };
  Sample sample(int r, int c, double a, double b) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  PatchMethod method_;
  bool uv_swapped_ = false;
  PatchGridReport report_;
  std::vector<NurbsSurface> patches_;
};

}  // namespace tactile::geom
