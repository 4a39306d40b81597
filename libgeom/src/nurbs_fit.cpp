// Least-squares B-spline surface through a grid of samples (nurbs_fit.hpp).
#include "tactile/geom/nurbs_fit.hpp"

#include <Eigen/QR>
#include <cmath>
#include <string>

#include "tactile/geom/bspline_basis.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Clamped uniform knots for `count` control points of degree p on [0, 1].
std::vector<double> clamped_uniform_knots(int count, int p) {
  std::vector<double> knots;
  const int spans = count - p;
  for (int i = 0; i <= p; ++i) knots.push_back(0.0);
  for (int i = 1; i < spans; ++i) knots.push_back(static_cast<double>(i) / spans);
  for (int i = 0; i <= p; ++i) knots.push_back(1.0);
  return knots;
}

// A(r, i) = N_i(r / (samples - 1)).
Eigen::MatrixXd collocation(int samples, int count, int p, const std::vector<double>& knots) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(samples, count);
  for (int r = 0; r < samples; ++r) {
    const double u = static_cast<double>(r) / (samples - 1);
    const int span = find_span(count - 1, p, u, knots);
    const std::vector<double> N = basis_functions(span, u, p, knots);
    for (int q = 0; q <= p; ++q) A(r, span - p + q) = N[q];
  }
  return A;
}

}  // namespace

SurfaceFit fit_bspline_surface(const std::vector<Eigen::Vector3d>& points, int rows, int cols,
                               const SurfaceFitOptions& options) {
  const char* where = "NURBS fit";
  if (rows < 2 || cols < 2) throw InputError(where, "need at least 2 x 2 samples");
  if (points.size() != static_cast<std::size_t>(rows) * cols) {
    throw InputError(where, std::to_string(points.size()) + " points for a " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " grid");
  }
  const int p = options.degree;
  if (p < 1) throw InputError(where, "degree must be >= 1");
  if (options.count_u < p + 1 || options.count_v < p + 1) {
    throw InputError(where, "need at least degree + 1 control points each way");
  }
  if (options.count_u > rows || options.count_v > cols) {
    throw InputError(where, "more control points than samples along a direction");
  }
  for (const Eigen::Vector3d& q : points) {
    if (!q.allFinite()) throw InputError(where, "a sample point is not finite");
  }
  const std::vector<double> knots_u = clamped_uniform_knots(options.count_u, p);
  const std::vector<double> knots_v = clamped_uniform_knots(options.count_v, p);
  const Eigen::MatrixXd A = collocation(rows, options.count_u, p, knots_u);
  const Eigen::MatrixXd B = collocation(cols, options.count_v, p, knots_v);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_a(A);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_b(B);
  std::vector<Eigen::Vector3d> control(static_cast<std::size_t>(options.count_u) * options.count_v);
  for (int c = 0; c < 3; ++c) {
    Eigen::MatrixXd Q(rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int s = 0; s < cols; ++s) Q(r, s) = points[static_cast<std::size_t>(r) * cols + s][c];
    }
    const Eigen::MatrixXd X = qr_a.solve(Q);                          // count_u x cols
    const Eigen::MatrixXd P = qr_b.solve(X.transpose()).transpose();  // count_u x count_v
    for (int i = 0; i < options.count_u; ++i) {
      for (int j = 0; j < options.count_v; ++j) {
        control[static_cast<std::size_t>(i) * options.count_v + j][c] = P(i, j);
      }
    }
  }
  SurfaceFit fit{
      NurbsSurface(p, p, knots_u, knots_v, options.count_u, options.count_v, std::move(control)),
      0.0, 0.0};
  double sum = 0.0;
  for (int r = 0; r < rows; ++r) {
    for (int s = 0; s < cols; ++s) {
      const Eigen::Vector3d S = fit.surface.point(static_cast<double>(r) / (rows - 1),
                                                  static_cast<double>(s) / (cols - 1));
      const double e = (S - points[static_cast<std::size_t>(r) * cols + s]).norm();
      fit.max_error = std::max(fit.max_error, e);
      sum += e * e;
    }
  }
  fit.rms_error = std::sqrt(sum / (static_cast<double>(rows) * cols));
  return fit;
}

}  // namespace tactile::geom
