#include "tactile/geom/nurbs_surface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "bspline_kernels.hpp"
#include "nurbs_validation.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

const char* const kWhere = "NURBS surface";

// |Su x Sv| below this fraction of |Su|^2 + |Sv|^2 counts as a degenerate normal. The
// bound is scale-free (|Su x Sv| <= (|Su|^2 + |Sv|^2) / 2) and catches both a vanishing
// derivative (collapsed edge, pole) and parallel derivatives; 1e-14 is about 50 times the
// rounding noise of the ratio (of the order of eps = 2.2e-16).
constexpr double kDegenerateNormal = 1e-14;

// Mixed partials up to this total order use stack scratch only.
constexpr int kInlineDerivativeOrder = 3;
constexpr std::size_t kInlineDerivativeTable =
    (kInlineDerivativeOrder + 1) * (kInlineDerivativeOrder + 1);

// A linear combination of homogeneous control points P^w = (w P, w) (The NURBS Book
// Eq. 4.2), kept as its weighted-point part and its weight. Why not an Eigen::Vector4d per
// control point: GCC assembled it through the stack and stalled on store forwarding,
// which made point() three times slower.
//
// The points summed are taken relative to a local origin, the first control point of the
// span: the rational basis sums to 1, so S = origin + sum R_ij (P_ij - origin) and every
// derivative is the same with or without the origin. Why: far from the world origin
// (contacts are in the robot base frame, hundreds of mm out) the terms w P would be large
// and their cancellation in the quotient rule would leave rounding noise of the order of
// eps |P| in Su and Sv; relative to the span it is of the order of eps times the span's
// size, and a collapsed edge has Sv exactly 0.
struct HomogeneousSum {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double weight = 0.0;

  void add_control_point(double basis, const Eigen::Vector3d& p, double w) {
    const double basis_w = basis * w;
    point += basis_w * p;
    weight += basis_w;
  }
  void add(double basis, const HomogeneousSum& other) {
    point += basis * other.point;
    weight += basis * other.weight;
  }
  Eigen::Vector3d projected() const { return point / weight; }
};

// [0 x (degree + 1), 1 x (degree + 1)]: the Bezier knot vector.
std::vector<double> bezier_knots(int degree) {
  const std::size_t ends = static_cast<std::size_t>(std::max(degree + 1, 0));
  std::vector<double> knots(ends, 0.0);
  knots.resize(2 * ends, 1.0);
  return knots;
}

}  // namespace

NurbsSurface::NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u,
                           std::vector<double> knots_v, int count_u, int count_v,
                           std::vector<Eigen::Vector3d> points, std::vector<double> weights)
    : degree_u_(degree_u),
      degree_v_(degree_v),
      knots_u_(std::move(knots_u)),
      knots_v_(std::move(knots_v)),
      count_u_(count_u),
      count_v_(count_v),
      points_(std::move(points)),
      weights_(std::move(weights)) {
  detail::validate_knot_vector(kWhere, "u ", degree_u_, count_u_, knots_u_);
  detail::validate_knot_vector(kWhere, "v ", degree_v_, count_v_, knots_v_);
  const std::size_t expected = static_cast<std::size_t>(count_u_) * count_v_;
  if (points_.size() != expected) {
    throw InputError(kWhere, "expected " + std::to_string(expected) + " control points (" +
                                 std::to_string(count_u_) + " x " + std::to_string(count_v_) +
                                 ", u-major), got " + std::to_string(points_.size()));
  }
  detail::validate_points_and_weights(kWhere, points_, weights_, count_v_);
  if (weights_.empty()) weights_.assign(points_.size(), 1.0);
}

NurbsSurface NurbsSurface::bezier(int degree_u, int degree_v, std::vector<Eigen::Vector3d> points,
                                  std::vector<double> weights) {
  return NurbsSurface(degree_u, degree_v, bezier_knots(degree_u), bezier_knots(degree_v),
                      degree_u + 1, degree_v + 1, std::move(points), std::move(weights));
}

double NurbsSurface::u_min() const { return knots_u_[degree_u_]; }
double NurbsSurface::u_max() const { return knots_u_[count_u_]; }
double NurbsSurface::v_min() const { return knots_v_[degree_v_]; }
double NurbsSurface::v_max() const { return knots_v_[count_v_]; }

