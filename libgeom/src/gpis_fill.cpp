// Contact-grid holes filled from a GPIS (gpis_fill.hpp).
#include "tactile/geom/gpis_fill.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kSearchStep = 1.0;      // mm, bracketing step along the plane normal
constexpr double kSearchRange = 1000.0;  // mm
constexpr int kBisections = 60;

}  // namespace

FilledGrid fill_grid_with_gpis(const std::vector<Contact>& contacts, const std::string& name,
                               const GpImplicitSurfaceOptions& options) {
  int rows = 0;
  int cols = 0;
  std::map<std::pair<int, int>, Contact> present;
  for (const Contact& c : contacts) {
    if (c.row < 0 || c.col < 0) throw InputError(name, "negative grid index");
    if (!present.emplace(std::make_pair(c.row, c.col), c).second) {
      throw InputError(name, "duplicate contact (row " + std::to_string(c.row) + ", col " +
                                 std::to_string(c.col) + ")");
    }
    rows = std::max(rows, c.row + 1);
    cols = std::max(cols, c.col + 1);
  }
  if (rows < 2 || cols < 2) throw InputError(name, "need at least 2 x 2 contacts");
  const GpImplicitSurface surface(contacts, options);
  // (u, v) = A [row, col, 1]^T by least squares.
  Eigen::MatrixXd X(static_cast<Eigen::Index>(contacts.size()), 3);
  Eigen::MatrixXd Y(static_cast<Eigen::Index>(contacts.size()), 2);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d d = contacts[i].position - surface.centroid();
    X.row(static_cast<Eigen::Index>(i)) << contacts[i].row, contacts[i].col, 1.0;
    Y.row(static_cast<Eigen::Index>(i)) << d.dot(surface.tangent_u()), d.dot(surface.tangent_v());
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < 3) throw InputError(name, "the contacts' grid indices do not span a plane");
  const Eigen::MatrixXd A = qr.solve(Y);  // 3 x 2

  FilledGrid out;
  std::vector<Contact> all;
  const Eigen::Vector3d& n = surface.plane_normal();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const auto found = present.find({r, c});
      if (found != present.end()) {
        all.push_back(found->second);
        continue;
      }
      const Eigen::Vector2d uv = (Eigen::RowVector3d(r, c, 1.0) * A).transpose();
      const Eigen::Vector3d base =
          surface.centroid() + uv.x() * surface.tangent_u() + uv.y() * surface.tangent_v();
      const auto f = [&](double t) { return surface.mean(base + t * n); };
      // Bracket a sign change, walking from the plane towards the surface.
      double a = 0.0;
      double fa = f(a);
      const double direction = fa > 0.0 ? -1.0 : 1.0;
      double b = a;
      double fb = fa;
      while ((fa > 0.0) == (fb > 0.0)) {
        a = b;
        fa = fb;
        b += direction * kSearchStep;
        if (std::abs(b) > kSearchRange) {
          throw InputError(name, "no surface found for the missing contact (row " +
                                     std::to_string(r) + ", col " + std::to_string(c) + ")");
        }
        fb = f(b);
      }
      for (int k = 0; k < kBisections; ++k) {
        const double m = 0.5 * (a + b);
        const double fm = f(m);
        if ((fm > 0.0) == (fa > 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      Contact filled;
      filled.position = base + 0.5 * (a + b) * n;
      Eigen::Vector3d gradient;
      surface.mean(filled.position, &gradient);
      filled.normal = gradient.norm() > 0.0 ? Eigen::Vector3d(gradient.normalized()) : n;
      filled.row = r;
      filled.col = c;
      all.push_back(filled);
      out.filled.emplace_back(r, c);
      out.sigma.push_back(surface.stddev(filled.position));
    }
  }
  out.grid = ContactGrid(rows, cols, std::move(all));
  return out;
}

}  // namespace tactile::geom
