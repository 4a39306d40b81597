// Mesh, sigma field and NURBS fit of a GPIS over the footprint (gpis_reconstruction.hpp).
#include "tactile/geom/gpis_reconstruction.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "tactile/geom/error.hpp"
#include "tactile/geom/marching_cubes.hpp"

namespace tactile::geom {
namespace {

constexpr int kRegulaFalsiSteps = 40;
constexpr double kRootTolerance = 1e-9;  // mm

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Root of f(t) in [a, b] with f(a) < 0 <= f(b) (Illinois variant of regula falsi).
double bracketed_root(const std::function<double(double)>& f, double a, double fa, double b,
                      double fb) {
  int side = 0;
  for (int k = 0; k < kRegulaFalsiSteps && b - a > kRootTolerance; ++k) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = f(c);
    if (fc < 0.0) {
      a = c;
      fa = fc;
      if (side == -1) fb /= 2.0;
      side = -1;
    } else {
      b = c;
      fb = fc;
      if (fc == 0.0) return c;
      if (side == 1) fa /= 2.0;
      side = 1;
    }
  }
  return (a * fb - b * fa) / (fb - fa);
}

}  // namespace

GpisReconstruction reconstruct_gpis(const GpImplicitSurface& surface,
                                    const GpisReconstructionOptions& options) {
  if (!std::isfinite(options.step) || options.step <= 0.0) {
    throw InputError("GPIS", "the lattice step must be finite and > 0");
  }
  if (!std::isfinite(options.margin) || options.margin < 0.0) {
    throw InputError("GPIS", "the margin must be finite and >= 0");
  }
  if (!std::isfinite(options.nurbs_knot_spacing) || options.nurbs_knot_spacing <= 0.0) {
    throw InputError("GPIS", "the NURBS knot spacing must be finite and > 0");
  }
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3d& c = surface.centroid();
  Eigen::Matrix3d rotation;
  rotation << surface.tangent_u(), surface.tangent_v(), surface.plane_normal();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Contact& contact : surface.contacts()) {
    const Eigen::Vector3d local = rotation.transpose() * (contact.position - c);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  for (const Eigen::Vector3d& point : options.footprint_points) {
    if (!point.allFinite()) throw InputError("GPIS", "a footprint point is not finite");
    const Eigen::Vector3d local = rotation.transpose() * (point - c);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  if (hi.x() - lo.x() < 1e-9 || hi.y() - lo.y() < 1e-9) {
    throw InputError("GPIS", "the contacts span no area over their mean plane");
  }
  const bool closed = surface.prior() == GpisPrior::Sphere;
  if (closed) {
    const double pad = std::max(0.15 * (hi - lo).maxCoeff(), 4.0 * options.step) + options.margin;
    lo -= Eigen::Vector3d::Constant(pad);
    hi += Eigen::Vector3d::Constant(pad);
  } else {
    const double height_pad = std::max({0.25 * (hi.z() - lo.z()), 4.0 * options.step, 2.0});
    lo -= Eigen::Vector3d(options.margin, options.margin, height_pad);
    hi += Eigen::Vector3d(options.margin, options.margin, height_pad);
  }
  const Eigen::Vector3d extent = hi - lo;
  const auto count = [&](double length) {
    const double n = std::ceil(length / options.step) + 1.0;
    if (n > 5e7) throw InputError("GPIS", "the lattice would exceed 50,000,000 points");
    return std::max(2, static_cast<int>(n));
  };
  struct {
    Mesh mesh;
    std::vector<double> sigma;
    int nx, ny, nz;
    double mesh_seconds = 0.0;
  } out;
  out.nx = count(extent.x());
  out.ny = count(extent.y());
  out.nz = count(extent.z());
  if (static_cast<double>(out.nx) * out.ny * out.nz > 5e7) {
    throw InputError("GPIS", "the lattice would exceed 50,000,000 points");
  }
  const Eigen::Vector3d step(extent.x() / (out.nx - 1), extent.y() / (out.ny - 1),
                             extent.z() / (out.nz - 1));
  const Eigen::Vector3d origin = c + rotation * lo;
  const ScalarLattice lattice =
      sample_lattice([&](const Eigen::Vector3d& x) { return surface.mean(x); }, origin, rotation,
                     step, out.nx, out.ny, out.nz);
  out.mesh = marching_cubes(lattice);
  if (out.mesh.empty()) throw InputError("GPIS", "the posterior mean has no zero level set");
  out.mesh.normals.resize(out.mesh.vertices.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.mesh.vertices.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        Eigen::Vector3d gradient;
                        surface.mean(out.mesh.vertices[i], &gradient);
                        const double norm = gradient.norm();
                        out.mesh.normals[i] =
                            norm > 0.0 ? Eigen::Vector3d(gradient / norm) : surface.plane_normal();
                      }
                    });
  if (options.sigma) out.sigma = surface.stddevs(out.mesh.vertices);
  out.mesh_seconds = seconds_since(start);

  if (closed || !options.nurbs) {
    return GpisReconstruction{std::move(out.mesh),
                              std::move(out.sigma),
                              std::nullopt,
                              out.nx,
                              out.ny,
                              out.nz,
                              out.mesh_seconds,
                              0.0};
  }
  // Height samples: the highest crossing above each lattice column, refined on the mean.
  const auto fit_start = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3d> samples(static_cast<std::size_t>(out.nx) * out.ny);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, out.nx * out.ny), [&](const tbb::blocked_range<int>& r) {
        for (int ij = r.begin(); ij != r.end(); ++ij) {
          const int i = ij / out.ny;
          const int j = ij % out.ny;
          int k = out.nz - 2;
          while (k >= 0 && !(lattice.at(i, j, k) < 0.0 && lattice.at(i, j, k + 1) >= 0.0)) --k;
          if (k < 0) {
            throw InputError("GPIS",
                             "the posterior mean has no zero crossing above footprint point (" +
                                 std::to_string(i) + ", " + std::to_string(j) +
                                 "): the contacts are not a height field over their plane");
          }
          const Eigen::Vector3d base = lattice.point(i, j, 0);
          const Eigen::Vector3d& n = surface.plane_normal();
          const auto along = [&](double t) { return surface.mean(base + t * n); };
          const double t = bracketed_root(along, k * step.z(), lattice.at(i, j, k),
                                          (k + 1) * step.z(), lattice.at(i, j, k + 1));
          samples[static_cast<std::size_t>(i) * out.ny + j] = base + t * n;
        }
      });
  SurfaceFitOptions fit;
  fit.degree = 3;
  const auto controls = [&](double length, int samples_along) {
    const int spans = std::max(1, static_cast<int>(std::ceil(length / options.nurbs_knot_spacing)));
    return std::min(samples_along, spans + fit.degree);
  };
  fit.count_u = controls(extent.x(), out.nx);
  fit.count_v = controls(extent.y(), out.ny);
  if (fit.count_u < fit.degree + 1 || fit.count_v < fit.degree + 1) {
    fit.degree = std::max(1, std::min(fit.count_u, fit.count_v) - 1);
  }
  SurfaceFit nurbs = fit_bspline_surface(samples, out.nx, out.ny, fit);
  return GpisReconstruction{
      std::move(out.mesh), std::move(out.sigma),    std::move(nurbs), out.nx, out.ny, out.nz,
      out.mesh_seconds,    seconds_since(fit_start)};
}

}  // namespace tactile::geom
