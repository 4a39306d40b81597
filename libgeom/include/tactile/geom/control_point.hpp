#pragma once
// The control point between two neighbouring contacts (thesis Section 4.1.3): the skew-line
// construction of Eqs 4.15-4.17, the projection onto the vertical plane through the two
// contacts, and the correction of Algorithm 1 evaluated in closed form.
#include <Eigen/Core>

namespace tactile::geom {

// What happened while computing a control point. Every case gives a finite point.
enum class ControlPointCase {
  Regular,             // skew lines met (or came closest) at a finite point
  ParallelPlanes,      // tangent planes parallel: lines L1 || L2; cp = midpoint (exact on a plane)
  CoincidentContacts,  // |p2 - p1| ~ 0: cp = p1
  OpposingNormals,     // n1 . n2 <= 0: the surface folds over between the contacts, the
                       // construction has no meaning; cp = midpoint
};

struct ControlPointResult {
  Eigen::Vector3d point;
  ControlPointCase kind = ControlPointCase::Regular;
  bool projected = false;  // moved onto the vertical plane (false when p1p2 is vertical)
  bool corrected = false;  // Algorithm 1 moved it to the equidistant point
};

struct ControlPointOptions {
  Eigen::Vector3d vertical = Eigen::Vector3d::UnitZ();  // defines "the vertical plane"
  // |l1 x l2|^2 <= kParallel * |l1|^2 |l2|^2 counts as parallel lines.
  double parallel_tolerance = 1e-12;
  // |p2 - p1| below this (mm) counts as coincident contacts.
  double coincident_tolerance = 1e-9;
};

// Control point between contacts (p1, n1) and (p2, n2), positions in mm, normals of any
// non-zero length (normalised here).
//  1. p1' = projection of p1 on plane2, p2' = projection of p2 on plane1; l1 = p2' - p1,
//     l2 = p1' - p2 (Eq 4.15); L1(t) = p1 + t l1, L2(t) = p2 + t l2 (Eq 4.16).
//  2. m on L1 and n on L2 closest to each other, (m - n) . l1 = (m - n) . l2 = 0 (Eq 4.17).
//  3. (m + n) / 2 projected orthogonally onto the plane through p1 and p2 that contains the
//     vertical. When p1p2 is itself vertical that plane is not unique: no projection.
//  4. Algorithm 1: let pf be the contact farther from cp; if |cp - pf| >= |p1 - p2|, move cp
//     along pf - cp to the point equidistant from p1 and p2. The thesis steps by 1e-4 until
//     the distances are equal (which floating point may never reach); the equidistant point
//     is where the line meets the bisector plane of p1p2, found here in closed form.
// Throws InputError for non-finite input or a zero normal.
ControlPointResult control_point(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                 const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                                 const ControlPointOptions& options = {});

const char* to_string(ControlPointCase kind);

}  // namespace tactile::geom
