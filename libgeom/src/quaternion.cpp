#include "tactile/geom/quaternion.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

Eigen::Vector3d unit_or_throw(const Eigen::Vector3d& v, const char* what) {
  const double norm = v.norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    throw InputError("quaternion", std::string(what) + " must be finite and non-zero");
  }
  return v / norm;
}

}  // namespace

Eigen::Quaterniond quaternion_from_axis_angle(const Eigen::Vector3d& axis, double angle) {
  if (!std::isfinite(angle)) throw InputError("quaternion", "angle must be finite");
  const Eigen::Vector3d u = unit_or_throw(axis, "rotation axis");
  const double s = std::sin(angle / 2.0);
  return Eigen::Quaterniond(std::cos(angle / 2.0), u.x() * s, u.y() * s, u.z() * s);
}

Eigen::Quaterniond rotation_between(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = unit_or_throw(from, "'from' direction");
  const Eigen::Vector3d b = unit_or_throw(to, "'to' direction");
  const Eigen::Vector3d axis = a.cross(b);
  const double w = 1.0 + a.dot(b);
  // Below this the half-way quaternion has lost all its digits to cancellation.
  constexpr double kAntiparallel = 1e-15;
  if (w <= kAntiparallel) {
    const Eigen::Vector3d reference =
        std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d perpendicular = (reference - reference.dot(a) * a).normalized();
    return Eigen::Quaterniond(0.0, perpendicular.x(), perpendicular.y(), perpendicular.z());
  }
  return Eigen::Quaterniond(w, axis.x(), axis.y(), axis.z()).normalized();  // Eq 4.4
}

Eigen::Quaterniond accelerometer_quaternion(const Eigen::Vector3d& acceleration) {
  return rotation_between(Eigen::Vector3d::UnitZ(), acceleration);
}

Eigen::Quaterniond yaw_quaternion(double yaw) {
  if (!std::isfinite(yaw)) throw InputError("quaternion", "yaw must be finite");
  return Eigen::Quaterniond(std::cos(yaw / 2.0), 0.0, 0.0, std::sin(yaw / 2.0));
}

Eigen::Quaterniond compose_with_yaw(double yaw, const Eigen::Quaterniond& accelerometer_q) {
  return yaw_quaternion(yaw) * accelerometer_q;
}

Eigen::Vector3d rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& v) {
  const Eigen::Quaterniond p(0.0, v.x(), v.y(), v.z());
  return (q * p * q.conjugate()).vec();
}

}  // namespace tactile::geom
