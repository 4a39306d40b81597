#include "tactile/geom/closest_point_on_triangle.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

// Below this |e1 x e2| / (|e1| |e2|) (the sine of the angle at v0) a triangle is treated
// as degenerate: the face-region division of Ericson's algorithm would amplify rounding
// noise beyond the size of the triangle's height.
constexpr double kDegenerateSine = 16 * std::numeric_limits<double>::epsilon();

TrianglePoint at_vertex(const Vector3d& v, int which) {
  TrianglePoint r;
  r.point = v;
  r.barycentric = Vector3d::Zero();
  r.barycentric[which] = 1.0;
  r.feature = static_cast<TriangleFeature>(static_cast<int>(TriangleFeature::Vertex0) + which);
  return r;
}

// Point start + s (end - start) on edge `which` (0: v0v1, 1: v1v2, 2: v2v0), 0 < s < 1.
// The weights are s and 1 - s, exactly as used for the point; s rounded onto an end point
// reports that vertex.
TrianglePoint on_edge(const Vector3d& start, const Vector3d& end, double s, int which) {
  if (!(s > 0)) return at_vertex(start, which);
  if (!(s < 1)) return at_vertex(end, (which + 1) % 3);
  TrianglePoint r;
  r.point = start + s * (end - start);
  r.barycentric = Vector3d::Zero();
  r.barycentric[which] = 1.0 - s;
  r.barycentric[(which + 1) % 3] = s;
  r.feature = static_cast<TriangleFeature>(static_cast<int>(TriangleFeature::Edge0) + which);
  return r;
}

// Point a + w (c - a) on edge 2 (v2v0), parametrised from v0 as Ericson does.
TrianglePoint on_edge2_from_v0(const Vector3d& a, const Vector3d& c, const Vector3d& ac, double w) {
  if (!(w > 0)) return at_vertex(a, 0);
  if (!(w < 1)) return at_vertex(c, 2);
  TrianglePoint r;
  r.point = a + w * ac;
  r.barycentric = Vector3d(1.0 - w, 0.0, w);
  r.feature = TriangleFeature::Edge2;
  return r;
}

// Closest point on the segment from vertex `which` to vertex `which + 1` (mod 3).
TrianglePoint closest_point_on_edge(const Vector3d& p, const Vector3d& start, const Vector3d& end,
                                    int which) {
  const Vector3d edge = end - start;
  const double length2 = edge.squaredNorm();
  const double s = length2 > 0 ? (p - start).dot(edge) / length2 : 0.0;
  return on_edge(start, end, s, which);
}

// A zero-area triangle is the union of its edges; the first of equally close edges wins.
TrianglePoint closest_point_on_degenerate(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                          const Vector3d& c) {
  const TrianglePoint candidates[3] = {closest_point_on_edge(p, a, b, 0),
                                       closest_point_on_edge(p, b, c, 1),
                                       closest_point_on_edge(p, c, a, 2)};
  int best = 0;
  double best_d2 = (p - candidates[0].point).squaredNorm();
  for (int i = 1; i < 3; ++i) {
    const double d2 = (p - candidates[i].point).squaredNorm();
    if (d2 < best_d2) {
      best = i;
      best_d2 = d2;
    }
  }
  return candidates[best];
}

bool is_degenerate(const Vector3d& ab, const Vector3d& ac) {
  const double limit = kDegenerateSine * kDegenerateSine * ab.squaredNorm() * ac.squaredNorm();
  return !(ab.cross(ac).squaredNorm() > limit);
}

}  // namespace

const char* to_string(TriangleFeature feature) {
  switch (feature) {
    case TriangleFeature::Face:
      return "face";
    case TriangleFeature::Edge0:
      return "edge0";
    case TriangleFeature::Edge1:
      return "edge1";
    case TriangleFeature::Edge2:
      return "edge2";
    case TriangleFeature::Vertex0:
      return "vertex0";
    case TriangleFeature::Vertex1:
      return "vertex1";
    case TriangleFeature::Vertex2:
      return "vertex2";
  }
  return "unknown";
}

// Ericson, Real-Time Collision Detection 5.1.5: locate p among the Voronoi regions of the
// triangle with the dot products d1..d6 and the (scaled) barycentric coordinates va, vb,
// vc, then project onto the feature of that region.
TrianglePoint closest_point_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                        const Vector3d& c) {
  const Vector3d ab = b - a;
  const Vector3d ac = c - a;
  if (is_degenerate(ab, ac)) return closest_point_on_degenerate(p, a, b, c);

  const Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return at_vertex(a, 0);

  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return at_vertex(b, 1);

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return on_edge(a, b, d1 / (d1 - d3), 0);

  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return at_vertex(c, 2);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return on_edge2_from_v0(a, c, ac, d2 / (d2 - d6));

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return on_edge(b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 1);
  }

  const double denom = va + vb + vc;
  if (!(denom > 0)) return closest_point_on_degenerate(p, a, b, c);  // rounding on slivers
  const double v = vb / denom;
  const double w = vc / denom;
  TrianglePoint r;
  r.point = a + ab * v + ac * w;
  r.barycentric = Vector3d(1.0 - v - w, v, w);
  r.feature = TriangleFeature::Face;
  return r;
}

}  // namespace tactile::geom
