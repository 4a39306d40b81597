#pragma once
// A likely unit mismatch between the reference and the compared data: one in mm, the
// other in metres (PCD and Kinect data come in metres). Detected from the sizes of the
// bounding boxes, so that `tactile eval` can warn and suggest --scale.
#include <optional>
#include <string>

#include "tactile/geom/mesh.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

// Axis-aligned bounding box of the points; min > max componentwise when the cloud is empty.
geom::BoundingBox bounding_box(const geom::PointCloud& cloud);

// A one-line warning when the bounding-box diagonals of `reference` and `compared` differ
// by a factor in [300, 3000] (either way), e.g. "bounding boxes differ by a factor of ~1000
// (diagonals: reference 187.5, compared 0.1875): the compared data may be in metres and the
// reference in mm; use --scale 1000 on the compared data"; std::nullopt otherwise, and
// when either box is empty or has a zero (or non-finite) diagonal.
std::optional<std::string> unit_mismatch_warning(const geom::BoundingBox& reference,
                                                 const geom::BoundingBox& compared);
std::optional<std::string> unit_mismatch_warning(const geom::PointCloud& reference,
                                                 const geom::PointCloud& compared);

}  // namespace tactile::eval
