#include "tactile/eval/c2m.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <utility>

#include "morton_order.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;
using geom::TriangleFeature;

// The degeneracy test of geom::closest_point_on_triangle: sine of the angle at v0 below
// 16 ulp. Such a triangle is treated there as its three edges; here it contributes to no
// pseudo-normal.
constexpr double kDegenerateSine = 16 * std::numeric_limits<double>::epsilon();

// A pseudo-normal sum shorter than this (sums of unit vectors, or of unit vectors times
// angles in radians) is taken as vanished: its direction would be rounding noise.
constexpr double kVanishedSum = 1e-9;

// Compared points handed to MeshQuery::closest_points at a time.
constexpr std::size_t kChunkSize = std::size_t{1} << 16;

bool is_degenerate(const Vector3d& ab, const Vector3d& ac) {
  const double limit = kDegenerateSine * kDegenerateSine * ab.squaredNorm() * ac.squaredNorm();
  return !(ab.cross(ac).squaredNorm() > limit);
}

Vector3d unit_or_zero(const Vector3d& v, double min_norm) {
  const double n = v.norm();
  return n > min_norm ? Vector3d(v / n) : Vector3d::Zero();
}

// Angle between u and v in [0, pi], accurate also for nearly (anti)parallel vectors.
double angle_between(const Vector3d& u, const Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

std::uint64_t mix_bits(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t position_hash(const Vector3d& v) {
  std::uint64_t h = 0;
  for (int d = 0; d < 3; ++d) {
    const double c = v[d] + 0.0;  // -0 becomes +0, so equal positions hash equally
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    h = mix_bits(h ^ bits) + static_cast<std::uint64_t>(d);
  }
  return h;
}

// For each vertex, the lowest index of a vertex at exactly the same position (-0 equals
// +0): equal exactly for coinciding vertices. Radix sort by a hash of the coordinates,
// then exact comparison inside each (tiny) run of equal hashes.
std::vector<std::uint32_t> position_ids(const std::vector<Vector3d>& vertices) {
  std::vector<detail::MortonCode> keys(vertices.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 8192),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        keys[i] = {position_hash(vertices[i]), static_cast<std::uint32_t>(i)};
                      }
                    });
  detail::radix_sort_by_key(keys);  // stable: ascending index inside a run
  std::vector<std::uint32_t> id(vertices.size());
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin + 1;
    while (end < keys.size() && keys[end].first == keys[begin].first) ++end;
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t v = keys[k].second;
      id[v] = v;
      for (std::size_t j = begin; j < k; ++j) {
        if (vertices[keys[j].second] == vertices[v]) {
          id[v] = id[keys[j].second];
          break;
        }
      }
    }
    begin = end;
  }
  return id;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

}  // namespace

struct C2MReference::Impl {
  std::unique_ptr<geom::MeshQuery> query;
  std::vector<Vector3d> face_normals;  // unit, from the winding (zero if none)
  std::vector<std::uint32_t> primary;  // lowest-index triangle on the same positions
  std::vector<std::array<std::uint32_t, 3>> corner_vertex;  // position id of v0, v1, v2
  std::vector<std::array<std::uint32_t, 3>> side_edge;      // edge id of edges 0, 1, 2
  std::vector<Vector3d> vertex_normals;                     // unit or zero, by position id
  std::vector<Vector3d> edge_normals;                       // unit or zero, by edge id

  void build_face_normals(const geom::Mesh& mesh);
  void build_pseudo_normals(const geom::Mesh& mesh);
  void ensure_pseudo_normals() {
    if (!pseudo_normals_allowed) {
      throw Error("c2m", "the robust sign needs pseudo-normals, which this reference never builds");
    }
    std::call_once(pseudo_normals_once, [&] {
      build_pseudo_normals(deferred_mesh);
      deferred_mesh = geom::Mesh();
    });
  }

  std::once_flag pseudo_normals_once;
  bool pseudo_normals_allowed = true;  // false for PseudoNormals::Never
  geom::Mesh deferred_mesh;            // kept until the pseudo-normals are built, when deferred
  Vector3d edge_pseudo_normal(int t, int side) const;
  Vector3d vertex_pseudo_normal(int t, int corner) const;
};

