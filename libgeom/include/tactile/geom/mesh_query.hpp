#pragma once
// Ray casts and exact closest-point queries on a triangle mesh. Embree's float BVH only
// culls; every distance, hit point and barycentric coordinate is computed in double from
// the mesh's double vertices, so that a vertical ray onto the plane z = c returns z = c
// and cloud-to-mesh distances agree with brute force over all triangles bit for bit.
// See doc/mesh_query.md.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "tactile/geom/closest_point_on_triangle.hpp"
#include "tactile/geom/mesh.hpp"

namespace tactile::geom {

// First intersection of a ray with the mesh.
struct RayHit {
  bool hit = false;
  double distance = std::numeric_limits<double>::infinity();  // mm along the unit direction
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int triangle = -1;
  double u = 0, v = 0;      // barycentric: point = (1 - u - v) v0 + u v1 + v v2
  Eigen::Vector3d normal =  // unit geometric normal of the hit triangle, from its winding
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Closest point of the mesh to a query point. When nothing lies within the query's
// max_distance: distance = inf, triangle = -1, point and barycentric NaN.
struct ClosestPoint {
  double distance = std::numeric_limits<double>::infinity();  // mm, >= 0
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int triangle = -1;
  TriangleFeature feature = TriangleFeature::Face;  // feature of `triangle` holding `point`
  Eigen::Vector3d barycentric =                     // weights of the triangle's (v0, v1, v2)
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Spatial index over one mesh. Keeps its own double copy of the vertices and triangles, so
// the Mesh passed in may be destroyed or changed afterwards. Closest points: the triangles
// in blocks of eight with a float copy for a first pass, under an Embree BVH over the
// blocks; rays: an Embree BVH (RTC_BUILD_QUALITY_HIGH, robust, compact) over a float copy
// of the vertices, built on the first ray query (which throws tactile::Error("embree", ...)
// if Embree fails there). See doc/mesh_query.md.
//
// Thread safety: all const member functions may be called from any number of threads at
// once. Ties: among triangles at exactly the same double distance (or hit at exactly the
// same double ray distance) the lowest triangle index wins, so results do not depend on
// traversal order or thread count.
//
// Coordinates of vertices, query points and ray origins must be finite and below 1e18 mm
// in magnitude (Embree's float range); violations throw InputError.
// How closest_points visits its points: sorted along a Morton curve first (the default),
// or as given, for a caller whose points are already in a spatially coherent order (C2M
// sorts the whole cloud once and hands it over in chunks). The results are the same.
enum class QueryOrder { Morton, AsGiven };

class MeshQuery {
 public:
  // Builds the index. Throws InputError("mesh", ...) for a mesh without triangles, a
  // vertex index out of range, or a non-finite (or beyond 1e18 mm) vertex; throws
  // tactile::Error("embree", ...) when Embree reports an error. Degenerate (zero-area)
  // triangles are accepted: rays never hit them, closest points treat them as segments.
  explicit MeshQuery(const Mesh& mesh);
  ~MeshQuery();
  MeshQuery(MeshQuery&&) noexcept;
  MeshQuery& operator=(MeshQuery&&) noexcept;  // a moved-from MeshQuery may only be
  MeshQuery(const MeshQuery&) = delete;        // destroyed or assigned to
  MeshQuery& operator=(const MeshQuery&) = delete;

  // First hit of the ray origin + t * unit(direction), 0 <= t <= t_max (t in mm,
  // inclusive). Embree finds the hit triangle in float; the intersection is then
  // recomputed in double (Moller-Trumbore) on that triangle. When the ray passes within
  // 1e-9 (barycentric) of its edges, the triangles around the float hit point are
  // intersected in double too; of those hit within 1e-10 (barycentric) the nearest, then
  // the lowest-index, wins, and its (u, v) are clamped into the triangle. So rays through
  // shared edges and vertices report a triangle that contains the hit point.
  // Limits: a ray grazing a silhouette edge within float rounding (~1e-7 relative) may hit
  // or miss; an origin on the surface gives distance 0 or the next hit. Throws
  // InputError("cast_ray", ...) for a non-finite origin, a zero or non-finite direction,
  // or t_max < 0 / NaN.
  RayHit cast_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                  double t_max = std::numeric_limits<double>::infinity()) const;

  // cast_ray for each (origins[i], directions[i]), in parallel (TBB, all threads);
  // result i equals cast_ray(origins[i], directions[i]) bit for bit. Throws
  // InputError("cast_rays", ...) when the sizes differ or an input is invalid.
  std::vector<RayHit> cast_rays(const std::vector<Eigen::Vector3d>& origins,
                                const std::vector<Eigen::Vector3d>& directions) const;

  // Exact (double) closest point of the mesh to p among points within max_distance mm
  // (inclusive). Throws InputError("closest_point", ...) for a non-finite p or a negative
  // / NaN max_distance.
  ClosestPoint closest_point(const Eigen::Vector3d& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  // closest_point for every point, in parallel on `threads` TBB threads (0 = all);
  // result i equals closest_point(points[i], max_distance) bit for bit whatever the
  // thread count. The points are visited in Morton (Z-curve) order, each query starting
  // from the block of its predecessor's triangle: this only speeds the search up. Throws
  // InputError("closest_points", ...) for invalid input or threads < 0.
  std::vector<ClosestPoint> closest_points(
      const std::vector<Eigen::Vector3d>& points,
      double max_distance = std::numeric_limits<double>::infinity(), int threads = 0,
      QueryOrder order = QueryOrder::Morton) const;

  // Whether p is inside a closed, consistently oriented mesh: the parity of the number of
  // crossings along each of three fixed, non-axis-aligned directions, majority of the
  // three. Limits: meaningless for open meshes; points within float rounding (~1e-7
  // relative) of the surface may go either way. Throws InputError("is_inside", ...) for a
  // non-finite p.
  bool is_inside(const Eigen::Vector3d& p) const;

  std::size_t triangle_count() const;

  // The corners of `triangle` in its winding order: the mesh's vertex positions, exactly.
  // For callers that need a triangle's geometry (its normal, say) without keeping a copy
  // of the mesh beside the index. Unchecked: 0 <= triangle < triangle_count().
  std::array<Eigen::Vector3d, 3> triangle_corners(int triangle) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tactile::geom
