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

// Which face normals sum to the pseudo-normal of a triangle's side (edge), for the common
// cases without storing a normal per edge (3M edges of a 2M-triangle mesh: 72 MB): the
// edge's contributing triangles are this one alone (kSideAlone) or this one and one other
// (that triangle's index). Every other case (no contributing triangle, only others, three
// or more) stores its normalised sum in a table, flagged by kSideInTable.
constexpr std::uint32_t kSideAlone = 0xffffffffu;
constexpr std::uint32_t kSideInTable = 0x80000000u;

Vector3d face_normal_of(const std::array<Vector3d, 3>& corner) {
  return unit_or_zero((corner[1] - corner[0]).cross(corner[2] - corner[0]), 0.0);
}

}  // namespace

// Face normals are not stored (2M triangles: 48 MB): each is recomputed, bit for bit the
// same, from the corners MeshQuery keeps anyway.
struct C2MReference::Impl {
  std::unique_ptr<geom::MeshQuery> query;
  std::vector<std::uint32_t> primary;  // lowest-index triangle on the same positions
  std::vector<std::array<std::uint32_t, 3>> corner_vertex;  // position id of v0, v1, v2
  std::vector<std::array<std::uint32_t, 3>> side_mate;      // kSideAlone, a triangle, or table
  std::vector<Vector3d> edge_table;                         // unit or zero
  std::vector<Vector3d> vertex_normals;                     // unit or zero, by position id

  Vector3d face_normal(std::size_t t) const {
    return face_normal_of(query->triangle_corners(static_cast<int>(t)));
  }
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

 private:
  void link_edges(const geom::Mesh& mesh, const std::vector<std::uint8_t>& contributes);
};

namespace {

Vector3d mesh_face_normal(const geom::Mesh& mesh, std::size_t t) {
  const Eigen::Vector3i& tri = mesh.triangles[t];
  return face_normal_of({mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]});
}

}  // namespace

void C2MReference::Impl::build_pseudo_normals(const geom::Mesh& mesh) {
  const std::size_t triangle_count = mesh.triangles.size();
  const std::vector<std::uint32_t> vertex_id = position_ids(mesh.vertices);
  const std::size_t vertex_count = mesh.vertices.size();  // normals indexed by position id

  // Fresh memory is costly to fault in (see huge_pages.hpp): every array of ~200k+
  // entries goes on huge pages.
  geom::detail::assign_on_huge_pages(corner_vertex, triangle_count, std::array<std::uint32_t, 3>{});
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

  // The sums are normalised in place. The angles are freed before the edges are linked:
  // the build runs beside Embree's, and its peak adds to the whole command's.
  geom::detail::assign_on_huge_pages(vertex_normals, vertex_count, Vector3d::Zero().eval());
  for (std::size_t t = 0; t < triangle_count; ++t) {
    if (!contributes[t]) continue;
    const Vector3d normal = mesh_face_normal(mesh, t);
    for (int k = 0; k < 3; ++k) vertex_normals[corner_vertex[t][k]] += corner_angles[t][k] * normal;
  }
  for (Vector3d& n : vertex_normals) n = unit_or_zero(n, kVanishedSum);
  std::vector<Vector3d>().swap(corner_angles);
  link_edges(mesh, contributes);
}

