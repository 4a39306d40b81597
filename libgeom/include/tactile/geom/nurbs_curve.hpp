#pragma once
// General NURBS curve: any degree, knot vector and positive weights (The NURBS Book A4.1,
// A4.2). Points in mm. See doc/nurbs.md.
#include <Eigen/Core>
#include <vector>

namespace tactile::geom {

class NurbsCurve {
 public:
  // Throws InputError unless: degree >= 1, knots non-decreasing and finite,
  // knots.size() == points.size() + degree + 1, points.size() >= degree + 1, every weight
  // finite and > 0 (an empty weights vector means all 1), every point finite, and the
  // parameter range [knots[degree], knots[n+1]] non-empty. The reason names the offending
  // index, e.g. "knots decrease at index 5 (1 after 2)".
  NurbsCurve(int degree, std::vector<double> knots, std::vector<Eigen::Vector3d> points,
             std::vector<double> weights = {});

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  // One per point (all 1 when the constructor got none).
  const std::vector<double>& weights() const { return weights_; }
  // The parameter range [knots[degree], knots[n+1]].
  double u_min() const;
  double u_max() const;

  // A4.1: C(u) in mm. u is clamped to [u_min, u_max]; NaN gives NaN. Allocation-free for
  // degree <= 7.
  Eigen::Vector3d point(double u) const;
  // A4.2: C and its derivatives up to `order` (result[k] = k-th derivative, mm /
  // parameter^k; order + 1 entries). At an interior knot the derivatives are those from
  // the right (of the span starting there). Clamps u like point(). Throws tactile::Error
  // when order < 0.
  std::vector<Eigen::Vector3d> derivatives(double u, int order) const;

 private:
  int degree_;
  std::vector<double> knots_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> weights_;
};

}  // namespace tactile::geom
