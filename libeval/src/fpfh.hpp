#pragma once
// Private to libeval: Fast Point Feature Histograms (Rusu, Blodow, Beetz 2009, "Fast Point
// Feature Histograms (FPFH) for 3D registration", ICRA), the descriptor the feature
// strategy of coarse_align matches between two clouds.
//
// Pair features (Rusu et al. 2009, Sec. III; first in Rusu et al. 2008, "Aligning point
// cloud views using persistent feature histograms"). For two oriented points (p1, n1) and
// (p2, n2) at distance d = |p2 - p1| > 0, the source s is the one whose normal makes the
// smaller angle with the line joining them, i.e. the larger |n . (p2 - p1)| / d; the
// other is the target t, and e = (p_t - p_s) / d. A Darboux frame is fixed at the source:
//     u = n_s,   v = (e x u) / |e x u|,   w = u x v,
// and the pair is described by three angles that do not change under a rigid motion of
// both points (each is a dot product of vectors that rotate together):
//     alpha = v . n_t                      in [-1, 1]
//     phi   = u . e                        in [-1, 1]
//     theta = atan2(w . n_t, u . n_t)      in [-pi, pi]
// (Rusu et al. write v = u x e, which flips the signs of alpha and theta; we use e x u,
// the orientation of PCL's implementation, so that the histograms can be compared bin
// for bin with PCL's in tests/eval/fpfh_test.cpp.) The pair is undefined when d = 0 or
// e is parallel to u (then v does not exist).
//
// SPFH (simplified PFH) of a point p with k neighbours within the radius r (p counted):
// each feature is binned into 11 equal bins over its range, one histogram per feature,
// for the pairs (p, q) over the neighbours q != p, each pair adding 100 / (k - 1); a
// defined pair therefore adds one count per block, so a block sums to 100 when every pair
// is defined (an undefined pair adds nothing but still counts in k - 1).
//
// FPFH (Rusu et al. 2009, Eq. 4, with PCL's weighting): the SPFH of the neighbours q of p
// within r, weighted by 1 / |p - q|^2,
//     FPFH(p) = sum_{q in N(p), q != p} SPFH(q) / |p - q|^2,
// then each 11-bin block scaled to sum to 100: an FPFH has 33 bins summing to 300 (or 0
// when no neighbour has a defined pair: an isolated point). The paper adds SPFH(p) itself
// and weights by 1 / (k |p - q|); the version here is the one PCL implements, kept so that
// features computed by either agree.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "point_kd_tree.hpp"

namespace tactile::eval::detail {

constexpr int kFpfhBinsPerFeature = 11;
constexpr int kFpfhBins = 3 * kFpfhBinsPerFeature;
constexpr double kFpfhBlockSum = 100.0;  // each of the three blocks of an FPFH sums to this

using Fpfh = std::array<double, kFpfhBins>;  // alpha bins 0..10, phi 11..21, theta 22..32

struct PairFeatures {
  double alpha = 0.0;
  double phi = 0.0;
  double theta = 0.0;
  double distance = 0.0;
};

// The pair features of (p1, n1) and (p2, n2), both normals of unit length. Returns false
// (and leaves *out zero) when the pair is undefined (see above). Symmetric: swapping the
// two points gives the same features.
bool pair_features(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1, const Eigen::Vector3d& p2,
                   const Eigen::Vector3d& n2, PairFeatures* out);

// The bin (0..10) of a value in [lo, hi]; values outside are clamped to the end bins.
int fpfh_bin(double value, double lo, double hi);

// FPFH of every point of `points` (unit `normals`, `tree` built on `points`) over the
// neighbours within `radius` (mm). Runs in parallel in the current TBB arena;
// deterministic (the neighbour order of `tree` is fixed).
std::vector<Fpfh> compute_fpfh(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector3d>& normals, const PointKdTree& tree,
                               double radius);

}  // namespace tactile::eval::detail
