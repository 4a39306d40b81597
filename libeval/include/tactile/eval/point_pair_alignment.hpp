#pragma once
// Alignment from corresponding point pairs (what CloudCompare's "point pairs picking"
// does by hand): the least-squares rigid or similarity transform, closed form.
// Format of the pairs file and the maths: doc/alignment.md.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "tactile/eval/rigid_transform.hpp"

namespace tactile::eval {

// The transform M minimising sum_i |M c_i - r_i|^2 over rigid motions (with_scale = false,
// Horn 1987) or similarities (with_scale = true, Umeyama 1991), where c_i = compared[i]
// and r_i = reference[i] (mm). Always a proper rotation, never a reflection: a mirrored
// pair set gets the best proper rotation and a large RMS.
// Returns matrix (compared -> reference), scale, residuals_mm[i] = |M c_i - r_i|, their
// rms_mm, method "point pairs (rigid)" or "point pairs (similarity)", converged = true.
// Throws InputError("point pairs", reason) when the sizes differ, there are fewer than 3
// pairs, a coordinate is NaN or infinite, or either point set is degenerate: all points
// coincident, or collinear (second principal extent below 1e-6 of the first), which
// leaves the rotation about their line undetermined.
AlignmentResult align_point_pairs(const std::vector<Eigen::Vector3d>& compared,
                                  const std::vector<Eigen::Vector3d>& reference, bool with_scale);

// Reads point pairs (first = compared point, second = reference point, mm) from a text
// file: one pair per line, six numbers `cx cy cz rx ry rz` separated by commas,
// semicolons, spaces or tabs; `#` starts a comment; blank lines are skipped. An optional
// first line of column names must contain cx, cy, cz, rx, ry, rz (any order, any case;
// further named columns are ignored) and then fixes the column order.
// Throws InputError(path, reason) when the file cannot be read, a line has the wrong
// number of fields or a field that is not a finite number (the reason gives the line),
// or fewer than 3 pairs are found.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> read_point_pairs(const std::string& path);

}  // namespace tactile::eval
