// Accuracy study of the patch methods on closed-form surfaces (doc/results.md).
// Prints Markdown tables: mean / max distance (mm) of each reconstruction to the truth,
// sampled 17 x 17 per patch, for exact and noisy normals, and the convergence order as the
// grid spacing halves.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace {

using namespace tactile::geom;

const PatchMethod kMethods[] = {PatchMethod::Thesis, PatchMethod::Coons, PatchMethod::Hermite};

ReconstructionError measure(const ContactGrid& grid, const AnalyticSurface& truth, PatchMethod m) {
  PatchGridOptions options;
  options.method = m;
  return reconstruction_error(PatchGrid(grid, options), truth);
}

struct Case {
  std::string name;
  const AnalyticSurface* truth;
  // Grid over the footprint for a given spacing, optional normal noise (rad) and seed.
  std::function<ContactGrid(double spacing, double noise, unsigned seed)> grid;
};

// Mean over seeds of the mean error (noise) or the single noise-free figure.
ReconstructionError averaged(const Case& c, double spacing, double noise, PatchMethod m) {
  const int seeds = noise > 0.0 ? 20 : 1;
  ReconstructionError sum;
  for (int s = 1; s <= seeds; ++s) {
    const ReconstructionError e = measure(c.grid(spacing, noise, s), *c.truth, m);
    sum.mean += e.mean / seeds;
    sum.max += e.max / seeds;
  }
  return sum;
}

void accuracy_table(const std::vector<Case>& cases, double spacing) {
  std::printf("\n### Mean / max distance to the true surface at %.0f mm spacing (mm)\n\n", spacing);
  std::printf("| surface | normals | thesis | coons | hermite (default) | hermite / thesis |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const Case& c : cases) {
    for (double noise : {0.0, 1.0 * M_PI / 180.0, 3.0 * M_PI / 180.0}) {
      std::printf("| %s | %s |", c.name.c_str(),
                  noise == 0.0 ? "exact" : (noise < 0.03 ? "1° noise" : "3° noise"));
      double thesis_mean = 0.0;
      double hermite_mean = 0.0;
      for (PatchMethod m : kMethods) {
        const ReconstructionError e = averaged(c, spacing, noise, m);
        std::printf(" %.4f / %.4f |", e.mean, e.max);
        if (m == PatchMethod::Thesis) thesis_mean = e.mean;
        if (m == PatchMethod::Hermite) hermite_mean = e.mean;
      }
      std::printf(" %.2f |\n", hermite_mean / thesis_mean);
    }
  }
}

void convergence_table(const std::vector<Case>& cases) {
  std::printf("\n### Convergence with exact normals: mean error (mm) and observed order\n\n");
  std::printf("| surface | method | 20 mm | 10 mm | 5 mm | 2.5 mm | order |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Case& c : cases) {
    for (PatchMethod m : kMethods) {
      std::printf("| %s | %s |", c.name.c_str(), to_string(m));
      std::vector<double> errors;
      for (double h : {20.0, 10.0, 5.0, 2.5}) {
        errors.push_back(measure(c.grid(h, 0.0, 1), *c.truth, m).mean);
        std::printf(" %.3g |", errors.back());
      }
      // Order from the last halving (5 -> 2.5 mm), where the asymptotic regime holds.
      const double order = std::log(errors[2] / errors[3]) / std::log(2.0);
      std::printf(" %.2f |\n", order);
    }
  }
}

}  // namespace

int main() {
  // Sphere of radius 60: a fixed footprint of 80 x 80 mm centred on the pole.
  const SphereSurface sphere({0, 0, 0}, 60.0);
  // Cylinder of radius 30, axis along y: footprint x in [-20, 20], y in [0, 80].
  const CylinderSurface cylinder(0.0, 0.0, 30.0);
  std::vector<Case> cases = {
      {"sphere R60", &sphere,
       [&](double h, double noise, unsigned seed) {
         const int n = static_cast<int>(std::lround(80.0 / h)) + 1;
         return sample_contact_grid(sphere, -40, -40, h, n, n, noise, seed);
       }},
      {"cylinder R30", &cylinder,
       [&](double h, double noise, unsigned seed) {
         const int cols = static_cast<int>(std::lround(40.0 / h)) + 1;
         const int rows = static_cast<int>(std::lround(80.0 / h)) + 1;
         return sample_contact_grid(cylinder, -20, 0, h, rows, cols, noise, seed);
       }},
  };
  // The thesis surfaces with the thesis' probing layout (reference_surfaces.hpp), normals
  // perturbed in place.
  std::vector<std::unique_ptr<HeightField>> fields;
  std::vector<std::unique_ptr<HeightFieldSurface>> surfaces;
  for (const char* name : {"1", "2", "3", "4", "5"}) {
    fields.push_back(reference_height_field(name));
    surfaces.push_back(std::make_unique<HeightFieldSurface>(*fields.back()));
    const HeightField& field = *fields.back();
    const HeightFieldSurface& truth = *surfaces.back();
    cases.push_back({std::string("thesis surface ") + name, &truth,
                     [&field, &truth](double h, double noise, unsigned seed) {
                       const ContactGrid exact = sample_contact_grid(field, h);
                       if (noise == 0.0) return exact;
                       // Same positions, normals drawn as for the closed-form cases.
                       const Contact& first = exact.at(0, 0);
                       const double step = exact.at(0, 1).position.x() - first.position.x();
                       return sample_contact_grid(truth, first.position.x(), first.position.y(),
                                                  step, exact.rows(), exact.cols(), noise, seed);
                     }});
  }
  std::printf("## Reconstruction accuracy on closed-form surfaces\n");
  accuracy_table(cases, 20.0);
  convergence_table(cases);
  return 0;
}
