#pragma once
// General NURBS surface: any degrees, knot vectors and positive weights (The NURBS Book
// A4.3, A4.4). Control points are stored u-major: P(i, j) = points[i * count_v + j],
// i along u (0..count_u-1), j along v. Points in mm. Parameters outside
// [u_min, u_max] x [v_min, v_max] are clamped; at an interior knot, derivatives are taken
// from the right. See doc/nurbs.md.
#include <Eigen/Core>
#include <vector>

namespace tactile::geom {

struct SurfaceDerivatives {
  Eigen::Vector3d S;   // S(u, v)
  Eigen::Vector3d Su;  // dS/du
  Eigen::Vector3d Sv;  // dS/dv
};

class NurbsSurface {
 public:
  // Throws InputError unless the same rules as NurbsCurve hold in each direction,
  // points.size() == count_u * count_v and weights is empty (all 1) or the same size. The
  // reason names the direction and index, e.g. "weight 6 (i = 1, j = 2) is 0, must be
  // finite and > 0".
  NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u, std::vector<double> knots_v,
               int count_u, int count_v, std::vector<Eigen::Vector3d> points,
               std::vector<double> weights = {});

  // A Bezier patch (clamped knots [0..0, 1..1]) of the given degrees:
  // (degree_u + 1) x (degree_v + 1) points, u-major. Throws like the constructor.
  static NurbsSurface bezier(int degree_u, int degree_v, std::vector<Eigen::Vector3d> points,
                             std::vector<double> weights = {});

  int degree_u() const { return degree_u_; }
  int degree_v() const { return degree_v_; }
  int count_u() const { return count_u_; }
  int count_v() const { return count_v_; }
  const std::vector<double>& knots_u() const { return knots_u_; }
  const std::vector<double>& knots_v() const { return knots_v_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<double>& weights() const { return weights_; }
  const Eigen::Vector3d& point_at(int i, int j) const { return points_[i * count_v_ + j]; }
  double weight_at(int i, int j) const { return weights_[i * count_v_ + j]; }
  double u_min() const;
  double u_max() const;
  double v_min() const;
  double v_max() const;

  // A4.3: S(u, v) in mm; NaN in gives NaN out. Allocation-free for degrees <= 7.
  Eigen::Vector3d point(double u, double v) const;
  // A4.4 (first order): S (mm), Su, Sv (mm per unit parameter). Allocation-free for
  // degrees <= 7; the fast path for tessellation and normals.
  SurfaceDerivatives derivatives(double u, double v) const;
  // A4.4, all mixed partials up to total order d: result[k][l] = d^{k+l}S / du^k dv^l for
  // k + l <= d, i.e. d + 1 rows, row k holding d + 1 - k entries (result[0][0] = S,
  // result[1][0] = Su, result[0][1] = Sv, result[1][1] = Suv, ...). Throws tactile::Error
  // when d < 0.
  std::vector<std::vector<Eigen::Vector3d>> derivatives(double u, double v, int d) const;
  // Unit normal (Su x Sv) / |Su x Sv| (orientation: u first, v second, as SISL's s1421);
  // the zero vector where the surface is degenerate, |Su x Sv| < 1e-14 (|Su|^2 + |Sv|^2)
  // (a collapsed edge or pole, or Su parallel to Sv), or where the evaluation gives NaN.
  Eigen::Vector3d normal(double u, double v) const;

 private:
  int degree_u_;
  int degree_v_;
  std::vector<double> knots_u_;
  std::vector<double> knots_v_;
  int count_u_;
  int count_v_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> weights_;
};

}  // namespace tactile::geom
