#include "tactile/eval/rigid_transform.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798154814105;
// How far R^T R may be from I: loose enough for a matrix stored in single precision
// (e.g. PCL's Matrix4f results, ~1e-6 after many products), tight enough to reject a real
// shear or anisotropic scale. The rotation is then re-orthonormalised.
constexpr double kOrthonormalTolerance = 1e-4;

// Angle of a rotation matrix from its quaternion: 2 atan2(|v|, |w|) stays accurate near 0
// and 180 degrees, unlike acos((trace - 1) / 2).
double angle_of(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * kRadToDeg;
}

}  // namespace

Eigen::Matrix4d make_transform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                               double scale) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

SimilarityParts decompose_similarity(const Eigen::Matrix4d& m, const std::string& where) {
  if (!m.allFinite()) throw InputError(where, "the transform has a non-finite entry");
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InputError(where, "the transform's bottom row is not (0 0 0 1)");
  }
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const double det = a.determinant();
  if (!(det > 0.0)) {
    throw InputError(where,
                     "the transform's 3x3 block has determinant <= 0 (a reflection "
                     "or a degenerate matrix), not a rotation");
  }
  SimilarityParts parts;
  parts.scale = std::cbrt(det);
  const Eigen::Matrix3d r = a / parts.scale;
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() >
      kOrthonormalTolerance) {
    throw InputError(where,
                     "the transform's 3x3 block is not a rotation times a scale "
                     "(shear or anisotropic scale)");
  }
  // Nearest rotation (polar decomposition), so that small drift does not accumulate.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  parts.rotation = svd.matrixU() * svd.matrixV().transpose();
  parts.translation = m.topRightCorner<3, 1>();
  return parts;
}

std::vector<Eigen::Vector3d> transform_points(const Eigen::Matrix4d& m,
                                              const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = m.topRightCorner<3, 1>();
  std::vector<Eigen::Vector3d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = a * points[i] + t;
  return out;
}

geom::PointCloud transform_cloud(const Eigen::Matrix4d& m, const geom::PointCloud& cloud) {
  const SimilarityParts parts = decompose_similarity(m, "transform");
  geom::PointCloud out;
  out.points = transform_points(m, cloud.points);
  out.normals.resize(cloud.normals.size());
  for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
    out.normals[i] = (parts.rotation * cloud.normals[i]).normalized();
  }
  out.scalars = cloud.scalars;
  return out;
}

TransformDifference transform_difference(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const SimilarityParts pa = decompose_similarity(a, "transform");
  const SimilarityParts pb = decompose_similarity(b, "transform");
  TransformDifference d;
  d.rotation_deg = angle_of(pa.rotation.transpose() * pb.rotation);
  d.translation_mm = (pa.translation - pb.translation).norm();
  return d;
}

double rotation_angle_deg(const Eigen::Matrix4d& m) {
  return angle_of(decompose_similarity(m, "transform").rotation);
}

}  // namespace tactile::eval
