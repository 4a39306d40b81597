#include "tactile/eval/c2m.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <utility>

#include "huge_pages.hpp"
#include "morton_order.hpp"
#include "tactile/geom/error.hpp"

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

bool lexicographic_less(const Vector3d& a, const Vector3d& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

// Ids that are equal exactly for vertices at the same position (-0 equals +0).
std::vector<std::uint32_t> position_ids(const std::vector<Vector3d>& vertices) {
  std::vector<std::uint32_t> order(vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (lexicographic_less(vertices[a], vertices[b])) return true;
    if (lexicographic_less(vertices[b], vertices[a])) return false;
    return a < b;
  });
  std::vector<std::uint32_t> id(vertices.size());
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && lexicographic_less(vertices[order[k - 1]], vertices[order[k]])) ++next;
    id[order[k]] = next;
  }
  return id;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

}  // namespace

struct C2MReference::Impl {
  explicit Impl(const geom::Mesh& mesh) : query(mesh) {}

  geom::MeshQuery query;               // validates the mesh first
  std::vector<Vector3d> face_normals;  // unit, from the winding (zero if none)
  std::vector<std::uint32_t> primary;  // lowest-index triangle on the same positions
  std::vector<std::array<std::uint32_t, 3>> corner_vertex;  // position id of v0, v1, v2
  std::vector<std::array<std::uint32_t, 3>> side_edge;      // edge id of edges 0, 1, 2
  std::vector<Vector3d> vertex_normals;                     // unit or zero, by position id
  std::vector<Vector3d> edge_normals;                       // unit or zero, by edge id

  void build(const geom::Mesh& mesh);
  Vector3d edge_pseudo_normal(int t, int side) const;
  Vector3d vertex_pseudo_normal(int t, int corner) const;
};

void C2MReference::Impl::build(const geom::Mesh& mesh) {
  const std::size_t triangle_count = mesh.triangles.size();
  const std::vector<std::uint32_t> vertex_id = position_ids(mesh.vertices);
  const std::uint32_t vertex_count =
      vertex_id.empty() ? 0 : *std::max_element(vertex_id.begin(), vertex_id.end()) + 1;

  face_normals.resize(triangle_count);
  corner_vertex.resize(triangle_count);
  side_edge.resize(triangle_count);
  std::vector<std::uint8_t> contributes(triangle_count, 0);  // to pseudo-normal sums
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Vector3d ab = mesh.vertices[tri[1]] - mesh.vertices[tri[0]];
    const Vector3d ac = mesh.vertices[tri[2]] - mesh.vertices[tri[0]];
    face_normals[t] = unit_or_zero(ab.cross(ac), 0.0);
    contributes[t] = !is_degenerate(ab, ac);
    for (int k = 0; k < 3; ++k) corner_vertex[t][k] = vertex_id[tri[k]];
  }

  // Duplicates: same three positions as a lower-index triangle.
  {
    std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keys(triangle_count);
    for (std::size_t t = 0; t < triangle_count; ++t) {
      std::array<std::uint32_t, 3> key = corner_vertex[t];
      std::sort(key.begin(), key.end());
      keys[t] = {key, static_cast<std::uint32_t>(t)};
    }
    tbb::parallel_sort(keys.begin(), keys.end());
    primary.resize(triangle_count);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const bool duplicate = k > 0 && keys[k].first == keys[k - 1].first;
      primary[keys[k].second] = duplicate ? primary[keys[k - 1].second] : keys[k].second;
      if (duplicate) contributes[keys[k].second] = 0;
    }
  }

  // Edge ids: unordered pairs of position ids.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sides(3 * triangle_count);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      sides[3 * t + k] = {edge_key(corner_vertex[t][k], corner_vertex[t][(k + 1) % 3]),
                          static_cast<std::uint32_t>(3 * t + k)};
    }
  }
  tbb::parallel_sort(sides.begin(), sides.end());
  std::uint32_t edge_count = 0;
  for (std::size_t k = 0; k < sides.size(); ++k) {
    if (k > 0 && sides[k].first != sides[k - 1].first) ++edge_count;
    side_edge[sides[k].second / 3][sides[k].second % 3] = edge_count;
  }
  if (!sides.empty()) ++edge_count;

  std::vector<Vector3d> edge_sums(edge_count, Vector3d::Zero());
  std::vector<Vector3d> vertex_sums(vertex_count, Vector3d::Zero());
  for (std::size_t t = 0; t < triangle_count; ++t) {
    if (!contributes[t]) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      edge_sums[side_edge[t][k]] += face_normals[t];
      const Vector3d& corner = mesh.vertices[tri[k]];
      const double angle = angle_between(mesh.vertices[tri[(k + 1) % 3]] - corner,
                                         mesh.vertices[tri[(k + 2) % 3]] - corner);
      vertex_sums[corner_vertex[t][k]] += angle * face_normals[t];
    }
  }
  edge_normals.resize(edge_count);
  for (std::size_t e = 0; e < edge_count; ++e) {
    edge_normals[e] = unit_or_zero(edge_sums[e], kVanishedSum);
  }
  vertex_normals.resize(vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    vertex_normals[v] = unit_or_zero(vertex_sums[v], kVanishedSum);
  }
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

