#pragma once
// Least-squares B-spline surface through a rectangular grid of sample points (The NURBS
// Book, Section 9.4.1, applied in tensor-product form).
//
// Samples Q(r, c), r = 0..rows-1, c = 0..cols-1, are given parameters u_r = r / (rows - 1)
// and v_c = c / (cols - 1). The surface S(u, v) = sum_ij N_i(u) N_j(v) P_ij has clamped
// uniform knots of the given degree with count_u x count_v control points (all weights
// 1). With A(r, i) = N_i(u_r) and B(c, j) = N_j(v_c), the problem
//   min_P sum_rc |S(u_r, v_c) - Q(r, c)|^2 = || A P B^T - Q ||_F^2
// separates: P = A^+ Q (B^T)^+, two small least-squares solves per coordinate (QR).
// For samples of a C^4 surface on a grid of knot spacing k (in parameter), the fit error
// is O(k^(degree + 1)) when the samples are dense enough to determine every control
// point (rows >= count_u, cols >= count_v).
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/nurbs_surface.hpp"

namespace tactile::geom {

struct SurfaceFitOptions {
  int degree = 3;
  int count_u = 8;  // control points along u (rows); degree + 1 <= count_u <= rows
  int count_v = 8;  // along v (columns)
};

struct SurfaceFit {
  NurbsSurface surface;
  double max_error = 0.0;  // mm: max |S(u_r, v_c) - Q(r, c)| over the samples
  double rms_error = 0.0;  // mm
};

// Throws InputError("NURBS fit", reason) when points.size() != rows * cols, a point is not
// finite, rows < 2 or cols < 2, the degree is < 1, or a control count is below degree + 1
// or above the samples along its direction.
SurfaceFit fit_bspline_surface(const std::vector<Eigen::Vector3d>& points, int rows, int cols,
                               const SurfaceFitOptions& options = {});

}  // namespace tactile::geom
