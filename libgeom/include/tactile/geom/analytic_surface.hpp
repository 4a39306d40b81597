#pragma once
// Closed-form surfaces for validating reconstructions: exact contacts on a grid, and the
// distance of any point to the true surface.
#include <Eigen/Core>
#include <memory>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom {

// A surface seen from above: z = height(x, y) with an upward unit normal.
class AnalyticSurface {
 public:
  virtual ~AnalyticSurface() = default;
  virtual double height(double x, double y) const = 0;
  virtual Eigen::Vector3d normal(double x, double y) const = 0;
  // Unsigned distance of p to the surface (mm). Exact for spheres and cylinders; for
  // general height fields the first-order |z - f| / sqrt(1 + |grad f|^2), whose error is
  // of second order in the distance (negligible for the sub-millimetre errors measured).
  virtual double distance(const Eigen::Vector3d& p) const = 0;
};

// Upper half of the sphere |p - centre| = radius.
class SphereSurface : public AnalyticSurface {
 public:
  SphereSurface(Eigen::Vector3d centre, double radius) : centre_(centre), radius_(radius) {}
  double height(double x, double y) const override;
  Eigen::Vector3d normal(double x, double y) const override;
  double distance(const Eigen::Vector3d& p) const override;

 private:
  Eigen::Vector3d centre_;
  double radius_;
};

// Upper half of a cylinder with its axis parallel to y through (axis_x, *, axis_z).
class CylinderSurface : public AnalyticSurface {
 public:
  CylinderSurface(double axis_x, double axis_z, double radius)
      : axis_x_(axis_x), axis_z_(axis_z), radius_(radius) {}
  double height(double x, double y) const override;
  Eigen::Vector3d normal(double x, double y) const override;
  double distance(const Eigen::Vector3d& p) const override;

 private:
  double axis_x_;
  double axis_z_;
  double radius_;
};

class HeightField;

// A reference height field (reference_surfaces.hpp) seen as an AnalyticSurface; the field
// must outlive the adapter.
class HeightFieldSurface : public AnalyticSurface {
 public:
  explicit HeightFieldSurface(const HeightField& field) : field_(field) {}
  double height(double x, double y) const override;
  Eigen::Vector3d normal(double x, double y) const override;
  double distance(const Eigen::Vector3d& p) const override;

 private:
  const HeightField& field_;
};

// Contacts probed vertically on a rows x cols grid: contact (r, c) above
// (x0 + c * spacing, y0 + r * spacing), with the exact normal. Optionally a normal error:
// each normal tilted by a Gaussian angle of `normal_noise_rad` (std) about a random
// horizontal axis, from a generator seeded with `seed`.
ContactGrid sample_contact_grid(const AnalyticSurface& surface, double x0, double y0,
                                double spacing, int rows, int cols, double normal_noise_rad = 0.0,
                                unsigned seed = 1);

struct ReconstructionError {
  double mean = 0.0;  // mm, over samples uniform in each patch's parameters
  double rms = 0.0;
  double max = 0.0;
  int samples = 0;
};

// Distance of the reconstructed surface to the true one, sampled k x k per patch.
ReconstructionError reconstruction_error(const PatchGrid& patches, const AnalyticSurface& truth,
                                         int samples_per_side = 17);

}  // namespace tactile::geom
