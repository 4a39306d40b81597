#pragma once
// Input checks shared by NurbsCurve and NurbsSurface, so that both report the same
// reasons. Private to libgeom.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace tactile::geom::detail {

// One parametric direction: degree >= 1, count >= degree + 1 control points,
// knots.size() == count + degree + 1, knots finite and non-decreasing, and a non-empty
// parameter range [knots[degree], knots[count]]. Throws InputError(where, reason); the
// reason names the direction with `direction` ("", "u " or "v "), e.g. "v knots decrease
// at index 5 (0.2 after 0.7)".
void validate_knot_vector(const std::string& where, const std::string& direction, int degree,
                          int count, const std::vector<double>& knots);

// weights empty or one per point, each finite and > 0; every point finite. Indices in the
// reasons are flat, plus "(i, j)" when row_length > 0 (u-major surface storage).
// Throws InputError(where, reason).
void validate_points_and_weights(const std::string& where,
                                 const std::vector<Eigen::Vector3d>& points,
                                 const std::vector<double>& weights, int row_length);

}  // namespace tactile::geom::detail
