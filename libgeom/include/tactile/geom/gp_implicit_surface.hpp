#pragma once
// Gaussian-process implicit surface (GPIS; Williams & Fitzgibbon 2007, Dragiev et al.
// 2011) from tactile contacts: a GP over the signed distance f (mm, > 0 outside, along the
// contact normals), observed as f(p_i) = 0 at every contact and grad f(p_i) = n_i from its
// normal. The surface is the zero level set of the posterior mean; the posterior standard
// deviation says how well f, hence the surface, is known at each point.
//
// Prior mean: the signed distance to the contacts' mean plane, m(x) = n . (x - c), with c
// the centroid of the contacts and n their normalised mean normal; the GP (Matern 5/2,
// gp_regression.hpp) models f - m, so far from the contacts the surface relaxes to that
// plane and the lattice holds no spurious zero crossings. Hyperparameters (length scale,
// signal std) by maximum marginal likelihood unless given; noise levels from the options.
// Cost: 4 n observations for n contacts, O((4n)^3) to build.
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/gp_regression.hpp"

namespace tactile::geom {

struct GpImplicitSurfaceOptions {
  double value_noise = 0.05;     // mm, std of a contact position along its normal
  double gradient_noise = 0.02;  // std of each normal component (0.02 ~ 1.1 degrees)
  double length_scale = 0.0;     // mm; 0: by marginal likelihood
  double signal_std = 0.0;       // mm; 0: by marginal likelihood
  GpFitOptions fit;
};

class GpImplicitSurface {
 public:
  // Throws InputError("GPIS", reason) for fewer than 3 contacts, a non-finite position or
  // normal, a zero normal, or normals whose mean is zero.
  explicit GpImplicitSurface(const std::vector<Contact>& contacts,
                             const GpImplicitSurfaceOptions& options = {});

  // Posterior mean of the signed distance at x (mm), optionally with its gradient.
  double mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr) const;
  // Posterior standard deviation of the signed distance at x (mm).
  double stddev(const Eigen::Vector3d& x) const;
  std::vector<double> stddevs(const std::vector<Eigen::Vector3d>& points) const;

  // The prior's plane: centroid, unit normal and two unit tangents with
  // tangent_u x tangent_v = normal.
  const Eigen::Vector3d& centroid() const { return centroid_; }
  const Eigen::Vector3d& plane_normal() const { return normal_; }
  const Eigen::Vector3d& tangent_u() const { return tangent_u_; }
  const Eigen::Vector3d& tangent_v() const { return tangent_v_; }
  const GpRegression& gp() const { return gp_; }
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  std::vector<Contact> contacts_;
  Eigen::Vector3d centroid_;
  Eigen::Vector3d normal_;
  Eigen::Vector3d tangent_u_;
  Eigen::Vector3d tangent_v_;
  GpRegression gp_;
};

}  // namespace tactile::geom
