// Gaussian-process implicit surface from contacts (gp_implicit_surface.hpp).
#include "tactile/geom/gp_implicit_surface.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kClosedThreshold = 0.3;  // |mean unit normal| below: contacts all around

struct Plane {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  double mean_normal_length = 0.0;
};

Plane mean_plane(const std::vector<Contact>& contacts) {
  if (contacts.size() < 3) throw InputError("GPIS", "need at least 3 contacts");
  Plane p{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}, {}};
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (!c.position.allFinite() || !c.normal.allFinite()) {
      throw InputError("GPIS", "contact " + std::to_string(i) + " is not finite");
    }
    if (c.normal.norm() < 1e-12) {
      throw InputError("GPIS", "contact " + std::to_string(i) + " has a zero normal");
    }
    p.centroid += c.position / static_cast<double>(contacts.size());
    p.normal += c.normal.normalized();
  }
  p.mean_normal_length = p.normal.norm() / static_cast<double>(contacts.size());
  p.normal = p.mean_normal_length > 1e-9 ? Eigen::Vector3d(p.normal.normalized())
                                         : Eigen::Vector3d::UnitZ();
  // Tangent u: the world axis least aligned with the normal, made orthogonal to it.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (std::abs(p.normal.x()) > 0.9) axis = Eigen::Vector3d::UnitY();
  p.u = (axis - axis.dot(p.normal) * p.normal).normalized();
  p.v = p.normal.cross(p.u);
  return p;
}

// Observations of f - m for the prior mean m (value and gradient at each contact).
GpObservations residual_observations(
    const std::vector<Contact>& contacts,
    const std::function<double(const Eigen::Vector3d&, Eigen::Vector3d*)>& prior) {
  GpObservations o;
  for (const Contact& c : contacts) {
    Eigen::Vector3d gradient;
    const double m = prior(c.position, &gradient);
    o.value_points.push_back(c.position);
    o.values.push_back(-m);
    o.gradient_points.push_back(c.position);
    o.gradients.push_back(c.normal.normalized() - gradient);
  }
  return o;
}

GpHyperparameters hyperparameters(const GpObservations& o, const GpImplicitSurfaceOptions& opt) {
  GpHyperparameters h;
  h.value_noise = opt.value_noise;
  h.gradient_noise = opt.gradient_noise;
  h.length_scale = opt.length_scale > 0.0
                       ? opt.length_scale
                       : (opt.initial_length_scale > 0.0 ? opt.initial_length_scale : 20.0);
  h.signal_std = opt.signal_std > 0.0
                     ? opt.signal_std
                     : (opt.initial_signal_std > 0.0 ? opt.initial_signal_std : 10.0);
  if (opt.length_scale > 0.0 && opt.signal_std > 0.0) return h;
  GpFitOptions fit = opt.fit;
  fit.fit_noise = opt.fit_noise;
  if (opt.length_scale > 0.0) fit.min_length_scale = fit.max_length_scale = opt.length_scale;
  if (opt.signal_std > 0.0) fit.min_signal_std = fit.max_signal_std = opt.signal_std;
  return fit_hyperparameters(o, h, fit);
}

}  // namespace

GpImplicitSurface::GpImplicitSurface(const std::vector<Contact>& contacts,
                                     const GpImplicitSurfaceOptions& options)
    : contacts_(contacts), gp_([&] {
        const Plane plane = mean_plane(contacts);
        centroid_ = plane.centroid;
        normal_ = plane.normal;
        tangent_u_ = plane.u;
        tangent_v_ = plane.v;
        prior_ = options.prior;
        if (prior_ == GpisPrior::Auto) {
          prior_ =
              plane.mean_normal_length < kClosedThreshold ? GpisPrior::Sphere : GpisPrior::Plane;
        }
        if (prior_ == GpisPrior::Plane && plane.mean_normal_length <= 1e-9) {
          throw InputError("GPIS", "the contact normals average to zero (use the sphere prior)");
        }
        if (prior_ == GpisPrior::Sphere) {
          for (const Contact& c : contacts) {
            radius_ += (c.position - centroid_).norm() / static_cast<double>(contacts.size());
          }
        }
        GpObservations o = residual_observations(
            contacts,
            [&](const Eigen::Vector3d& x, Eigen::Vector3d* g) { return prior_mean(x, g); });
        const GpHyperparameters h = hyperparameters(o, options);
        return GpRegression(std::move(o), h);
      }()) {}

double GpImplicitSurface::prior_mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  if (prior_ == GpisPrior::Plane) {
    if (gradient != nullptr) *gradient = normal_;
    return normal_.dot(x - centroid_);
  }
  const Eigen::Vector3d d = x - centroid_;
  const double r = d.norm();
  if (gradient != nullptr) *gradient = r > 0.0 ? Eigen::Vector3d(d / r) : normal_;
  return r - radius_;
}

double GpImplicitSurface::mean(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  Eigen::Vector3d prior_gradient;
  const double f =
      prior_mean(x, gradient != nullptr ? &prior_gradient : nullptr) + gp_.mean(x, gradient);
  if (gradient != nullptr) *gradient += prior_gradient;
  return f;
}

double GpImplicitSurface::stddev(const Eigen::Vector3d& x) const {
  return std::sqrt(gp_.variance(x));
}

std::vector<double> GpImplicitSurface::stddevs(const std::vector<Eigen::Vector3d>& points) const {
  std::vector<double> v = gp_.variances(points);
  for (double& x : v) x = std::sqrt(x);
  return v;
}

}  // namespace tactile::geom
