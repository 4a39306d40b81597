#pragma once
// Gaussian-process implicit surface (GPIS; Williams & Fitzgibbon 2007, Dragiev et al.
// 2011) from tactile contacts: a GP over the signed distance f (mm, > 0 outside, along the
// contact normals), observed as f(p_i) = 0 at every contact and grad f(p_i) = n_i from its
// normal. The surface is the zero level set of the posterior mean; the posterior standard
// deviation says how well f, hence the surface, is known at each point.
//
// Prior mean (the GP, Matern 5/2 of gp_regression.hpp, models f - m, so far from the
// contacts the surface relaxes to m and the lattice holds no spurious zero crossings):
//  - Plane: the signed distance to the contacts' mean plane, m(x) = n . (x - c), with c the
//    centroid of the contacts and n their normalised mean normal (a probed patch);
//  - Sphere: m(x) = |x - c| - r with r the mean distance of the contacts from c (contacts
//    all around an object, whose normals cancel);
//  - Auto (default): Sphere when |mean of the unit normals| < 0.3, else Plane.
// Hyperparameters (length scale, signal std) by maximum marginal likelihood unless given;
// noise levels from the options, fixed, or with fit_noise fitted with the others.
// Cost: 4 n observations for n contacts, O((4n)^3) to build.
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/gp_regression.hpp"

namespace tactile::geom {

enum class GpisPrior { Auto, Plane, Sphere };

struct GpImplicitSurfaceOptions {
  GpisPrior prior = GpisPrior::Auto;
  double value_noise = 0.05;     // mm, std of a contact position along its normal
  double gradient_noise = 0.02;  // std of each normal component (0.02 ~ 1.1 degrees)
  // The two noise levels by marginal likelihood too (within fit's noise ranges), from the
  // values above; false: as given (doc/reconstruction.md, "GPIS").
  bool fit_noise = false;
  double length_scale = 0.0;  // mm; 0: by marginal likelihood
  double signal_std = 0.0;    // mm; 0: by marginal likelihood
  // Where the marginal-likelihood search starts (0: 20 mm and 10 mm); with fit.sweeps = 0
  // only the Nelder-Mead steps run from here (a warm start from an earlier fit).
  double initial_length_scale = 0.0;
  double initial_signal_std = 0.0;
  GpFitOptions fit;
};

class GpImplicitSurface {
 public:
  // Throws InputError("GPIS", reason) for fewer than 3 contacts, a non-finite position or
  // normal, a zero normal, or (prior Plane) normals whose mean is zero.
  explicit GpImplicitSurface(const std::vector<Contact>& contacts,
                             const GpImplicitSurfaceOptions& options = {});

  // Posterior mean of the signed distance at x (mm), optionally with its gradient.
  double mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr) const;
  // Posterior standard deviation of the signed distance at x (mm).
  double stddev(const Eigen::Vector3d& x) const;
  std::vector<double> stddevs(const std::vector<Eigen::Vector3d>& points) const;

  // Plane or Sphere (never Auto).
  GpisPrior prior() const { return prior_; }
  // Radius of the sphere prior (mm; 0 for the plane prior).
  double prior_radius() const { return radius_; }
  // The prior's plane: centroid, unit normal and two unit tangents with
  // tangent_u x tangent_v = normal (for the sphere prior: the mean normal's direction, or
  // z when the normals cancel).
  const Eigen::Vector3d& centroid() const { return centroid_; }
  const Eigen::Vector3d& plane_normal() const { return normal_; }
  const Eigen::Vector3d& tangent_u() const { return tangent_u_; }
  const Eigen::Vector3d& tangent_v() const { return tangent_v_; }
  const GpRegression& gp() const { return gp_; }
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  double prior_mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const;

  std::vector<Contact> contacts_;
  GpisPrior prior_ = GpisPrior::Plane;
  double radius_ = 0.0;
  Eigen::Vector3d centroid_;
  Eigen::Vector3d normal_;
  Eigen::Vector3d tangent_u_;
  Eigen::Vector3d tangent_v_;
  GpRegression gp_;
};

}  // namespace tactile::geom
