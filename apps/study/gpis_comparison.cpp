// GPIS against the patch methods on the same contacts (doc/results.md, "GPIS").
// Prints Markdown: mean / max distance (mm) to the true surface for the thesis method,
// Hermite and GPIS at the thesis grids (20 mm), exact and noisy normals (1°, 3°; mean over
// 5 seeds), with GPIS's mean sigma, the share of its vertices within 2 sigma of the truth,
// and its time per reconstruction.
//
// Error sampling: the patch methods as in tactile_accuracy (17 x 17 per patch, uniform in
// the patch parameters); GPIS at the vertices of its marching-cubes mesh (1 mm lattice),
// which covers the same footprint. Distances: exact for the sphere and the cylinder,
// first order for the height fields (analytic_surface.hpp).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace {

using namespace tactile::geom;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSeeds = 5;

struct Case {
  std::string name;
  const AnalyticSurface* truth;
  std::function<ContactGrid(double noise, unsigned seed)> grid;
};

struct Figures {
  double mean = 0.0;
  double max = 0.0;
  double sigma = 0.0;
  double within_2sigma = 0.0;
  double seconds = 0.0;
  double normal_noise_deg = 0.0;  // GPIS: the GP's normal noise (angle std, degrees)
  double value_noise = 0.0;       // GPIS: the GP's value noise (mm)
};

Figures patch_error(const ContactGrid& grid, const AnalyticSurface& truth, PatchMethod m) {
  PatchGridOptions options;
  options.method = m;
  const ReconstructionError e = reconstruction_error(PatchGrid(grid, options), truth);
  return {e.mean, e.max, 0.0, 0.0, 0.0};
}

// The GP's noise: matched to the normals' noise (>= 1°), or (fit_noise) fitted by marginal
// likelihood from the library's defaults, as a user who does not know it gets.
Figures gpis_error(const ContactGrid& grid, const AnalyticSurface& truth, double noise_rad,
                   bool fit_noise = false) {
  const auto start = std::chrono::steady_clock::now();
  GpImplicitSurfaceOptions options;
  options.fit_noise = fit_noise;
  if (!fit_noise) options.gradient_noise = std::max(1.0 * kPi / 180.0, noise_rad) / std::sqrt(2.0);
  const GpImplicitSurface surface(grid.contacts(), options);
  const GpisReconstruction r = reconstruct_gpis(surface);
  Figures f;
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const GpHyperparameters& h = surface.gp().hyperparameters();
  f.normal_noise_deg = std::sqrt(2.0) * h.gradient_noise * 180.0 / kPi;
  f.value_noise = h.value_noise;
  const double n = static_cast<double>(r.mesh.vertices.size());
  for (std::size_t i = 0; i < r.mesh.vertices.size(); ++i) {
    const double d = truth.distance(r.mesh.vertices[i]);
    f.mean += d / n;
    f.max = std::max(f.max, d);
    f.sigma += r.sigma[i] / n;
    f.within_2sigma += (d <= 2.0 * r.sigma[i] ? 1.0 : 0.0) / n;
  }
  return f;
}

Figures averaged(const Case& c, double noise, const std::function<Figures(const ContactGrid&)>& f) {
  const int seeds = noise > 0.0 ? kSeeds : 1;
  Figures sum;
  for (int s = 1; s <= seeds; ++s) {
    const Figures e = f(c.grid(noise, s));
    sum.mean += e.mean / seeds;
    sum.max += e.max / seeds;
    sum.sigma += e.sigma / seeds;
    sum.within_2sigma += e.within_2sigma / seeds;
    sum.seconds += e.seconds / seeds;
    sum.normal_noise_deg += e.normal_noise_deg / seeds;
    sum.value_noise += e.value_noise / seeds;
  }
  return sum;
}

// Time of one GP build (kernel matrix + Cholesky) and one posterior variance for n
// contacts on a 5 mm grid over surface 5's egg crate (4 n observations).
void scaling_table() {
  const std::unique_ptr<HeightField> field = reference_height_field("5");
  std::printf("\n### GPIS cost against the number of contacts (one factorisation)\n\n");
  std::printf(
      "| contacts | observations | K and L (MiB) | build + Cholesky (s) | variance per point (ms) "
      "|\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (int n : {100, 200, 400, 800, 1600}) {
    std::vector<Contact> contacts;
    const int cols = static_cast<int>(std::ceil(std::sqrt(n * 1.25)));
    for (int i = 0; contacts.size() < static_cast<std::size_t>(n); ++i) {
      Contact c;
      c.position = field->point(5.0 * (i % cols), 5.0 * (i / cols));
      c.normal = field->normal(c.position.x(), c.position.y());
      contacts.push_back(c);
    }
    GpImplicitSurfaceOptions options;
    options.length_scale = 30.0;
    options.signal_std = 3.0;
    const auto start = std::chrono::steady_clock::now();
    const GpImplicitSurface surface(contacts, options);
    const double build =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<Eigen::Vector3d> points(200, contacts[n / 2].position + Eigen::Vector3d(1, 1, 0));
    const auto v_start = std::chrono::steady_clock::now();
    const std::vector<double> sigma = surface.stddevs(points);
    const double per_point =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - v_start).count() /
        static_cast<double>(points.size());
    const double mib = 8.0 * std::pow(4.0 * n, 2) / (1024.0 * 1024.0);
    std::printf("| %d | %d | %.0f | %.3f | %.3f |\n", n, 4 * n, 2.0 * mib, build,
                1e3 * per_point + 0.0 * sigma[0]);
    std::fflush(stdout);
  }
}

}  // namespace

