#pragma once
// Closest point on one triangle to a query point, in double precision, with the Voronoi
// feature (face, edge, vertex) that contains it. Signed cloud-to-mesh distances need the
// feature to pick the right angle-weighted pseudo-normal (Baerentzen & Aanaes 2005).
#include <Eigen/Core>

namespace tactile::geom {

// Where on a triangle (v0, v1, v2) a closest point lies.
enum class TriangleFeature {
  Face,     // strictly inside the triangle
  Edge0,    // on edge v0-v1, between its end points
  Edge1,    // on edge v1-v2
  Edge2,    // on edge v2-v0
  Vertex0,  // at v0
  Vertex1,  // at v1
  Vertex2,  // at v2
};

// Short name ("face", "edge0", ..., "vertex2") for messages and reports.
const char* to_string(TriangleFeature feature);

struct TrianglePoint {
  Eigen::Vector3d point;        // closest point on the triangle (mm)
  Eigen::Vector3d barycentric;  // weights of (v0, v1, v2): point = b0 v0 + b1 v1 + b2 v2,
                                // each in [0, 1], summing to 1
  TriangleFeature feature = TriangleFeature::Face;
};

// Closest point to p on the (filled) triangle v0 v1 v2: Ericson, Real-Time Collision
// Detection, section 5.1.5 ("ClosestPtPointTriangle"). The Voronoi regions are tested in
// the order vertex 0, vertex 1, edge 0, vertex 2, edge 2, edge 1, face; all arithmetic is
// double. A point exactly on a vertex reports that vertex; a point exactly on an edge
// reports that edge (or the face when rounding puts it a hair inside).
//
// A degenerate (zero-area, or |e1 x e2| below 16 ulp of |e1| |e2|) triangle is treated
// as the union of its three edges, so collinear and repeated vertices give the closest
// point on the segments instead of dividing by zero.
//
// Inputs: p, v0, v1, v2 in mm, finite. Output: see TrianglePoint. Throws nothing; with
// non-finite input the result is unspecified (NaN).
TrianglePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& v0,
                                        const Eigen::Vector3d& v1, const Eigen::Vector3d& v2);

}  // namespace tactile::geom
