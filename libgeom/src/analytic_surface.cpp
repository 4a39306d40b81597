#include "tactile/geom/analytic_surface.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::geom {
namespace {

double checked_sqrt(double value, const char* what) {
  if (value < 0.0) throw InputError(what, "grid point outside the surface's footprint");
  return std::sqrt(value);
}

// Tilts the unit vector n by `angle` about a horizontal axis at `azimuth`.
Eigen::Vector3d tilt(const Eigen::Vector3d& n, double angle, double azimuth) {
  const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
  return Eigen::AngleAxisd(angle, axis) * n;
}

}  // namespace

double SphereSurface::height(double x, double y) const {
  const double dx = x - centre_.x();
  const double dy = y - centre_.y();
  return centre_.z() + checked_sqrt(radius_ * radius_ - dx * dx - dy * dy, "sphere");
}

Eigen::Vector3d SphereSurface::normal(double x, double y) const {
  return (Eigen::Vector3d(x, y, height(x, y)) - centre_) / radius_;
}

double SphereSurface::distance(const Eigen::Vector3d& p) const {
  return std::abs((p - centre_).norm() - radius_);
}

double CylinderSurface::height(double x, double /*y*/) const {
  const double dx = x - axis_x_;
  return axis_z_ + checked_sqrt(radius_ * radius_ - dx * dx, "cylinder");
}

Eigen::Vector3d CylinderSurface::normal(double x, double y) const {
  return Eigen::Vector3d(x - axis_x_, 0.0, height(x, y) - axis_z_) / radius_;
}

double CylinderSurface::distance(const Eigen::Vector3d& p) const {
  return std::abs(std::hypot(p.x() - axis_x_, p.z() - axis_z_) - radius_);
}

double HeightFieldSurface::height(double x, double y) const { return field_.height(x, y); }

Eigen::Vector3d HeightFieldSurface::normal(double x, double y) const { return field_.normal(x, y); }

double HeightFieldSurface::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d g = field_.gradient(p.x(), p.y());
  return std::abs(p.z() - field_.height(p.x(), p.y())) / std::sqrt(1.0 + g.squaredNorm());
}

ContactGrid sample_contact_grid(const AnalyticSurface& surface, double x0, double y0,
                                double spacing, int rows, int cols, double normal_noise_rad,
                                unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> angle(0.0, normal_noise_rad > 0.0 ? normal_noise_rad : 1.0);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * M_PI);
  std::vector<Contact> contacts;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = x0 + c * spacing;
      const double y = y0 + r * spacing;
      Contact contact;
      contact.row = r;
      contact.col = c;
      contact.position = {x, y, surface.height(x, y)};
      contact.normal = surface.normal(x, y);
      if (normal_noise_rad > 0.0) {
        contact.normal = tilt(contact.normal, angle(rng), azimuth(rng));
      }
      contacts.push_back(contact);
    }
  }
  return ContactGrid(rows, cols, std::move(contacts));
}

ReconstructionError reconstruction_error(const PatchGrid& patches, const AnalyticSurface& truth,
                                         int k) {
  ReconstructionError error;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int r = 0; r < patches.rows(); ++r) {
    for (int c = 0; c < patches.cols(); ++c) {
      for (int i = 0; i < k; ++i) {
        for (int j = 0; j < k; ++j) {
          const double d = truth.distance(patches.point(r, c, static_cast<double>(i) / (k - 1),
                                                        static_cast<double>(j) / (k - 1)));
          sum += d;
          sum_sq += d * d;
          error.max = std::max(error.max, d);
          ++error.samples;
        }
      }
    }
  }
  error.mean = sum / error.samples;
  error.rms = std::sqrt(sum_sq / error.samples);
  return error;
}

}  // namespace tactile::geom
