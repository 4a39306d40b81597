#include "tactile/geom/control_point.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

Eigen::Vector3d unit_normal(const Eigen::Vector3d& n) {
  const double len = n.norm();
  if (!(len > 0.0)) throw InputError("control point", "contact normal has zero length");
  return n / len;
}

// Orthogonal projection of point q onto the plane through `origin` with unit normal `n`.
Eigen::Vector3d project_on_plane(const Eigen::Vector3d& q, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& n) {
  return q - (q - origin).dot(n) * n;
}

// Algorithm 1 in closed form. Returns true when it applied.
bool correct_control_point(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                           Eigen::Vector3d& cp) {
  const bool p1_farther = (cp - p1).norm() >= (cp - p2).norm();
  const Eigen::Vector3d aux = (p1_farther ? p1 : p2) - cp;
  const Eigen::Vector3d chord = p2 - p1;
  if (aux.norm() < chord.norm()) return false;
  // cp + t aux on the bisector plane (x - (p1 + p2) / 2) . chord = 0. aux . chord cannot
  // vanish here: at t = 0 the far contact is at least |chord| away, at t = 1 cp sits on it,
  // so the line crosses the bisector once, for t in [0, 1].
  const double along = aux.dot(chord);
  if (along == 0.0) return false;
  const double t = (0.5 * (p1 + p2) - cp).dot(chord) / along;
  cp += t * aux;
  return true;
}

}  // namespace

ControlPointResult control_point(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1_in,
                                 const Eigen::Vector3d& p2, const Eigen::Vector3d& n2_in,
                                 const ControlPointOptions& options) {
  if (!finite(p1) || !finite(p2) || !finite(n1_in) || !finite(n2_in)) {
    throw InputError("control point", "non-finite contact position or normal");
  }
  const Eigen::Vector3d n1 = unit_normal(n1_in);
  const Eigen::Vector3d n2 = unit_normal(n2_in);
  const Eigen::Vector3d midpoint = 0.5 * (p1 + p2);
  ControlPointResult result{midpoint};

  if ((p2 - p1).norm() <= options.coincident_tolerance) {
    result.point = p1;
    result.kind = ControlPointCase::CoincidentContacts;
    return result;
  }
  if (n1.dot(n2) <= 0.0) {
    result.kind = ControlPointCase::OpposingNormals;
    return result;
  }

  // Eq 4.15-4.16.
  const Eigen::Vector3d p2_on_plane1 = project_on_plane(p2, p1, n1);
  const Eigen::Vector3d p1_on_plane2 = project_on_plane(p1, p2, n2);
  const Eigen::Vector3d l1 = p2_on_plane1 - p1;
  const Eigen::Vector3d l2 = p1_on_plane2 - p2;

  // Eq 4.17 as the 2 x 2 normal equations of min |(p1 + t1 l1) - (p2 + t2 l2)|^2.
  const double a = l1.dot(l1);
  const double b = l1.dot(l2);
  const double c = l2.dot(l2);
  const Eigen::Vector3d w = p1 - p2;
  const double d = l1.dot(w);
  const double e = l2.dot(w);
  const double det = a * c - b * b;
  if (det <= options.parallel_tolerance * a * c) {
    result.kind = ControlPointCase::ParallelPlanes;
    return result;
  }
  const double t1 = (b * e - c * d) / det;
  const double t2 = (a * e - b * d) / det;
  const Eigen::Vector3d m = p1 + t1 * l1;
  const Eigen::Vector3d n = p2 + t2 * l2;
  Eigen::Vector3d cp = 0.5 * (m + n);

  // Projection onto the vertical plane through p1 and p2.
  const Eigen::Vector3d vertical = options.vertical.normalized();
  const Eigen::Vector3d chord = p2 - p1;
  const Eigen::Vector3d plane_normal = chord.cross(vertical);
  if (plane_normal.norm() > 1e-9 * chord.norm()) {
    cp = project_on_plane(cp, p1, plane_normal.normalized());
    result.projected = true;
  }

  result.corrected = correct_control_point(p1, p2, cp);
  result.point = cp;
  return result;
}

const char* to_string(ControlPointCase kind) {
  switch (kind) {
    case ControlPointCase::Regular:
      return "regular";
    case ControlPointCase::ParallelPlanes:
      return "parallel_planes";
    case ControlPointCase::CoincidentContacts:
      return "coincident_contacts";
    case ControlPointCase::OpposingNormals:
      return "opposing_normals";
  }
  return "unknown";
}

}  // namespace tactile::geom
