// Thesis (Figure 4.7) and Coons-centre biquadratic control nets.
#include "patch_nets.hpp"

namespace tactile::geom::detail {
namespace {

void count(const ControlPointResult& cp, PatchGridReport& report) {
  ++report.control_points;
  switch (cp.kind) {
    case ControlPointCase::Regular:
      ++report.regular;
      break;
    case ControlPointCase::ParallelPlanes:
      ++report.parallel_planes;
      break;
    case ControlPointCase::CoincidentContacts:
      ++report.coincident_contacts;
      break;
    case ControlPointCase::OpposingNormals:
      ++report.opposing_normals;
      break;
  }
  if (cp.corrected) ++report.corrected;
  if (cp.kind == ControlPointCase::Regular && !cp.projected) ++report.unprojected;
}

}  // namespace

std::vector<ControlNet> quadratic_nets(const ContactGrid& grid, bool coons_centre,
                                       const ControlPointOptions& options,
                                       PatchGridReport& report) {
  const int m = grid.rows();
  const int n = grid.cols();
  // Each grid edge's control point is computed once and shared by the two patches beside
  // it, so their common boundary curve is the same curve (watertightness).
  const auto edge_point = [&](const Contact& a, const Contact& b) {
    const ControlPointResult cp =
        control_point(a.position, a.normal, b.position, b.normal, options);
    count(cp, report);
    return cp.point;
  };
  std::vector<Eigen::Vector3d> along_rows((m - 1) * n);  // between (r, c) and (r + 1, c)
  std::vector<Eigen::Vector3d> along_cols(m * (n - 1));  // between (r, c) and (r, c + 1)
  for (int r = 0; r + 1 < m; ++r) {
    for (int c = 0; c < n; ++c)
      along_rows[r * n + c] = edge_point(grid.at(r, c), grid.at(r + 1, c));
  }
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c + 1 < n; ++c) {
      along_cols[r * (n - 1) + c] = edge_point(grid.at(r, c), grid.at(r, c + 1));
    }
  }

  std::vector<ControlNet> nets;
  nets.reserve((m - 1) * (n - 1));
  for (int r = 0; r + 1 < m; ++r) {
    for (int c = 0; c + 1 < n; ++c) {
      ControlNet q(9);
      q[0] = grid.at(r, c).position;
      q[2] = grid.at(r, c + 1).position;
      q[6] = grid.at(r + 1, c).position;
      q[8] = grid.at(r + 1, c + 1).position;
      q[1] = along_cols[r * (n - 1) + c];
      q[7] = along_cols[(r + 1) * (n - 1) + c];
      q[3] = along_rows[r * n + c];
      q[5] = along_rows[r * n + c + 1];
      const Eigen::Vector3d edges = q[1] + q[3] + q[5] + q[7];
      const Eigen::Vector3d corners = q[0] + q[2] + q[6] + q[8];
      // Thesis: plain average of the edge points. Coons: the bilinearly blended interior,
      // which places the centre where the boundary curves imply it.
      q[4] = coons_centre ? Eigen::Vector3d(edges / 2.0 - corners / 4.0)
                          : Eigen::Vector3d(edges / 4.0);
      nets.push_back(std::move(q));
    }
  }
  return nets;
}

}  // namespace tactile::geom::detail
