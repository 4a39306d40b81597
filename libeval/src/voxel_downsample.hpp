#pragma once
// Private to libeval: voxel-grid downsampling, the first step of the feature strategy of
// coarse_align (feature_alignment.hpp).
//
// Space is cut into axis-aligned cubes of edge `leaf` anchored at the origin: point p lies
// in the voxel (floor(p_x / leaf), floor(p_y / leaf), floor(p_z / leaf)). Each occupied
// voxel is replaced by the centroid (arithmetic mean) of the points in it, so the output
// keeps the shape at a resolution of about one leaf while its size no longer depends on
// the scanner's sampling density. This is the filter Rusu et al. use before computing FPFH
// (Rusu, Blodow, Beetz 2009, "Fast Point Feature Histograms (FPFH) for 3D registration",
// ICRA, Sec. V) and the one PCL calls VoxelGrid.
#include <Eigen/Core>
#include <vector>

namespace tactile::eval::detail {

// One centroid per occupied voxel, ordered by voxel (z index, then y, then x, ascending),
// so the output does not depend on the order of the input. `leaf` in mm; points must be
// finite (callers check). A leaf so small (or 0) that a voxel index would pass 2^62
// returns the points unchanged. Deterministic: the sums run in input order.
std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points,
                                              double leaf);

}  // namespace tactile::eval::detail