void C2MReference::Impl::build_face_normals(const geom::Mesh& mesh) {
  const std::size_t triangle_count = mesh.triangles.size();
  geom::detail::assign_on_huge_pages(face_normals, triangle_count, Vector3d::Zero().eval());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangle_count, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t t = range.begin(); t != range.end(); ++t) {
                        const Eigen::Vector3i& tri = mesh.triangles[t];
                        const Vector3d& a = mesh.vertices[tri[0]];
                        face_normals[t] = unit_or_zero(
                            (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a), 0.0);
                      }
                    });
}

void C2MReference::Impl::build_pseudo_normals(const geom::Mesh& mesh) {
  const std::size_t triangle_count = mesh.triangles.size();
  const std::vector<std::uint32_t> vertex_id = position_ids(mesh.vertices);
  const std::size_t vertex_count = mesh.vertices.size();  // normals indexed by position id

  // Fresh memory is costly to fault in (see huge_pages.hpp): every array of ~200k+
  // entries goes on huge pages.
  geom::detail::assign_on_huge_pages(corner_vertex, triangle_count, std::array<std::uint32_t, 3>{});
  geom::detail::assign_on_huge_pages(side_edge, triangle_count, std::array<std::uint32_t, 3>{});
  std::vector<std::uint8_t> contributes(triangle_count, 0);  // to pseudo-normal sums
  std::vector<Vector3d> corner_angles =                      // angle at v0, v1, v2
      geom::detail::huge_vector(triangle_count, Vector3d::Zero().eval());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangle_count, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t t = range.begin(); t != range.end(); ++t) {
                        const Eigen::Vector3i& tri = mesh.triangles[t];
                        const Vector3d& a = mesh.vertices[tri[0]];
                        const Vector3d& b = mesh.vertices[tri[1]];
                        const Vector3d& c = mesh.vertices[tri[2]];
                        contributes[t] = !is_degenerate(b - a, c - a);
                        corner_angles[t] =
                            Vector3d(angle_between(b - a, c - a), angle_between(c - b, a - b),
                                     angle_between(a - c, b - c));
                        for (int k = 0; k < 3; ++k) corner_vertex[t][k] = vertex_id[tri[k]];
                      }
                    });

  // Duplicates: same three positions as a lower-index triangle. Sorted by the two smaller
  // position ids (radix, stable), then the third compared inside each run.
  {
    std::vector<detail::MortonCode> keys =
        geom::detail::huge_vector(triangle_count, detail::MortonCode{});
    std::vector<std::uint32_t> largest(triangle_count);
    for (std::size_t t = 0; t < triangle_count; ++t) {
      std::array<std::uint32_t, 3> v = corner_vertex[t];
      std::sort(v.begin(), v.end());
      keys[t] = {(static_cast<std::uint64_t>(v[0]) << 32) | v[1], static_cast<std::uint32_t>(t)};
      largest[t] = v[2];
    }
    detail::radix_sort_by_key(keys);
    primary.resize(triangle_count);
    for (std::size_t begin = 0; begin < keys.size();) {
      std::size_t end = begin + 1;
      while (end < keys.size() && keys[end].first == keys[begin].first) ++end;
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t t = keys[k].second;
        primary[t] = t;
        for (std::size_t j = begin; j < k; ++j) {
          if (largest[keys[j].second] == largest[t]) {
            primary[t] = primary[keys[j].second];
            contributes[t] = 0;
            break;
          }
        }
      }
      begin = end;
    }
  }

  // Edge ids: unordered pairs of position ids.
  std::vector<detail::MortonCode> sides =
      geom::detail::huge_vector(3 * triangle_count, detail::MortonCode{});
  for (std::size_t t = 0; t < triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      sides[3 * t + k] = {edge_key(corner_vertex[t][k], corner_vertex[t][(k + 1) % 3]),
                          static_cast<std::uint32_t>(3 * t + k)};
    }
  }
  detail::radix_sort_by_key(sides);
  std::uint32_t edge_count = 0;
  for (std::size_t k = 0; k < sides.size(); ++k) {
    if (k > 0 && sides[k].first != sides[k - 1].first) ++edge_count;
    side_edge[sides[k].second / 3][sides[k].second % 3] = edge_count;
  }
  if (!sides.empty()) ++edge_count;

  // The sums are normalised in place.
  geom::detail::assign_on_huge_pages(edge_normals, edge_count, Vector3d::Zero().eval());
  geom::detail::assign_on_huge_pages(vertex_normals, vertex_count, Vector3d::Zero().eval());
  for (std::size_t t = 0; t < triangle_count; ++t) {
    if (!contributes[t]) continue;
    for (int k = 0; k < 3; ++k) {
      edge_normals[side_edge[t][k]] += face_normals[t];
      vertex_normals[corner_vertex[t][k]] += corner_angles[t][k] * face_normals[t];
    }
  }
  for (Vector3d& n : edge_normals) n = unit_or_zero(n, kVanishedSum);
  for (Vector3d& n : vertex_normals) n = unit_or_zero(n, kVanishedSum);
}

