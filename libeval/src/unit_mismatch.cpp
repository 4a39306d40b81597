#include "tactile/eval/unit_mismatch.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace tactile::eval {
namespace {

// 0 for an empty box.
double diagonal(const geom::BoundingBox& box) {
  if ((box.min.array() > box.max.array()).any()) return 0.0;
  return (box.max - box.min).norm();
}

// Around 1000 = mm vs m; the band is wide because the two data sets rarely cover exactly
// the same part of the object (a partial scan against a whole reference).
constexpr double kLowRatio = 300.0;
constexpr double kHighRatio = 3000.0;

}  // namespace

geom::BoundingBox bounding_box(const geom::PointCloud& cloud) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  geom::BoundingBox box{Eigen::Vector3d::Constant(inf), Eigen::Vector3d::Constant(-inf)};
  for (const Eigen::Vector3d& p : cloud.points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

std::optional<std::string> unit_mismatch_warning(const geom::BoundingBox& reference,
                                                 const geom::BoundingBox& compared) {
  const double ref = diagonal(reference);
  const double cmp = diagonal(compared);
  if (!(ref > 0.0 && cmp > 0.0 && std::isfinite(ref) && std::isfinite(cmp))) return std::nullopt;
  const double ratio = ref / cmp;
  const bool compared_small = ratio >= kLowRatio && ratio <= kHighRatio;
  const bool compared_large = 1.0 / ratio >= kLowRatio && 1.0 / ratio <= kHighRatio;
  if (!compared_small && !compared_large) return std::nullopt;
  std::ostringstream out;
  out.precision(4);
  out << "bounding boxes differ by a factor of ~"
      << std::llround(compared_small ? ratio : 1.0 / ratio) << " (diagonals: reference " << ref
      << ", compared " << cmp << "): ";
  if (compared_small) {
    out << "the compared data may be in metres and the reference in mm; use --scale 1000 on the "
           "compared data";
  } else {
    out << "the reference may be in metres and the compared data in mm; scale the reference by "
           "1000 (or use --scale 0.001 on the compared data)";
  }
  return out.str();
}

std::optional<std::string> unit_mismatch_warning(const geom::PointCloud& reference,
                                                 const geom::PointCloud& compared) {
  return unit_mismatch_warning(bounding_box(reference), bounding_box(compared));
}

}  // namespace tactile::eval
