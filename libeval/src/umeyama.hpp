#pragma once
// Private to libeval: the closed-form least-squares similarity between two weighted point
// sets (Umeyama 1991, "Least-squares estimation of transformation parameters between two
// point patterns", Eqs 34-42; the rotation part is Horn's 1987 absolute orientation).
#include <Eigen/Core>

#include "tactile/eval/rigid_transform.hpp"

namespace tactile::eval::detail {

// The moments the closed form needs, all weighted by w_i / sum w:
//   mean_src, mean_dst       weighted centroids
//   covariance               sum w (dst - mean_dst)(src - mean_src)^T / sum w   (Sigma_xy)
//   variance_src             sum w |src - mean_src|^2 / sum w                   (sigma_x^2)
struct PairMoments {
  Eigen::Vector3d mean_src = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_dst = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance_src = 0.0;
};

// The (s, R, t) minimising sum w |dst - (s R src + t)|^2. Reflection-safe: when the best
// orthogonal matrix would be a reflection (det(U) det(V) < 0), the smallest singular
// direction is flipped (Umeyama's S matrix), so R is always proper. with_scale = false
// gives s = 1 (Horn). The caller checks for degenerate point sets.
SimilarityParts umeyama(const PairMoments& moments, bool with_scale);

}  // namespace tactile::eval::detail
