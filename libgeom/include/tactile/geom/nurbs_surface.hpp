#pragma once
// General NURBS surface: any degrees, knot vectors and positive weights (The NURBS Book
// A4.3, A4.4). Control points are stored u-major: P(i, j) = points[i * count_v + j],
// i along u (0..count_u-1), j along v. Points in mm.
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
  // points.size() == count_u * count_v and weights is empty (all 1) or the same size.
  NurbsSurface(int degree_u, int degree_v, std::vector<double> knots_u,
               std::vector<double> knots_v, int count_u, int count_v,
               std::vector<Eigen::Vector3d> points, std::vector<double> weights = {});

  // A Bezier patch (clamped knots [0..0, 1..1]) of the given degrees:
  // (degree_u + 1) x (degree_v + 1) points, u-major.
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

  // A4.3: S(u, v).
  Eigen::Vector3d point(double u, double v) const;
  // A4.4 (first order): S, Su, Sv.
  SurfaceDerivatives derivatives(double u, double v) const;
  // A4.4, all mixed partials up to total order d: result[k][l] = d^{k+l}S / du^k dv^l.
  std::vector<std::vector<Eigen::Vector3d>> derivatives(double u, double v, int d) const;
  // (Su x Sv) / |Su x Sv|; zero vector where the surface is degenerate (|Su x Sv| ~ 0).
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
