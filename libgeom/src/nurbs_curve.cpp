#include "tactile/geom/nurbs_curve.hpp"

#include <algorithm>
#include <string>

#include "bspline_kernels.hpp"
#include "nurbs_validation.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {
const char* const kWhere = "NURBS curve";
}  // namespace

NurbsCurve::NurbsCurve(int degree, std::vector<double> knots, std::vector<Eigen::Vector3d> points,
                       std::vector<double> weights)
    : degree_(degree),
      knots_(std::move(knots)),
      points_(std::move(points)),
      weights_(std::move(weights)) {
  detail::validate_knot_vector(kWhere, "", degree_, static_cast<int>(points_.size()), knots_);
  detail::validate_points_and_weights(kWhere, points_, weights_, 0);
  if (weights_.empty()) weights_.assign(points_.size(), 1.0);
}

double NurbsCurve::u_min() const { return knots_[degree_]; }
double NurbsCurve::u_max() const { return knots_[points_.size()]; }

// A4.1: C(u) = sum N_i(u) w_i P_i / sum N_i(u) w_i, summed in homogeneous coordinates,
// relative to the first control point of the span (the rational basis sums to 1, so this
// changes nothing but the rounding, which then scales with the span, not with |P|).
Eigen::Vector3d NurbsCurve::point(double u) const {
  const int p = degree_;
  const int n = static_cast<int>(points_.size()) - 1;
  u = detail::clamp_parameter(u, u_min(), u_max());
  const int span = detail::find_span(n, p, u, knots_.data());
  detail::ScratchArray<double, detail::kInlineBasisCount> N(p + 1);
  detail::basis_functions(span, u, p, knots_.data(), N.data());

  const Eigen::Vector3d& origin = points_[span - p];
  Eigen::Vector3d weighted_point = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (int j = 0; j <= p; ++j) {
    const int i = span - p + j;
    const double nw = N[j] * weights_[i];
    weighted_point += nw * (points_[i] - origin);
    weight += nw;
  }
  return origin + weighted_point / weight;
}

// A4.2: derivatives A^(k) of the weighted point and w^(k) of the weight (A3.2 applied to
// the homogeneous curve), then Eq. 4.8:
//   C^(k) = (A^(k) - sum_{i=1..k} C(k, i) w^(i) C^(k-i)) / w.
std::vector<Eigen::Vector3d> NurbsCurve::derivatives(double u, int order) const {
  if (order < 0) throw Error(kWhere, "derivative order " + std::to_string(order) + " < 0");
  const int p = degree_;
  const int n = static_cast<int>(points_.size()) - 1;
  u = detail::clamp_parameter(u, u_min(), u_max());
  const int span = detail::find_span(n, p, u, knots_.data());
  const int highest = std::min(order, p);  // homogeneous derivatives above p vanish
  const std::size_t width = p + 1;
  detail::ScratchArray<double, detail::kInlineBasisTable> ders((highest + 1) * width);
  detail::basis_function_derivatives(span, u, p, highest, knots_.data(), ders.data());

  // Relative to the span's first control point, as in point().
  const Eigen::Vector3d& origin = points_[span - p];
  std::vector<Eigen::Vector3d> weighted_ders(order + 1, Eigen::Vector3d::Zero());
  std::vector<double> weight_ders(order + 1, 0.0);
  for (int k = 0; k <= highest; ++k) {
    for (int j = 0; j <= p; ++j) {
      const int i = span - p + j;
      const double nw = ders[k * width + j] * weights_[i];
      weighted_ders[k] += nw * (points_[i] - origin);
      weight_ders[k] += nw;
    }
  }

  std::vector<Eigen::Vector3d> result(order + 1);
  for (int k = 0; k <= order; ++k) {
    Eigen::Vector3d v = weighted_ders[k];
    for (int i = 1; i <= k; ++i) v -= detail::binomial(k, i) * weight_ders[i] * result[k - i];
    result[k] = v / weight_ders[0];
  }
  result[0] += origin;  // the quotient rule above needs C relative to the origin
  return result;
}

}  // namespace tactile::geom