// GPIS with the noise matched to the truth against the noise fitted by marginal likelihood
// (doc/results.md, "GPIS noise by marginal likelihood"), on the main table's contacts.
void noise_fit_table(const std::vector<Case>& cases) {
  std::printf(
      "### GPIS noise given (matched to the truth) or fitted: mean / max distance (mm)\n\n");
  std::printf(
      "| surface | normals | gpis, noise matched | gpis, noise fitted | fitted normal noise (°) "
      "| fitted value noise (mm) | s matched | s fitted |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Case& c : cases) {
    for (double noise : {0.0, 1.0 * kPi / 180.0, 3.0 * kPi / 180.0}) {
      const Figures given = averaged(
          c, noise, [&](const ContactGrid& grid) { return gpis_error(grid, *c.truth, noise); });
      const Figures fitted = averaged(c, noise, [&](const ContactGrid& grid) {
        return gpis_error(grid, *c.truth, noise, true);
      });
      std::printf("| %s | %s | %.4f / %.4f | %.4f / %.4f | %.2f | %.3f | %.1f | %.1f |\n",
                  c.name.c_str(), noise == 0.0 ? "exact" : (noise < 0.03 ? "1°" : "3°"), given.mean,
                  given.max, fitted.mean, fitted.max, fitted.normal_noise_deg, fitted.value_noise,
                  given.seconds, fitted.seconds);
      std::fflush(stdout);
    }
  }
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scaling") {
    scaling_table();
    return 0;
  }
  const bool noise_fit = argc > 1 && std::string(argv[1]) == "--noise-fit";
  const SphereSurface sphere({0, 0, 0}, 60.0);
  const CylinderSurface cylinder(0.0, 0.0, 30.0);
  std::vector<Case> cases = {
      {"sphere R60", &sphere,
       [&](double noise, unsigned seed) {
         return sample_contact_grid(sphere, -40, -40, 20, 5, 5, noise, seed);
       }},
      {"cylinder R30", &cylinder,
       [&](double noise, unsigned seed) {
         return sample_contact_grid(cylinder, -20, 0, 20, 5, 3, noise, seed);
       }},
  };
  std::vector<std::unique_ptr<HeightField>> fields;
  std::vector<std::unique_ptr<HeightFieldSurface>> surfaces;
  for (const char* name : {"1", "2", "3", "4", "5"}) {
    fields.push_back(reference_height_field(name));
    surfaces.push_back(std::make_unique<HeightFieldSurface>(*fields.back()));
    const HeightField& field = *fields.back();
    const HeightFieldSurface& truth = *surfaces.back();
    cases.push_back({std::string("thesis surface ") + name, &truth,
                     [&field, &truth](double noise, unsigned seed) {
                       const ContactGrid exact = sample_contact_grid(field, 20.0);
                       if (noise == 0.0) return exact;
                       const Contact& first = exact.at(0, 0);
                       const double step = exact.at(0, 1).position.x() - first.position.x();
                       return sample_contact_grid(truth, first.position.x(), first.position.y(),
                                                  step, exact.rows(), exact.cols(), noise, seed);
                     }});
  }
  if (noise_fit) {
    noise_fit_table(cases);
    return 0;
  }
  std::printf("### GPIS against the patch methods at 20 mm spacing: mean / max distance (mm)\n\n");
  std::printf(
      "| surface | normals | thesis | hermite | gpis | gpis mean sigma | gpis within 2 sigma "
      "| gpis s |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Case& c : cases) {
    for (double noise : {0.0, 1.0 * kPi / 180.0, 3.0 * kPi / 180.0}) {
      const Figures t = averaged(c, noise, [&](const ContactGrid& g) {
        return patch_error(g, *c.truth, PatchMethod::Thesis);
      });
      const Figures h = averaged(c, noise, [&](const ContactGrid& g) {
        return patch_error(g, *c.truth, PatchMethod::Hermite);
      });
      const Figures g = averaged(
          c, noise, [&](const ContactGrid& grid) { return gpis_error(grid, *c.truth, noise); });
      std::printf("| %s | %s | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %.3f | %.0f %% | %.1f |\n",
                  c.name.c_str(), noise == 0.0 ? "exact" : (noise < 0.03 ? "1°" : "3°"), t.mean,
                  t.max, h.mean, h.max, g.mean, g.max, g.sigma, 100.0 * g.within_2sigma, g.seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
