#include "tactile/sense/madgwick.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/geom/quaternion.hpp"

namespace tactile::sense {
namespace {

const char* const kWhere = "Madgwick filter";

bool finite_quaternion(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && q.coeffs().squaredNorm() > 0.0;
}

// One sum is NaN or infinite exactly when one of its terms is (or when they overflow,
// which no sensor reading does): cheaper in the hot loop than nine tests.
void check_finite(const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc,
                  const Eigen::Vector3d& mag, double dt) {
  if (!std::isfinite(gyro.sum() + acc.sum() + mag.sum() + dt)) {
    throw InputError(kWhere, "gyroscope, accelerometer, magnetometer or dt is not finite");
  }
  if (!(dt > 0.0)) throw InputError(kWhere, "the sample period must be > 0");
}

// The gradient J^T F of Madgwick's objective for the gravity reference [0, 0, 1] (rows 1-3
// of F and J in MadgwickAHRS.m) at q = (w, x, y, z), for a unit acc `a`. Rows 1-3 of J are
// exact derivatives only for unit q; like the originals we use them as they are.
Eigen::Vector4d gravity_gradient(const Eigen::Quaterniond& q, const Eigen::Vector3d& a) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double f0 = 2.0 * (x * z - w * y) - a.x();
  const double f1 = 2.0 * (w * x + y * z) - a.y();
  const double f2 = 2.0 * (0.5 - x * x - y * y) - a.z();
  return {-2.0 * y * f0 + 2.0 * x * f1,  //
          2.0 * z * f0 + 2.0 * w * f1 - 4.0 * x * f2,
          -2.0 * w * f0 + 2.0 * z * f1 - 4.0 * y * f2,  //
          2.0 * x * f0 + 2.0 * y * f1};
}

// The magnetic rows 4-6 of J^T F for the Earth field [bx, 0, bz] and a unit mag `m`.
Eigen::Vector4d field_gradient(const Eigen::Quaterniond& q, const Eigen::Vector3d& m, double bx,
                               double bz) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double f3 = 2.0 * bx * (0.5 - y * y - z * z) + 2.0 * bz * (x * z - w * y) - m.x();
  const double f4 = 2.0 * bx * (x * y - w * z) + 2.0 * bz * (w * x + y * z) - m.y();
  const double f5 = 2.0 * bx * (w * y + x * z) + 2.0 * bz * (0.5 - x * x - y * y) - m.z();
  return {
      -2.0 * bz * y * f3 + (-2.0 * bx * z + 2.0 * bz * x) * f4 + 2.0 * bx * y * f5,
      2.0 * bz * z * f3 + (2.0 * bx * y + 2.0 * bz * w) * f4 + (2.0 * bx * z - 4.0 * bz * x) * f5,
      (-4.0 * bx * y - 2.0 * bz * w) * f3 + (2.0 * bx * x + 2.0 * bz * z) * f4 +
          (2.0 * bx * w - 4.0 * bz * y) * f5,
      (-4.0 * bx * z + 2.0 * bz * x) * f3 + (-2.0 * bx * w + 2.0 * bz * y) * f4 +
          2.0 * bx * x * f5};
}

// h = q [0, m] q* for any (also non-unit) q: |q|² times the rotated vector, as MATLAB's
// quaternProd gives it.
Eigen::Vector3d rotate_unnormalised(const Eigen::Quaterniond& q, const Eigen::Vector3d& m) {
  const Eigen::Vector3d u = q.vec();
  return (q.w() * q.w() - u.squaredNorm()) * m + 2.0 * u.dot(m) * u + 2.0 * q.w() * u.cross(m);
}

// The gradient step: ε_t of Eq 3.2 before the gain, J^T F / |J^T F|; zero when J^T F is.
Eigen::Vector4d normalised_step(const Eigen::Vector4d& gradient) {
  const double norm2 = gradient.squaredNorm();
  if (norm2 == 0.0) return Eigen::Vector4d::Zero();
  return gradient * (1.0 / std::sqrt(norm2));
}

}  // namespace

MadgwickFilter::MadgwickFilter(const MadgwickOptions& options, const Eigen::Quaterniond& q0)
    : options_(options) {
  if (!std::isfinite(options.beta) || options.beta < 0.0) {
    throw InputError(kWhere, "beta must be finite and >= 0");
  }
  if (!std::isfinite(options.sample_period) || !(options.sample_period > 0.0)) {
    throw InputError(kWhere, "the sample period must be finite and > 0");
  }
  set_orientation(q0);
}

void MadgwickFilter::set_orientation(const Eigen::Quaterniond& q) {
  if (!finite_quaternion(q)) {
    throw InputError(kWhere, "the initial quaternion must be finite and non-zero");
  }
  q_ = q;
}