// A4.3: S(u, v) = sum_i sum_j N_i(u) N_j(v) P^w_ij, projected. The inner sum runs along v,
// the contiguous direction of the u-major storage.
Eigen::Vector3d NurbsSurface::point(double u, double v) const {
  const int p = degree_u_;
  const int q = degree_v_;
  u = detail::clamp_parameter(u, u_min(), u_max());
  v = detail::clamp_parameter(v, v_min(), v_max());
  const int span_u = detail::find_span(count_u_ - 1, p, u, knots_u_.data());
  const int span_v = detail::find_span(count_v_ - 1, q, v, knots_v_.data());
  detail::ScratchArray<double, detail::kInlineBasisCount> Nu(p + 1);
  detail::ScratchArray<double, detail::kInlineBasisCount> Nv(q + 1);
  detail::basis_functions(span_u, u, p, knots_u_.data(), Nu.data());
  detail::basis_functions(span_v, v, q, knots_v_.data(), Nv.data());

  const Eigen::Vector3d& origin = point_at(span_u - p, span_v - q);
  HomogeneousSum Sw;
  for (int a = 0; a <= p; ++a) {
    const std::size_t row = static_cast<std::size_t>(span_u - p + a) * count_v_ + (span_v - q);
    HomogeneousSum along_v;
    for (int b = 0; b <= q; ++b) {
      along_v.add_control_point(Nv[b], points_[row + b] - origin, weights_[row + b]);
    }
    Sw.add(Nu[a], along_v);
  }
  return origin + Sw.projected();
}

// A4.4 specialised to first order: the homogeneous S^w, S^w_u, S^w_v (A3.6, with the
// basis derivatives from Eq. 2.7 instead of the general A2.3), then
// Eq. 4.20: S_u = (A_u - w_u S) / w, S_v = (A_v - w_v S) / w.
SurfaceDerivatives NurbsSurface::derivatives(double u, double v) const {
  const int p = degree_u_;
  const int q = degree_v_;
  u = detail::clamp_parameter(u, u_min(), u_max());
  v = detail::clamp_parameter(v, v_min(), v_max());
  const int span_u = detail::find_span(count_u_ - 1, p, u, knots_u_.data());
  const int span_v = detail::find_span(count_v_ - 1, q, v, knots_v_.data());
  detail::ScratchArray<double, detail::kInlineBasisCount> Nu(p + 1);
  detail::ScratchArray<double, detail::kInlineBasisCount> dNu(p + 1);
  detail::ScratchArray<double, detail::kInlineBasisCount> Nv(q + 1);
  detail::ScratchArray<double, detail::kInlineBasisCount> dNv(q + 1);
  detail::basis_functions_and_first_derivatives(span_u, u, p, knots_u_.data(), Nu.data(),
                                                dNu.data());
  detail::basis_functions_and_first_derivatives(span_v, v, q, knots_v_.data(), Nv.data(),
                                                dNv.data());

  const Eigen::Vector3d& origin = point_at(span_u - p, span_v - q);
  HomogeneousSum A;
  HomogeneousSum Au;
  HomogeneousSum Av;
  for (int a = 0; a <= p; ++a) {
    const std::size_t row = static_cast<std::size_t>(span_u - p + a) * count_v_ + (span_v - q);
    HomogeneousSum along_v;
    HomogeneousSum along_v_dv;
    for (int b = 0; b <= q; ++b) {
      const Eigen::Vector3d local = points_[row + b] - origin;
      along_v.add_control_point(Nv[b], local, weights_[row + b]);
      along_v_dv.add_control_point(dNv[b], local, weights_[row + b]);
    }
    A.add(Nu[a], along_v);
    Au.add(dNu[a], along_v);
    Av.add(Nu[a], along_v_dv);
  }
  SurfaceDerivatives result;
  const Eigen::Vector3d local_S = A.projected();
  result.S = origin + local_S;
  result.Su = (Au.point - Au.weight * local_S) / A.weight;
  result.Sv = (Av.point - Av.weight * local_S) / A.weight;
  return result;
}

