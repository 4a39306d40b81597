#include "umeyama.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace tactile::eval::detail {

SimilarityParts umeyama(const PairMoments& moments, bool with_scale) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(moments.covariance,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  Eigen::Vector3d s_diag(1.0, 1.0, 1.0);  // Umeyama Eq 39/43
  if (u.determinant() * v.determinant() < 0.0) s_diag[2] = -1.0;
  SimilarityParts parts;
  parts.rotation = u * s_diag.asDiagonal() * v.transpose();  // Eq 40
  parts.scale = 1.0;
  if (with_scale && moments.variance_src > 0.0) {
    parts.scale = svd.singularValues().dot(s_diag) / moments.variance_src;  // Eq 42
  }
  parts.translation = moments.mean_dst - parts.scale * parts.rotation * moments.mean_src;  // Eq 41
  return parts;
}

}  // namespace tactile::eval::detail
