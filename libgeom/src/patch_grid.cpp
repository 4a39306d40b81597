#include "tactile/geom/patch_grid.hpp"

#include <Eigen/Geometry>

#include "patch_nets.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

void validate(const ContactGrid& grid) {
  for (const Contact& c : grid.contacts()) {
    if (!c.position.allFinite() || !c.normal.allFinite() || !(c.normal.norm() > 0.0)) {
      throw InputError("contact grid", "contact (" + std::to_string(c.row) + ", " +
                                           std::to_string(c.col) +
                                           ") has a non-finite position or a zero normal");
    }
  }
}

// Do the grid's row and column directions (in that order) turn the way the normals point?
// Summed over cells, so that a few bad contacts cannot decide it.
bool rows_then_cols_agree_with_normals(const ContactGrid& grid) {
  double agreement = 0.0;
  for (int r = 0; r + 1 < grid.rows(); ++r) {
    for (int c = 0; c + 1 < grid.cols(); ++c) {
      const Eigen::Vector3d& p = grid.at(r, c).position;
      const Eigen::Vector3d along_rows = grid.at(r + 1, c).position - p;
      const Eigen::Vector3d along_cols = grid.at(r, c + 1).position - p;
      const Eigen::Vector3d mean_normal = grid.at(r, c).normal + grid.at(r + 1, c).normal +
                                          grid.at(r, c + 1).normal + grid.at(r + 1, c + 1).normal;
      agreement += along_rows.cross(along_cols).dot(mean_normal);
    }
  }
  return agreement >= 0.0;
}

// An a-major net of side k becomes a NurbsSurface with u along a, or along b when swapped.
NurbsSurface to_patch(const detail::ControlNet& net, int degree, bool swapped) {
  const int side = degree + 1;
  std::vector<Eigen::Vector3d> points(net.size());
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      points[swapped ? j * side + i : i * side + j] = net[i * side + j];
    }
  }
  return NurbsSurface::bezier(degree, degree, std::move(points));
}

}  // namespace

PatchMethod parse_patch_method(const std::string& name, const std::string& where) {
  for (PatchMethod m : {PatchMethod::Hermite, PatchMethod::Thesis, PatchMethod::Coons}) {
    if (name == to_string(m)) return m;
  }
  throw InputError(where, "unknown patch method '" + name + "' (valid: hermite, thesis, coons)");
}

std::vector<std::string> patch_method_names() { return {"hermite", "thesis", "coons"}; }

const char* to_string(PatchMethod method) {
  switch (method) {
    case PatchMethod::Thesis:
      return "thesis";
    case PatchMethod::Coons:
      return "coons";
    case PatchMethod::Hermite:
      return "hermite";
  }
  return "unknown";
}

PatchGrid::PatchGrid(const ContactGrid& contacts, const PatchGridOptions& options)
    : rows_(contacts.rows() - 1), cols_(contacts.cols() - 1), method_(options.method) {
  validate(contacts);
  uv_swapped_ = !rows_then_cols_agree_with_normals(contacts);
  std::vector<detail::ControlNet> nets;
  int degree = 2;
  switch (method_) {
    case PatchMethod::Thesis:
    case PatchMethod::Coons:
      nets = detail::quadratic_nets(contacts, method_ == PatchMethod::Coons, options.control_points,
                                    report_);
      break;
    case PatchMethod::Hermite:
      nets = detail::hermite_nets(contacts);
      degree = 3;
      break;
  }
  patches_.reserve(nets.size());
  for (const detail::ControlNet& net : nets) patches_.push_back(to_patch(net, degree, uv_swapped_));
}

Eigen::Vector3d PatchGrid::point(int r, int c, double a, double b) const {
  return uv_swapped_ ? patch(r, c).point(b, a) : patch(r, c).point(a, b);
}

PatchGrid::Sample PatchGrid::sample(int r, int c, double a, double b) const {
  const SurfaceDerivatives d =
      uv_swapped_ ? patch(r, c).derivatives(b, a) : patch(r, c).derivatives(a, b);
  const Eigen::Vector3d n = d.Su.cross(d.Sv);
  const double length = n.norm();
  return {d.S, length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero()};
}

Eigen::Vector3d PatchGrid::normal(int r, int c, double a, double b) const {
  return uv_swapped_ ? patch(r, c).normal(b, a) : patch(r, c).normal(a, b);
}

}  // namespace tactile::geom