Vector3d C2MReference::Impl::vertex_pseudo_normal(int t, int corner) const {
  const Vector3d& n = vertex_normals[corner_vertex[t][corner]];
  return n.isZero() ? face_normals[t] : n;
}

Vector3d C2MReference::Impl::edge_pseudo_normal(int t, int side) const {
  const Vector3d& n = edge_normals[side_edge[t][side]];
  if (!n.isZero()) return n;
  const Vector3d ends = unit_or_zero(
      vertex_normals[corner_vertex[t][side]] + vertex_normals[corner_vertex[t][(side + 1) % 3]],
      kVanishedSum);
  return ends.isZero() ? face_normals[t] : ends;
}

// The Embree BVH and the pseudo-normals are independent: built side by side. The mesh is
// checked first (as MeshQuery would) so that the pseudo-normal pass may index freely.
C2MReference::C2MReference(const geom::Mesh& mesh, PseudoNormals pseudo_normals)
    : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw InputError("mesh", "no triangles");
  for (const Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw InputError("mesh", "a vertex has a non-finite coordinate");
  }
  const int vertex_count = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= vertex_count).any()) {
      throw InputError("mesh", "a triangle has a vertex index out of range");
    }
  }
  tbb::parallel_invoke([&] { impl_->query = std::make_unique<geom::MeshQuery>(mesh); },
                       [&] {
                         impl_->build_face_normals(mesh);
                         if (pseudo_normals == PseudoNormals::Build) {
                           std::call_once(impl_->pseudo_normals_once,
                                          [&] { impl_->build_pseudo_normals(mesh); });
                         }
                       });
  if (pseudo_normals == PseudoNormals::OnFirstUse) impl_->deferred_mesh = mesh;
  impl_->pseudo_normals_allowed = pseudo_normals != PseudoNormals::Never;
}

void C2MReference::prepare(SignRule rule) const {
  if (rule == SignRule::Robust) impl_->ensure_pseudo_normals();
}

C2MReference::~C2MReference() = default;
C2MReference::C2MReference(C2MReference&&) noexcept = default;
C2MReference& C2MReference::operator=(C2MReference&&) noexcept = default;

const geom::MeshQuery& C2MReference::query() const { return *impl_->query; }

std::size_t C2MReference::triangle_count() const { return impl_->face_normals.size(); }

Vector3d C2MReference::face_normal(int triangle) const {
  if (triangle < 0 || static_cast<std::size_t>(triangle) >= triangle_count()) {
    throw InputError("face_normal", "triangle index out of range");
  }
  return impl_->face_normals[triangle];
}

Vector3d C2MReference::pseudo_normal(int triangle, TriangleFeature feature) const {
  if (triangle < 0 || static_cast<std::size_t>(triangle) >= triangle_count()) {
    throw InputError("pseudo_normal", "triangle index out of range");
  }
  impl_->ensure_pseudo_normals();
  switch (feature) {
    case TriangleFeature::Face:
      // A duplicate (e.g. a flipped copy) answers with the normal of its first occurrence,
      // so that which of the coinciding triangles wins a tie cannot change the sign.
      return impl_->face_normals[impl_->primary[triangle]];
    case TriangleFeature::Edge0:
    case TriangleFeature::Edge1:
    case TriangleFeature::Edge2:
      return impl_->edge_pseudo_normal(
          triangle, static_cast<int>(feature) - static_cast<int>(TriangleFeature::Edge0));
    case TriangleFeature::Vertex0:
    case TriangleFeature::Vertex1:
    case TriangleFeature::Vertex2:
      return impl_->vertex_pseudo_normal(
          triangle, static_cast<int>(feature) - static_cast<int>(TriangleFeature::Vertex0));
  }
  return impl_->face_normals[triangle];
}

