#pragma once
// Rigid and similarity transforms as 4x4 matrices, and the result every alignment method
// of libeval returns (point pairs, ICP, coarse and automatic alignment: doc/alignment.md).
//
// Convention: an alignment's matrix maps the COMPARED data into the REFERENCE frame,
// p_ref = M * [p_cmp; 1], with M = [s R, t; 0 0 0 1], R a proper rotation (det +1), s > 0.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

struct AlignmentResult {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();  // compared -> reference
  double scale = 1.0;  // s in matrix (1 unless a similarity was asked for)
  // RMS of the residuals the method reports, mm: per pair for point pairs; for ICP the
  // point-to-point distance from each kept compared point to its closest reference point
  // at the final transform (what CloudCompare prints), over the kept (trimmed) pairs.
  double rms_mm = 0.0;
  std::vector<double> residuals_mm;  // point pairs: |M c_i - r_i| per pair; ICP: empty
  int iterations = 0;                // ICP iterations (transform updates) performed
  std::string method;                // e.g. "point pairs (rigid)", "icp point-to-plane"
  bool converged = false;            // ICP: stopped by the RMS-decrease criterion, not by the cap
  double overlap = 1.0;              // fraction of the (sampled) compared points kept at the end
  // Automatic alignment: how many other refined hypotheses fit about as well (score within
  // 5 %) at a clearly different pose, e.g. one period away on a periodic surface; 0 when
  // the winner is unambiguous. tie_offset_mm: RMS displacement of the compared points
  // between the winner and the nearest tied hypothesis.
  int tied_hypotheses = 0;
  double tie_offset_mm = 0.0;
  // Placement alignment: why the ICP from the nominal placement was rejected and the
  // automatic alignment used instead; empty when the placement result was kept
  // (doc/alignment.md, section 5).
  std::string fallback;
};

// The parts of a similarity transform.
struct SimilarityParts {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // proper, det +1
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // mm
  double scale = 1.0;
};

// [s R, t; 0 0 0 1].
Eigen::Matrix4d make_transform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                               double scale = 1.0);

// Splits m into s R and t, with s = cbrt(det of the 3x3 block) and R re-orthonormalised.
// Throws InputError(where, reason) when m has a non-finite entry, a bottom row other than
// (0 0 0 1), a 3x3 block with det <= 0 (a reflection or a collapse), or one that is not
// s times a rotation to 1e-4 in R^T R (a shear or an anisotropic scale; the
// tolerance admits matrices stored in single precision).
SimilarityParts decompose_similarity(const Eigen::Matrix4d& m, const std::string& where);

// m applied to each point (as positions).
std::vector<Eigen::Vector3d> transform_points(const Eigen::Matrix4d& m,
                                              const std::vector<Eigen::Vector3d>& points);

// m applied to the cloud: positions transformed, normals rotated (and renormalised),
// scalar fields copied. m must be a similarity (decompose_similarity's rules, which it
// throws by).
geom::PointCloud transform_cloud(const Eigen::Matrix4d& m, const geom::PointCloud& cloud);

// How far apart two transforms are: the angle of the rotation R_a^T R_b (degrees, in
// [0, 180]) and |t_a - t_b| (mm, the translation columns; both matrices map the same
// compared data, so this is where each puts the compared frame's origin).
struct TransformDifference {
  double rotation_deg = 0.0;
  double translation_mm = 0.0;
};
TransformDifference transform_difference(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b);

// Angle of the rotation part of a similarity transform, degrees in [0, 180].
double rotation_angle_deg(const Eigen::Matrix4d& m);

}  // namespace tactile::eval
