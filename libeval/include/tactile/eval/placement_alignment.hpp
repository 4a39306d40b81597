#pragma once
// Alignment as a user in the lab does it: they know roughly where the object stands (its
// nominal placement, within a few millimetres and degrees), not its exact frame. ICP
// starts from the nominal placement perturbed by a draw from that uncertainty; when the
// automatic alignment fits better, it takes over (see placement_align).
// doc/alignment.md, "Placement".
#include <Eigen/Core>
#include <cstdint>

#include "tactile/eval/coarse_alignment.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/eval/rigid_transform.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct PlacementUncertainty {
  double sigma_mm = 3.0;   // std of the position, per axis
  double sigma_deg = 2.0;  // std of the orientation: an angle about a random axis
  std::uint64_t seed = 1;  // the draw of the start
  // A result farther than this many sigmas from the nominal placement (position of the
  // compared centroid, or rotation angle) contradicts the stated uncertainty; it is
  // reported in the method.
  double max_sigmas = 4.0;
};

// nominal * a rigid motion drawn from the uncertainty (rotation about the compared
// centroid `pivot`). Throws InputError("placement", ...) for a negative or non-finite sigma.
Eigen::Matrix4d perturbed_placement(const Eigen::Matrix4d& nominal, const Eigen::Vector3d& pivot,
                                    const PlacementUncertainty& uncertainty);

// ICP (icp_options) from perturbed_placement(nominal), and from that start shifted by
// +-1 sigma along and turned by +-1 sigma about each axis (a local search within the
// uncertainty: on a periodic surface one start can settle in the neighbouring period's
// basin); the best of the thirteen by the
// same fit score as auto_align's hypotheses is kept. Then auto_align(coarse, icp_options)
// competes: when its ICP RMS is lower by more than 1 % it is returned, with the reason in
// `fallback`.
// A kept pose more than max_sigmas from the nominal is named in `method` (the placement
// was wrong, or a symmetric shape lets ICP move far at no cost in fit). Method:
// "placement (3 mm, 2 deg) + icp point-to-plane" or "placement (...) -> auto (...)".
// Throws as icp and auto_align do.
AlignmentResult placement_align(const geom::PointCloud& compared, const geom::PointCloud& reference,
                                const Eigen::Matrix4d& nominal,
                                const PlacementUncertainty& uncertainty,
                                const CoarseOptions& coarse, const IcpOptions& icp_options);

}  // namespace tactile::eval
