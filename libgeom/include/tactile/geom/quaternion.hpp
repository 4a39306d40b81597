#pragma once
// Orientation quaternions of the thesis (Section 4.1.1, Eqs 4.1-4.6). Stored as
// Eigen::Quaterniond, i.e. (w, x, y, z); Hamilton convention, q (x) v (x) q* rotates v.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tactile::geom {

// Eq 4.1: rotation by `angle` (rad) about `axis` (any non-zero length; normalised here).
// Throws InputError for a zero or non-finite axis or a non-finite angle.
Eigen::Quaterniond quaternion_from_axis_angle(const Eigen::Vector3d& axis, double angle);

// Eq 4.3-4.4: the shortest rotation taking direction `from` to direction `to` (both
// normalised here), built as [from x to, 1 + from . to] and normalised (the "half-way"
// quaternion, which avoids trigonometry). When from and to are antiparallel that
// quaternion vanishes; the result is then the half-turn about the axis perpendicular to
// `from` that is closest to the x axis (or y when `from` is along x), a documented,
// deterministic choice. Throws InputError for zero or non-finite input.
Eigen::Quaterniond rotation_between(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// Eq 4.2: orientation of the sensor from its accelerometer: the rotation from the base
// frame's gravity reaction g = [0, 0, 1] to the normalised measured acceleration.
Eigen::Quaterniond accelerometer_quaternion(const Eigen::Vector3d& acceleration);

// Eq 4.5: rotation by `yaw` (rad) about the base z axis.
Eigen::Quaterniond yaw_quaternion(double yaw);

// Eq 4.6: q_final = q_rot (x) q_g^as, the accelerometer orientation composed with the base
// yaw of the arm.
Eigen::Quaterniond compose_with_yaw(double yaw, const Eigen::Quaterniond& accelerometer_q);

// Rotates v by the unit quaternion q: q (x) [0, v] (x) q* (as used by Eqs 4.7-4.12).
Eigen::Vector3d rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& v);

}  // namespace tactile::geom