// Eq 3.2: q_{t+1} = q_t + Δt (½ q_t ⊗ [0, ω_t] − β ε_t), then normalised.
void MadgwickFilter::integrate(const Eigen::Vector3d& gyro, const Eigen::Vector4d& step,
                               double dt) {
  const double w = q_.w(), x = q_.x(), y = q_.y(), z = q_.z();
  const double beta = options_.beta;
  // ½ q ⊗ [0, ω] written out, and the correction (step is ordered w, x, y, z).
  const double dw = 0.5 * (-x * gyro.x() - y * gyro.y() - z * gyro.z()) - beta * step[0];
  const double dx = 0.5 * (w * gyro.x() + y * gyro.z() - z * gyro.y()) - beta * step[1];
  const double dy = 0.5 * (w * gyro.y() - x * gyro.z() + z * gyro.x()) - beta * step[2];
  const double dz = 0.5 * (w * gyro.z() + x * gyro.y() - y * gyro.x()) - beta * step[3];
  Eigen::Quaterniond next(w + dw * dt, x + dx * dt, y + dy * dt, z + dz * dt);
  // One division and four products instead of four divisions (the hot loop's latency).
  next.coeffs() *= 1.0 / next.coeffs().norm();
  q_ = next;
}

void MadgwickFilter::imu_step(const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc,
                              double acc_norm2, double dt) {
  const Eigen::Vector3d a = acc * (1.0 / std::sqrt(acc_norm2));
  integrate(gyro, normalised_step(gravity_gradient(q_, a)), dt);
}

void MadgwickFilter::update_imu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc,
                                double dt) {
  check_finite(gyro, acc, Eigen::Vector3d::Zero(), dt);
  const double acc_norm2 = acc.squaredNorm();
  if (acc_norm2 == 0.0) {
    // MadgwickAHRS.m returns before touching q; MadgwickAHRS.c integrates the gyroscope.
    if (options_.variant == MadgwickVariant::XioC) integrate(gyro, Eigen::Vector4d::Zero(), dt);
    return;
  }
  imu_step(gyro, acc, acc_norm2, dt);
}

void MadgwickFilter::update_marg(const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc,
                                 const Eigen::Vector3d& mag, double dt) {
  check_finite(gyro, acc, mag, dt);
  const double acc_norm2 = acc.squaredNorm();
  const double mag_norm2 = mag.squaredNorm();
  const bool xio = options_.variant == MadgwickVariant::XioC;
  if (acc_norm2 == 0.0 || mag_norm2 == 0.0) {
    if (!xio) return;  // MadgwickAHRS.m: no update at all
    if (acc_norm2 == 0.0) {
      integrate(gyro, Eigen::Vector4d::Zero(), dt);  // C: gyroscope only
    } else {
      imu_step(gyro, acc, acc_norm2, dt);  // C: IMU update when mag is all zero
    }
    return;
  }
  const Eigen::Vector3d a = acc * (1.0 / std::sqrt(acc_norm2));
  const Eigen::Vector3d m = mag * (1.0 / std::sqrt(mag_norm2));
  // Earth's field from the current estimate, reduced to the x-z plane. x-io's C code puts
  // |h_xy| and h_z where MATLAB has 2·bx and 2·bz: half the field.
  const Eigen::Vector3d h = rotate_unnormalised(q_, m);
  const double scale = xio ? 0.5 : 1.0;
  const double bx = scale * std::sqrt(h.x() * h.x() + h.y() * h.y());
  const double bz = scale * h.z();
  const Eigen::Vector4d gradient = gravity_gradient(q_, a) + field_gradient(q_, m, bx, bz);
  integrate(gyro, normalised_step(gradient), dt);
}

Eigen::Quaterniond initial_orientation(const Eigen::Vector3d& acc) {
  if (!acc.allFinite() || acc.squaredNorm() == 0.0) {
    throw InputError(kWhere,
                     "the accelerometer sample for the start state must be finite "
                     "and non-zero");
  }
  return geom::accelerometer_quaternion(acc).conjugate();
}

Eigen::Quaterniond initial_orientation(const Eigen::Vector3d& acc, const Eigen::Vector3d& mag) {
  if (!acc.allFinite() || !mag.allFinite() || acc.squaredNorm() == 0.0) {
    throw InputError(kWhere,
                     "the accelerometer and magnetometer samples for the start state "
                     "must be finite, the accelerometer non-zero");
  }
  const Eigen::Vector3d up = acc.normalized();
  const Eigen::Vector3d horizontal = mag - mag.dot(up) * up;
  // Below this the field is (numerically) vertical and gives no heading.
  constexpr double kParallel = 1e-12;
  if (horizontal.norm() <= kParallel * mag.norm() || mag.squaredNorm() == 0.0) {
    throw InputError(kWhere,
                     "the magnetometer sample is zero or parallel to gravity: no "
                     "heading for the start state");
  }
  const Eigen::Vector3d north = horizontal.normalized();
  // Rows: the Earth axes in sensor coordinates, i.e. the sensor -> Earth rotation matrix.
  Eigen::Matrix3d sensor_to_earth;
  sensor_to_earth.row(0) = north;
  sensor_to_earth.row(1) = up.cross(north);
  sensor_to_earth.row(2) = up;
  return Eigen::Quaterniond(sensor_to_earth).normalized();
}

}  // namespace tactile::sense