// A4.4 (SKL): homogeneous partials A_kl, w_kl for k + l <= d (A3.6), then Eq. 4.20:
//   S_kl = (A_kl - sum_{j=1..l} C(l,j) w_0j S_k,l-j
//                - sum_{i=1..k} C(k,i) w_i0 S_k-i,l
//                - sum_{i=1..k} C(k,i) sum_{j=1..l} C(l,j) w_ij S_k-i,l-j) / w_00.
std::vector<std::vector<Eigen::Vector3d>> NurbsSurface::derivatives(double u, double v,
                                                                    int d) const {
  if (d < 0) throw Error(kWhere, "derivative order " + std::to_string(d) + " < 0");
  const int p = degree_u_;
  const int q = degree_v_;
  u = detail::clamp_parameter(u, u_min(), u_max());
  v = detail::clamp_parameter(v, v_min(), v_max());
  const int span_u = detail::find_span(count_u_ - 1, p, u, knots_u_.data());
  const int span_v = detail::find_span(count_v_ - 1, q, v, knots_v_.data());
  const int du = std::min(d, p);  // homogeneous partials above the degree vanish
  const int dv = std::min(d, q);
  const std::size_t width_u = p + 1;
  const std::size_t width_v = q + 1;
  detail::ScratchArray<double, detail::kInlineBasisTable> Nu((du + 1) * width_u);
  detail::ScratchArray<double, detail::kInlineBasisTable> Nv((dv + 1) * width_v);
  detail::basis_function_derivatives(span_u, u, p, du, knots_u_.data(), Nu.data());
  detail::basis_function_derivatives(span_v, v, q, dv, knots_v_.data(), Nv.data());

  // Aw[k * (d + 1) + l] = d^{k+l} S^w / du^k dv^l, zero where k > du or l > dv.
  const std::size_t side = d + 1;
  const Eigen::Vector3d& origin = point_at(span_u - p, span_v - q);
  detail::ScratchArray<HomogeneousSum, kInlineDerivativeTable> Aw(side * side);
  std::fill(Aw.data(), Aw.data() + side * side, HomogeneousSum());
  detail::ScratchArray<HomogeneousSum, detail::kInlineBasisCount> along_v(dv + 1);
  for (int a = 0; a <= p; ++a) {
    const std::size_t row = static_cast<std::size_t>(span_u - p + a) * count_v_ + (span_v - q);
    for (int l = 0; l <= dv; ++l) along_v[l] = HomogeneousSum();
    for (int b = 0; b <= q; ++b) {
      for (int l = 0; l <= dv; ++l) {
        along_v[l].add_control_point(Nv[l * width_v + b], points_[row + b] - origin,
                                     weights_[row + b]);
      }
    }
    for (int k = 0; k <= du; ++k) {
      const double nu = Nu[k * width_u + a];
      for (int l = 0; l <= std::min(d - k, dv); ++l) Aw[k * side + l].add(nu, along_v[l]);
    }
  }

  auto weight = [&](int k, int l) { return Aw[k * side + l].weight; };
  std::vector<std::vector<Eigen::Vector3d>> S(side);
  for (int k = 0; k <= d; ++k) {
    S[k].resize(side - k);
    for (int l = 0; l <= d - k; ++l) {
      Eigen::Vector3d value = Aw[k * side + l].point;
      for (int j = 1; j <= l; ++j) value -= detail::binomial(l, j) * weight(0, j) * S[k][l - j];
      for (int i = 1; i <= k; ++i) {
        value -= detail::binomial(k, i) * weight(i, 0) * S[k - i][l];
        Eigen::Vector3d mixed = Eigen::Vector3d::Zero();
        for (int j = 1; j <= l; ++j) {
          mixed += detail::binomial(l, j) * weight(i, j) * S[k - i][l - j];
        }
        value -= detail::binomial(k, i) * mixed;
      }
      S[k][l] = value / weight(0, 0);
    }
  }
  S[0][0] += origin;  // the quotient rule above needs S_00 relative to the origin
  return S;
}

Eigen::Vector3d NurbsSurface::normal(double u, double v) const {
  const SurfaceDerivatives D = derivatives(u, v);
  const Eigen::Vector3d n = D.Su.cross(D.Sv);
  const double length = n.norm();
  // Written as !(a > b) so that NaN derivatives also give the zero vector.
  if (!(length > kDegenerateNormal * (D.Su.squaredNorm() + D.Sv.squaredNorm()))) {
    return Eigen::Vector3d::Zero();
  }
  return n / length;
}

}  // namespace tactile::geom
