// C1 bicubic Hermite patches from contact positions and normals (the default method).
//
// Grid parameters: contact (r, c) sits at (a, b) = (r, c). At each contact we need
// S_a, S_b (tangents along the rows and the columns) and the twist S_ab.
//  - Direction of S_a: the chord to the neighbours along the rows (central where both
//    exist, one-sided at the border) projected onto the measured tangent plane.
//  - Length of S_a: the chord length per cell times the arc-to-chord ratio of a circular
//    arc whose end normals turn by the same angle, (theta/2) / sin(theta/2). This makes
//    circles (and so spheres and cylinders probed along their principal directions)
//    nearly exact instead of flattened.
//  - Twist: central differences of S_a along the columns and of S_b along the rows,
//    averaged (one-sided at borders).
// The Bezier net of cell (r, c) follows from the Hermite data at its four corners;
// neighbouring cells use the same data at common contacts, hence C1 continuity.
#include <Eigen/Geometry>
#include <cmath>

#include "patch_nets.hpp"

namespace tactile::geom::detail {
namespace {

struct HermiteData {
  Eigen::Vector3d along_rows;  // S_a
  Eigen::Vector3d along_cols;  // S_b
  Eigen::Vector3d twist;       // S_ab
};

// Arc length over chord length for a circular arc whose end normals differ by theta.
double arc_over_chord(const Eigen::Vector3d& n0, const Eigen::Vector3d& n1) {
  const double half = 0.5 * std::atan2(n0.cross(n1).norm(), n0.dot(n1));
  return half < 1e-8 ? 1.0 : half / std::sin(half);
}

// Tangent at `here` (normal n) from the chord between neighbours `before` and `after`
// (which may be `here` itself at a border), spanning `cells` grid steps.
Eigen::Vector3d tangent(const Contact& before, const Contact& after, const Eigen::Vector3d& n,
                        double cells) {
  const Eigen::Vector3d chord = (after.position - before.position) / cells;
  Eigen::Vector3d in_plane = chord - chord.dot(n) * n;
  const double length = in_plane.norm();
  // A chord along the normal has no direction in the tangent plane: keep the chord.
  if (!(length > 1e-12 * chord.norm())) return chord;
  in_plane *= chord.norm() * arc_over_chord(before.normal, after.normal) / length;
  return in_plane;
}

// Neighbours of index i in [0, count): (before, after, number of steps between them).
struct Stencil {
  int before;
  int after;
  double cells;
};
Stencil stencil(int i, int count) {
  const int before = std::max(i - 1, 0);
  const int after = std::min(i + 1, count - 1);
  return {before, after, static_cast<double>(after - before)};
}

std::vector<HermiteData> hermite_data(const ContactGrid& grid) {
  const int m = grid.rows();
  const int n = grid.cols();
  std::vector<HermiteData> data(m * n);
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < n; ++c) {
      const Eigen::Vector3d& normal = grid.at(r, c).normal;
      const Stencil sr = stencil(r, m);
      const Stencil sc = stencil(c, n);
      data[r * n + c].along_rows =
          tangent(grid.at(sr.before, c), grid.at(sr.after, c), normal, sr.cells);
      data[r * n + c].along_cols =
          tangent(grid.at(r, sc.before), grid.at(r, sc.after), normal, sc.cells);
    }
  }
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < n; ++c) {
      const Stencil sr = stencil(r, m);
      const Stencil sc = stencil(c, n);
      const Eigen::Vector3d d_cols_d_rows =
          (data[sr.after * n + c].along_cols - data[sr.before * n + c].along_cols) / sr.cells;
      const Eigen::Vector3d d_rows_d_cols =
          (data[r * n + sc.after].along_rows - data[r * n + sc.before].along_rows) / sc.cells;
      data[r * n + c].twist = 0.5 * (d_cols_d_rows + d_rows_d_cols);
    }
  }
  return data;
}

}  // namespace

std::vector<ControlNet> hermite_nets(const ContactGrid& grid) {
  const int m = grid.rows();
  const int n = grid.cols();
  const std::vector<HermiteData> data = hermite_data(grid);
  std::vector<ControlNet> nets;
  nets.reserve((m - 1) * (n - 1));
  for (int r = 0; r + 1 < m; ++r) {
    for (int c = 0; c + 1 < n; ++c) {
      ControlNet q(16);
      // Corner k = (i, j) in {0, 1}^2 maps to Bezier index (3i, 3j); the inner points step
      // a third of a tangent inwards (sign s = +1 at i = 0, -1 at i = 1).
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          const int contact = (r + i) * n + (c + j);
          const Eigen::Vector3d& p = grid.at(r + i, c + j).position;
          const HermiteData& h = data[contact];
          const double si = i == 0 ? 1.0 : -1.0;
          const double sj = j == 0 ? 1.0 : -1.0;
          const int bi = 3 * i;
          const int bj = 3 * j;
          const int ii = bi + (i == 0 ? 1 : -1);
          const int jj = bj + (j == 0 ? 1 : -1);
          q[bi * 4 + bj] = p;
          q[ii * 4 + bj] = p + si * h.along_rows / 3.0;
          q[bi * 4 + jj] = p + sj * h.along_cols / 3.0;
          q[ii * 4 + jj] =
              p + si * h.along_rows / 3.0 + sj * h.along_cols / 3.0 + si * sj * h.twist / 9.0;
        }
      }
      nets.push_back(std::move(q));
    }
  }
  return nets;
}

}  // namespace tactile::geom::detail