// Edges are unordered pairs of position ids. Each side learns which triangles' normals sum
// to its edge's pseudo-normal (see kSideAlone); the sum runs over the contributing
// triangles in ascending index, as one stored sum per edge would. The sides are grouped by
// a counting sort on the edge's lower position id (ascending side inside each bucket), then
// a stable sort by the upper one inside each (small) bucket: 28 bytes a triangle, where a
// radix sort of 16-byte (edge, side) pairs took 96.
void C2MReference::Impl::link_edges(const geom::Mesh& mesh,
                                    const std::vector<std::uint8_t>& contributes) {
  const std::size_t triangle_count = corner_vertex.size();
  if (3 * triangle_count >= std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("mesh", "too many triangles for the pseudo-normals (3 sides each < 2^32)");
  }
  const auto end_of = [&](std::uint32_t side, bool upper) {
    const std::array<std::uint32_t, 3>& v = corner_vertex[side / 3];
    const std::uint32_t a = v[side % 3];
    const std::uint32_t b = v[(side % 3 + 1) % 3];
    return upper ? std::max(a, b) : std::min(a, b);
  };
  std::vector<std::uint32_t> bucket_start(vertex_normals.size() + 1, 0);
  for (std::uint32_t side = 0; side < 3 * triangle_count; ++side) {
    ++bucket_start[end_of(side, false) + 1];
  }
  for (std::size_t v = 1; v < bucket_start.size(); ++v) bucket_start[v] += bucket_start[v - 1];
  std::vector<std::uint32_t> sides =
      geom::detail::huge_vector(3 * triangle_count, std::uint32_t{0});
  {
    std::vector<std::uint32_t> cursor(bucket_start.begin(), bucket_start.end() - 1);
    for (std::uint32_t side = 0; side < 3 * triangle_count; ++side) {
      sides[cursor[end_of(side, false)]++] = side;
    }
  }
  geom::detail::assign_on_huge_pages(side_mate, triangle_count, std::array<std::uint32_t, 3>{});
  std::vector<std::uint32_t> summed;  // the contributing triangles of one edge
  for (std::size_t v = 0; v + 1 < bucket_start.size(); ++v) {
    const auto bucket_begin = sides.begin() + bucket_start[v];
    const auto bucket_end = sides.begin() + bucket_start[v + 1];
    std::stable_sort(bucket_begin, bucket_end, [&](std::uint32_t x, std::uint32_t y) {
      return end_of(x, true) < end_of(y, true);
    });
    for (auto begin = bucket_begin; begin != bucket_end;) {
      auto end = begin + 1;
      while (end != bucket_end && end_of(*end, true) == end_of(*begin, true)) ++end;
      summed.clear();
      for (auto k = begin; k != end; ++k) {
        const std::uint32_t t = *k / 3;
        if (contributes[t] && (summed.empty() || summed.back() != t)) summed.push_back(t);
      }
      std::uint32_t table_entry = kSideAlone;  // not made yet
      for (auto k = begin; k != end; ++k) {
        const std::uint32_t t = *k / 3;
        std::uint32_t& mate = side_mate[t][*k % 3];
        if (summed.size() == 1 && summed[0] == t) {
          mate = kSideAlone;
        } else if (summed.size() == 2 && (summed[0] == t || summed[1] == t)) {
          mate = summed[0] == t ? summed[1] : summed[0];
        } else {
          if (table_entry == kSideAlone) {
            if (edge_table.size() >= kSideInTable - 1) {
              throw Error("c2m", "too many irregular edges");
            }
            Vector3d sum = Vector3d::Zero();
            for (const std::uint32_t u : summed) sum += mesh_face_normal(mesh, u);
            table_entry = kSideInTable | static_cast<std::uint32_t>(edge_table.size());
            edge_table.push_back(unit_or_zero(sum, kVanishedSum));
          }
          mate = table_entry;
        }
      }
      begin = end;
    }
  }
}

Vector3d C2MReference::Impl::vertex_pseudo_normal(int t, int corner) const {
  const Vector3d& n = vertex_normals[corner_vertex[t][corner]];
  return n.isZero() ? face_normal(t) : n;
}

Vector3d C2MReference::Impl::edge_pseudo_normal(int t, int side) const {
  const std::uint32_t mate = side_mate[t][side];
  Vector3d n;
  if (mate == kSideAlone) {
    n = unit_or_zero(Vector3d::Zero() + face_normal(t), kVanishedSum);
  } else if (mate & kSideInTable) {
    n = edge_table[mate & ~kSideInTable];
  } else {
    const std::uint32_t first = std::min<std::uint32_t>(t, mate);
    const std::uint32_t second = std::max<std::uint32_t>(t, mate);
    n = unit_or_zero(Vector3d::Zero() + face_normal(first) + face_normal(second), kVanishedSum);
  }
  if (!n.isZero()) return n;
  const Vector3d ends = unit_or_zero(
      vertex_normals[corner_vertex[t][side]] + vertex_normals[corner_vertex[t][(side + 1) % 3]],
      kVanishedSum);
  return ends.isZero() ? face_normal(t) : ends;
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

std::size_t C2MReference::triangle_count() const { return impl_->query->triangle_count(); }

Vector3d C2MReference::face_normal(int triangle) const {
  if (triangle < 0 || static_cast<std::size_t>(triangle) >= triangle_count()) {
    throw InputError("face_normal", "triangle index out of range");
  }
  return impl_->face_normal(static_cast<std::size_t>(triangle));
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
      return impl_->face_normal(impl_->primary[triangle]);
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
  return impl_->face_normal(static_cast<std::size_t>(triangle));
}

double C2MReference::signed_distance(const Vector3d& p, const geom::ClosestPoint& closest,
                                     SignRule rule) const {
  if (!(closest.distance > 0)) return 0.0;  // on the surface: +0
  if (closest.triangle < 0 || static_cast<std::size_t>(closest.triangle) >= triangle_count()) {
    throw InputError("signed_distance", "the closest point has no triangle of this mesh");
  }
  const Vector3d normal = rule == SignRule::Robust
                              ? pseudo_normal(closest.triangle, closest.feature)
                              : impl_->face_normal(static_cast<std::size_t>(closest.triangle));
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
