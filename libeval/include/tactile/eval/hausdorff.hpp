#pragma once
// Hausdorff distances (thesis Eqs 4.18, 4.19) between two point sets, a point set and a
// mesh, or two meshes, with the mean and RMS of the compared -> reference distances.
// Directed: h(A, B) = max over a in A of min over b in B of |a - b| (Eq 4.19); symmetric:
// H(A, B) = max(h(A, B), h(B, A)) (Eq 4.18). A mesh enters the "from" side of a directed
// distance through samples of its surface, which the caller supplies (e.g. uniform
// area-weighted samples): the result then under-estimates the exact directed distance by at
// most the sampling radius r (every surface point lies within r of a sample), since the
// distance to the other set is 1-Lipschitz. On the "to" side a mesh is exact (closest
// points on its triangles). See doc/metrics.md.
#include <Eigen/Core>
#include <vector>

#include "tactile/geom/mesh.hpp"

namespace tactile::eval {

struct HausdorffResult {
  double ref_to_cmp = 0.0;       // h(reference, compared), mm
  double cmp_to_ref = 0.0;       // h(compared, reference), mm
  double symmetric = 0.0;        // max of the two (Eq 4.18)
  double mean_cmp_to_ref = 0.0;  // mean over compared points of their distance to the reference
  double rms_cmp_to_ref = 0.0;   // root mean square of the same distances
};

// Between two clouds, exact nearest neighbours both ways. Throws InputError("hausdorff",
// ...) for an empty cloud or threads < 0, and InputError for non-finite coordinates.
HausdorffResult hausdorff_distance(const std::vector<Eigen::Vector3d>& compared,
                                   const std::vector<Eigen::Vector3d>& reference, int threads = 0);

// Between a compared cloud and a reference mesh: compared -> mesh exactly (C2M distances),
// mesh -> compared from `reference_samples` (points on the mesh) to their nearest compared
// point. Throws InputError as above, for empty samples, and for an invalid mesh.
HausdorffResult hausdorff_distance(const std::vector<Eigen::Vector3d>& compared,
                                   const geom::Mesh& reference,
                                   const std::vector<Eigen::Vector3d>& reference_samples,
                                   int threads = 0);

// Between two meshes, each side from its samples to the other mesh's exact surface.
// The mean and RMS are over `compared_samples`. Throws as above.
HausdorffResult hausdorff_distance(const geom::Mesh& compared,
                                   const std::vector<Eigen::Vector3d>& compared_samples,
                                   const geom::Mesh& reference,
                                   const std::vector<Eigen::Vector3d>& reference_samples,
                                   int threads = 0);

}  // namespace tactile::eval