C2MReference::C2MReference(const geom::Mesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {
  impl_->build(mesh);
}

C2MReference::~C2MReference() = default;
C2MReference::C2MReference(C2MReference&&) noexcept = default;
C2MReference& C2MReference::operator=(C2MReference&&) noexcept = default;

const geom::MeshQuery& C2MReference::query() const { return impl_->query; }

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
  const Vector3d normal = rule == SignRule::Robust
                              ? pseudo_normal(closest.triangle, closest.feature)
                              : face_normal(closest.triangle);
  return (p - closest.point).dot(normal) < 0 ? -closest.distance : closest.distance;
}

void c2m_distances(const std::vector<Vector3d>& compared, const C2MReference& reference,
                   const C2MOptions& options, DistanceField& out) {
  if (compared.empty()) throw InputError("c2m", "the compared cloud is empty");
  if (options.threads < 0) throw InputError("c2m", "threads is negative");
  if (!(options.max_distance >= 0)) throw InputError("c2m", "max_distance is negative or NaN");
  for (const Vector3d& p : compared) {
    if (!p.allFinite()) throw InputError("c2m", "a compared point has a non-finite coordinate");
  }
  const std::size_t n = compared.size();
  detail::assign_on_huge_pages(out.c2m, n, 0.0);
  detail::assign_on_huge_pages(out.c2m_signed, n, 0.0);
  detail::assign_on_huge_pages(out.c2m_valid, n, std::uint8_t{0});
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  // The points go to MeshQuery in chunks of consecutive Morton order: each chunk is compact
  // in space (good seeds inside MeshQuery), and its ClosestPoint results (88 bytes a point)
  // reuse the same few MiB instead of faulting in ~90 MiB of fresh memory for 1M points.
  const std::vector<std::uint32_t> order =
      arena.execute([&] { return detail::morton_order(compared); });
  std::vector<Vector3d> chunk;
  chunk.reserve(std::min(n, kChunkSize));
  for (std::size_t start = 0; start < n; start += kChunkSize) {
    const std::size_t end = std::min(n, start + kChunkSize);
    chunk.clear();
    for (std::size_t k = start; k < end; ++k) chunk.push_back(compared[order[k]]);
    const std::vector<geom::ClosestPoint> closest =
        reference.query().closest_points(chunk, options.max_distance, options.threads);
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
  }
}

void c2m_distances(const std::vector<Vector3d>& compared, const geom::Mesh& reference,
                   const C2MOptions& options, DistanceField& out) {
  if (compared.empty()) throw InputError("c2m", "the compared cloud is empty");
  const C2MReference prepared(reference);
  c2m_distances(compared, prepared, options, out);
}

}  // namespace tactile::eval
