#pragma once
// Evaluating a reconstruction only where its own uncertainty vouches for it. A GPIS
// reconstruction (`tactile reconstruct --method gpis`) stores the posterior standard
// deviation of the surface at every vertex (PLY scalar field `scalar_sigma`, mm);
// `tactile eval --max-sigma S` keeps the part with sigma <= S and evaluates that, so that
// C/M reports the error where the GP claims to know the surface, beside the share of the
// surface it claims to know (doc/metrics.md, "Masking by sigma").
#include <cstddef>
#include <string>
#include <vector>

#include "tactile/eval/cloud_io.hpp"

namespace tactile::eval {

// What the mask kept: triangles and their area (a mesh), or points (a cloud).
struct SigmaMaskReport {
  std::size_t kept = 0;
  std::size_t total = 0;
  double kept_area = 0.0;   // mm^2 (meshes)
  double total_area = 0.0;  // mm^2 (meshes)
};

// A mesh keeps the triangles whose three vertices all have sigma <= max_sigma (sigma
// interpolated linearly is at most its corners' largest, so every point of a kept triangle
// is within the bound), and only the vertices they use (normals kept in step). A cloud keeps
// its points with sigma <= max_sigma (normals and scalar fields kept in step). `sigma` has
// one value per vertex / point. Throws InputError(where, ...) for a size mismatch, a sigma
// that is negative or not finite, max_sigma negative or NaN, or nothing kept.
Geometry mask_by_sigma(const Geometry& geometry, const std::vector<double>& sigma, double max_sigma,
                       const std::string& where, SigmaMaskReport* report = nullptr);

}  // namespace tactile::eval