double C2MReference::signed_distance(const Vector3d& p, const geom::ClosestPoint& closest,
                                     SignRule rule) const {
  if (!(closest.distance > 0)) return 0.0;  // on the surface: +0
  if (closest.triangle < 0 || static_cast<std::size_t>(closest.triangle) >= triangle_count()) {
    throw InputError("signed_distance", "the closest point has no triangle of this mesh");
  }
  const Vector3d& normal = rule == SignRule::Robust
                               ? pseudo_normal(closest.triangle, closest.feature)
                               : impl_->face_normals[closest.triangle];
  return (p - closest.point).dot(normal) < 0 ? -closest.distance : closest.distance;
}

void c2m_distances(const std::vector<Vector3d>& compared, const C2MReference& reference,
                   const C2MOptions& options, DistanceField& out) {
  if (compared.empty()) throw InputError("c2m", "the compared cloud is empty");
  if (options.threads < 0) throw InputError("c2m", "threads is negative");
  if (!(options.max_distance >= 0)) throw InputError("c2m", "max_distance is negative or NaN");
  if (compared.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("c2m", "2^32 compared points or more");
  }
  for (const Vector3d& p : compared) {
    if (!p.allFinite()) throw InputError("c2m", "a compared point has a non-finite coordinate");
  }
  reference.prepare(options.sign);  // before the parallel loop, not inside it
  const std::size_t n = compared.size();
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  // The points go to MeshQuery in chunks of consecutive Morton order: each chunk is compact
  // in space (good seeds inside MeshQuery), and its ClosestPoint results (88 bytes a point)
  // reuse the same few MiB instead of faulting in ~90 MiB of fresh memory for 1M points.
  // The order first, the outputs after: its temporaries are gone before they are allocated.
  const std::vector<std::uint32_t> order =
      arena.execute([&] { return detail::morton_order(compared); });
  geom::detail::assign_on_huge_pages(out.c2m, n, 0.0);
  geom::detail::assign_on_huge_pages(out.c2m_signed, n, 0.0);
  geom::detail::assign_on_huge_pages(out.c2m_valid, n, std::uint8_t{0});
  std::vector<Vector3d> chunk;
  chunk.reserve(std::min(n, kChunkSize));
  for (std::size_t start = 0; start < n; start += kChunkSize) {
    const std::size_t end = std::min(n, start + kChunkSize);
    chunk.clear();
    for (std::size_t k = start; k < end; ++k) chunk.push_back(compared[order[k]]);
    const std::vector<geom::ClosestPoint> closest =
        reference.query().closest_points(chunk, options.max_distance, options.threads,
                                         geom::QueryOrder::AsGiven);  // already in Morton order
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, closest.size(), 4096),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t k = range.begin(); k != range.end(); ++k) {
                            const geom::ClosestPoint& c = closest[k];
                            if (c.triangle < 0) continue;
                            const std::uint32_t i = order[start + k];
                            out.c2m[i] = c.distance;
                            out.c2m_signed[i] =
                                reference.signed_distance(chunk[k], c, options.sign);
                            out.c2m_valid[i] = 1;
                          }
                        });
    });
    if (options.progress) options.progress(end, n);
  }
}

void c2m_distances(const std::vector<Vector3d>& compared, const geom::Mesh& reference,
                   const C2MOptions& options, DistanceField& out) {
  if (compared.empty()) throw InputError("c2m", "the compared cloud is empty");
  if (options.threads < 0) throw InputError("c2m", "threads is negative");
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  const C2MReference prepared =
      arena.execute([&] { return C2MReference(reference, options.sign == SignRule::Robust); });
  c2m_distances(compared, prepared, options, out);
}

}  // namespace tactile::eval
