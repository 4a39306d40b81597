#pragma once
// Cloud-to-mesh (C2M) distances: for each compared point, the exact (double) closest point
// on the reference triangles (geom::MeshQuery), its distance, and a sign telling on which
// side of the surface the point lies. Two sign rules; see doc/metrics.md for where they
// differ.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tactile/eval/distance_field.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/geom/mesh_query.hpp"

namespace tactile::eval {

enum class SignRule {
  // Default. Sign of (p - closest) . N, with N the angle-weighted pseudo-normal of the mesh
  // feature holding the closest point (Baerentzen & Aanaes, "Signed distance computation
  // using the angle weighted pseudonormal", IEEE TVCG 11(3), 2005): the face normal on a
  // face, the normalised mean of the two (or more) incident face normals on an edge, the
  // incident face normals weighted by their angle at the vertex on a vertex. For a closed,
  // consistently oriented manifold mesh this sign is exact: it never flips next to edges or
  // vertices.
  Robust,
  // CloudCompare 2.11: sign of (p - closest) . n with n the normal (from the vertex
  // winding, right-hand rule) of the closest triangle; among triangles at exactly the same
  // distance the FIRST (lowest index) is kept. Outside a convex edge or vertex the closest
  // point is shared by several triangles, and the one kept may face away from the point,
  // which flips the sign (CloudCompare issue 1976). CloudCompare itself settles such
  // near-ties by its octree traversal order and float distances, so next to sharp edges
  // its signs follow this rule for most points, not all (measured in doc/metrics.md);
  // elsewhere the signed distances agree with CloudCompare's to its printed precision.
  CloudCompare,
};

// "robust", "cloudcompare" <-> SignRule. parse_sign_rule throws InputError(where, "unknown
// sign rule 'X' (valid: robust, cloudcompare)").
SignRule parse_sign_rule(const std::string& name, const std::string& where = "--sign");
const char* to_string(SignRule rule);
std::vector<std::string> sign_rule_names();

struct C2MOptions {
  SignRule sign = SignRule::Robust;
  // Points farther than this from the mesh (mm, inclusive) get c2m_valid = 0 and zero
  // distances: they are reported apart, never clamped (CloudCompare's -MAX_DIST clamps).
  double max_distance = std::numeric_limits<double>::infinity();
  int threads = 0;  // TBB threads; 0 = all
  // Called on the calling thread after each block of points: (points done, all points).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// When a C2MReference builds the pseudo-normals of SignRule::Robust (about 40 bytes a
// triangle): at construction, on first use (keeping a copy of the mesh until then), or
// never (prepare(Robust) and Robust signs then throw: for callers that know they need
// none, e.g. a CloudCompare-signed or unsigned C2M of a 10M-point cloud).
enum class PseudoNormals { Build, OnFirstUse, Never };

// A reference mesh prepared for C2M queries: the closest-point index (geom::MeshQuery)
// and the pseudo-normals of all faces, edges and vertices, computed once and reusable for
// any number of compared clouds. Face normals, and the edge normals of edges with one or
// two contributing faces, are recomputed from MeshQuery's corners when asked for, bit for
// bit what a stored copy would hold; only vertex normals and irregular edges are stored. Immutable
// after construction; all member functions may be called from any number of threads at once.
//
// Pseudo-normals: edges and vertices are matched by exact vertex POSITION, not index, so a
// triangle soup (an STL file whose shared vertices are repeated) gets the same
// pseudo-normals as the indexed mesh. Degenerate triangles (zero area, or the sine of the
// angle at v0 below 16 ulp, the test geom::closest_point_on_triangle uses) and duplicate
// triangles (the same three positions as a lower-index triangle, in any order or
// orientation) are left out of every pseudo-normal sum, so they can never make a sum
// vanish or turn NaN; on a face, a duplicate answers with the normal of its first
// occurrence, so a flipped copy winning a distance tie cannot flip the sign. Where a sum
// still vanishes (|sum| < 1e-9, e.g. an edge shared only by two opposite faces, or only by
// degenerate triangles), the feature falls back to the next coarser normal: edge -> sum of
// its two vertex pseudo-normals -> the face normal of the closest triangle -> no normal,
// and then the sign is +.
class C2MReference {
 public:
  // Throws InputError("mesh", ...) as geom::MeshQuery does: no triangles, a vertex index
  // out of range, a non-finite vertex. With pseudo_normals = false the pseudo-normals
  // (needed by SignRule::Robust only) are built on first use instead (then the reference
  // keeps a copy of the mesh until that happens).
  explicit C2MReference(const geom::Mesh& mesh, bool pseudo_normals = true)
      : C2MReference(mesh, pseudo_normals ? PseudoNormals::Build : PseudoNormals::OnFirstUse) {}
  C2MReference(const geom::Mesh& mesh, PseudoNormals pseudo_normals);
  ~C2MReference();
  C2MReference(C2MReference&&) noexcept;
  C2MReference& operator=(C2MReference&&) noexcept;
  C2MReference(const C2MReference&) = delete;
  C2MReference& operator=(const C2MReference&) = delete;

  // Builds now what `rule` needs and is not built yet (the pseudo-normals for Robust);
  // c2m_distances calls it before its parallel loop. Thread-safe.
  void prepare(SignRule rule) const;

  const geom::MeshQuery& query() const;
  std::size_t triangle_count() const;

  // Unit normal of `triangle` from its winding; zero for a triangle with zero cross product.
  Eigen::Vector3d face_normal(int triangle) const;

  // Unit pseudo-normal of `feature` of `triangle` (with the fallbacks above); zero only when
  // every fallback vanishes. Throws InputError("pseudo_normal", ...) for a triangle index
  // out of range.
  Eigen::Vector3d pseudo_normal(int triangle, geom::TriangleFeature feature) const;

  // Signed distance (mm) of p whose closest mesh point is `closest` (from query()):
  // +distance or -distance by `rule`; a point on the surface (distance 0) gives +0.
  // Throws InputError("signed_distance", ...) when `closest` (with distance > 0) has no
  // triangle of this mesh.
  double signed_distance(const Eigen::Vector3d& p, const geom::ClosestPoint& closest,
                         SignRule rule) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Fills out.c2m (unsigned), out.c2m_signed and out.c2m_valid, one entry per compared point
// (the other fields of `out` are left alone). Results do not depend on the thread count.
// Throws InputError("c2m", ...) for an empty compared cloud, a non-finite compared point,
// max_distance < 0 / NaN or threads < 0.
void c2m_distances(const std::vector<Eigen::Vector3d>& compared, const C2MReference& reference,
                   const C2MOptions& options, DistanceField& out);

// The same, preparing the reference first (also throws C2MReference's errors).
void c2m_distances(const std::vector<Eigen::Vector3d>& compared, const geom::Mesh& reference,
                   const C2MOptions& options, DistanceField& out);

}  // namespace tactile::eval
