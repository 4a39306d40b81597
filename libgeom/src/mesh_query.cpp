#include "tactile/geom/mesh_query.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>

#include "float_rounding.hpp"
#include "indexed_triangles.hpp"
#include "spatial_order.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"
#include "triangle_block.hpp"

namespace tactile::geom {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Embree rejects query points and rays beyond its FLT_LARGE (1.8e19); stay well inside.
constexpr double kMaxCoordinate = 1e18;

// Slack that makes float culling conservative for double distances. Rounding a coordinate
// to float moves it by at most 2^-24 of its magnitude, so the distance from the float query
// point to the float triangle exceeds the double distance by less than
// sqrt(3) 2^-24 (|p|max + |v|max) < 2^-22 (|p|max + |v|max); Embree's own float arithmetic
// on boxes adds a few ulp. 2^-20 (absolute, on the coordinate scale, and relative) leaves
// a factor of four on top, and costs nothing measurable in culling.
constexpr double kFloatSlack = 1.0 / (1 << 20);

// A ray passing closer than this (in barycentric units) to an edge of the triangle Embree
// hit is re-intersected in double with the neighbouring triangles too.
constexpr double kEdgeBand = 1e-9;

// How many queries ahead closest_points prefetches its scattered inputs and outputs.
constexpr std::size_t kPrefetchDistance = 8;

// Rounding of double Moller-Trumbore barycentrics: a ray through a vertex or along an
// edge misses every incident triangle by ~1e-16; such near-hits count as hits.
constexpr double kBarycentricTolerance = 1e-10;

// ---------------------------------------------------------------------------------------
// Embree device and errors

// Embree reports errors through a callback on the thread that caused them; keep the text
// there and turn it into a tactile::Error after the call (exceptions must not unwind
// through Embree's C interface).
thread_local std::string embree_error_text;

void record_embree_error(void*, RTCError, const char* text) {
  embree_error_text = text ? text : "unknown error";
}

void throw_on_embree_error(RTCDevice device, const char* step) {
  if (rtcGetDeviceError(device) == RTC_ERROR_NONE) return;
  throw Error("embree", std::string(step) + " failed: " + embree_error_text);
}

// One device for the process: Embree recommends a single device per application, and a
// device per MeshQuery would cost its setup on every construction. Queries on committed
// scenes are thread safe. Scenes hold a reference to the device, so it outlives them.
class SharedDevice {
 public:
  SharedDevice() : device_(rtcNewDevice(nullptr)) {
    if (!device_) {
      throw Error("embree", "cannot create a device (error " +
                                std::to_string(rtcGetDeviceError(nullptr)) + ")");
    }
    rtcSetDeviceErrorFunction(device_, record_embree_error, nullptr);
  }
  ~SharedDevice() { rtcReleaseDevice(device_); }
  SharedDevice(const SharedDevice&) = delete;
  SharedDevice& operator=(const SharedDevice&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_;
};

RTCDevice shared_device() {
  static const SharedDevice device;
  return device.get();
}

// ---------------------------------------------------------------------------------------
// Float conversions that never lose a double answer

// Float radius that keeps every triangle within double distance d of the query in reach
// of Embree's float culling; `scale` is the largest coordinate magnitude involved.
float conservative_radius(double d, double scale) {
  if (std::isinf(d)) return std::numeric_limits<float>::infinity();
  return detail::round_up_to_float((d + kFloatSlack * scale) * (1 + kFloatSlack));
}

double max_abs(const Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

bool is_valid_coordinate(const Vector3d& v) {
  return v.allFinite() && max_abs(v) <= kMaxCoordinate;
}

void require_valid_point(const Vector3d& p, const char* where, const char* what) {
  if (!is_valid_coordinate(p)) {
    throw InputError(where, std::string(what) + " is not finite or beyond 1e18 mm");
  }
}

// ---------------------------------------------------------------------------------------
// Double-precision ray-triangle intersection

// Moller & Trumbore (1997), "Fast, minimum storage ray-triangle intersection", without the
// early outs: the ray o + t d meets the plane of (v0, v1, v2) at
// (1 - u - v) v0 + u v1 + v v2. valid is false when the ray is parallel to the plane or the
// triangle is degenerate.
struct RayPlaneHit {
  bool valid = false;
  double t = kInf, u = 0, v = 0;
  // Inside the triangle shrunk by `band` (grown by -band when band < 0).
  bool inside(double band) const { return valid && u >= band && v >= band && u + v <= 1 - band; }
  // Moves (u, v) onto the nearest point of the triangle's parameter domain.
  void clamp_to_triangle() {
    u = std::max(u, 0.0);
    v = std::max(v, 0.0);
    if (u + v > 1) {
      u /= u + v;
      v = 1 - u;
    }
  }
};

RayPlaneHit moller_trumbore(const Vector3d& o, const Vector3d& d, const Vector3d& v0,
                            const Vector3d& v1, const Vector3d& v2) {
  const Vector3d e1 = v1 - v0;
  const Vector3d e2 = v2 - v0;
  const Vector3d pvec = d.cross(e2);
  const double det = e1.dot(pvec);
  RayPlaneHit h;
  if (det == 0 || !std::isfinite(det)) return h;
  const double inv_det = 1.0 / det;
  const Vector3d tvec = o - v0;
  const Vector3d qvec = tvec.cross(e1);
  h.valid = true;
  h.u = tvec.dot(pvec) * inv_det;
  h.v = d.dot(qvec) * inv_det;
  h.t = e2.dot(qvec) * inv_det;
  return h;
}

// ---------------------------------------------------------------------------------------
// Point-query callbacks

using TriangleCorners = std::array<Vector3d, 3>;

// Squared distance beyond which a triangle's double bounding box proves that the triangle
// cannot beat (or tie) a candidate at distance d: the box distance is a lower bound of the
// triangle distance, and the slack covers the rounding of both computations (relative
// 1e-12, absolute 64 ulp of the coordinate scale), so no exact answer is ever culled.
double box_cull_d2(double d, double scale) {
  if (std::isinf(d)) return kInf;
  const double bound = d * (1 + 1e-12) + 64 * std::numeric_limits<double>::epsilon() * scale;
  return bound * bound;
}

// A triangle kept by a closest-point search's first pass, with a lower bound of its squared
// distance.
struct ClosestPointCandidate {
  double lower2;
  int triangle;
  bool operator<(const ClosestPointCandidate& o) const {
    return lower2 < o.lower2 || (lower2 == o.lower2 && triangle < o.triangle);
  }
};

// State of one closest-point search: the best candidate so far under the order
// (double squared distance, triangle index), which makes the answer the unique minimum
// over all triangles whatever order they are visited in.
class ClosestPointSearch {
 public:
  ClosestPointSearch(const detail::IndexedTriangles* geometry, const detail::TriangleBlock* blocks,
                     std::vector<ClosestPointCandidate>* candidates, const Vector3d& p,
                     double max_distance, double scale)
      : geometry_(geometry),
        blocks_(blocks),
        candidates_(candidates),
        p_(p),
        max_distance_(max_distance),
        scale_(scale),
        cull_d2_(box_cull_d2(max_distance, scale)) {}

  // Evaluates triangle t in double; true when it became the best candidate.
  bool consider(int t) {
    const TriangleCorners c = geometry_->corners(static_cast<std::size_t>(t));
    // The float screen keeps a triangle or two; the double box rejects what it can cheaply.
    const Vector3d lo = c[0].cwiseMin(c[1]).cwiseMin(c[2]);
    const Vector3d hi = c[0].cwiseMax(c[1]).cwiseMax(c[2]);
    const Vector3d gap = (lo - p_).cwiseMax(p_ - hi).cwiseMax(0.0);
    if (gap.squaredNorm() > cull_d2_) return false;
    const TrianglePoint q = closest_point_on_triangle(p_, c[0], c[1], c[2]);
    const double d2 = (p_ - q.point).squaredNorm();
    const bool better = d2 < best_d2_ || (d2 == best_d2_ && t < best_triangle_);
    if (!better) return false;
    const double d = std::sqrt(d2);
    if (!(d <= max_distance_)) return false;
    best_d2_ = d2;
    cull_d2_ = box_cull_d2(d, scale_);
    best_triangle_ = t;
    best_point_ = q;
    return true;
  }

  // First pass, during the traversal: block b's float distances, each within slack2 of
  // the exact one (triangle_block.hpp). A triangle whose lower end exceeds the least upper
  // end seen so far cannot win; the others are kept for the exact pass. True when the upper
  // bound of the answer shrank.
  bool screen_block(unsigned b) {
    if (b == seed_block_) return false;  // screened before the traversal
    const detail::TriangleBlock& block = blocks_[b];
    // Embree calls for every block of a leaf its sphere meets: the block's own box first.
    double gap2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double gap = std::max({static_cast<double>(block.lo[i]) - p_[i], 0.0,
                                   p_[i] - static_cast<double>(block.hi[i])});
      gap2 += gap * gap;
    }
    if (gap2 > std::min(upper2_, cull_d2_) * (1 + 1e-9)) return false;
    float lower2[detail::kBlockLanes];
    const double upper_before = upper2_;
    unsigned keep = detail::screen_block(block, p_, cull_d2_, &upper2_, lower2);
    while (keep != 0) {
      const int k = __builtin_ctz(keep);
      keep &= keep - 1;
      candidates_->push_back({static_cast<double>(lower2[k]), block.id[k]});
    }
    return upper2_ < upper_before;
  }

  void screen_seed_block(unsigned b) {
    screen_block(b);
    seed_block_ = b;
  }

  // Second pass: the kept triangles in increasing order of their lower bound, exactly, until
  // the next lower bound exceeds the best exact distance (with its tie slack).
  void finish() {
    std::sort(candidates_->begin(), candidates_->end());
    for (const ClosestPointCandidate& c : *candidates_) {
      if (c.lower2 > cull_d2_) break;
      consider(c.triangle);
    }
  }

  // Float radius of Embree's query sphere that still reaches every possible winner: the
  // best exact distance so far, or the least float upper bound.
  float radius() const {
    const double exact = best_triangle_ < 0 ? max_distance_ : std::sqrt(best_d2_);
    return conservative_radius(std::min(exact, std::sqrt(upper2_)), scale_);
  }

  ClosestPoint result() const {
    ClosestPoint r;
    if (best_triangle_ < 0) return r;
    r.distance = std::sqrt(best_d2_);
    r.point = best_point_.point;
    r.triangle = best_triangle_;
    r.feature = best_point_.feature;
    r.barycentric = best_point_.barycentric;
    return r;
  }

 private:
  const detail::IndexedTriangles* geometry_;
  const detail::TriangleBlock* blocks_;
  std::vector<ClosestPointCandidate>*
      candidates_;             // the first pass's survivors (a per-thread buffer)
  double upper2_ = kInf;       // least float upper bound of a squared distance
  unsigned seed_block_ = ~0u;  // the block screened before the traversal
  Vector3d p_;
  double max_distance_;
  double scale_;  // largest coordinate magnitude of mesh and query
  double cull_d2_;
  double best_d2_ = kInf;
  int best_triangle_ = -1;
  TrianglePoint best_point_;
};

// Called by Embree for every block of triangles whose float bounds meet the query sphere:
// the block's float distances screen its triangles, and the sphere shrinks to (a hair
// above) the least upper bound so far.
bool visit_closest_point_candidate(RTCPointQueryFunctionArguments* args) {
  auto& search = *static_cast<ClosestPointSearch*>(args->userPtr);
  if (!search.screen_block(args->primID)) return false;
  const float radius = search.radius();
  if (!(radius < args->query->radius)) return false;
  args->query->radius = radius;
  return true;  // tells Embree the query sphere shrank
}

// Embree's bounds of user primitive (block) primID: its float box, rounded outwards.
void block_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* blocks = static_cast<const detail::TriangleBlock*>(args->geometryUserPtr);
  const detail::TriangleBlock& b = blocks[args->primID];
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lo[0], out->lower_y = b.lo[1], out->lower_z = b.lo[2];
  out->upper_x = b.hi[0], out->upper_y = b.hi[1], out->upper_z = b.hi[2];
}

bool collect_candidate(RTCPointQueryFunctionArguments* args) {
  static_cast<std::vector<int>*>(args->userPtr)->push_back(static_cast<int>(args->primID));
  return false;
}

// Intersection context that records every triangle a ray crosses (is_inside).
struct CrossingRecorder {
  RTCIntersectContext context;  // first member: Embree hands back a pointer to it
  std::vector<unsigned>* triangles;
};

void record_crossing(const RTCFilterFunctionNArguments* args) {
  auto* recorder = reinterpret_cast<CrossingRecorder*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    recorder->triangles->push_back(RTCHitN_primID(args->hit, args->N, i));
    args->valid[i] = 0;  // reject the hit so that traversal goes on to the next one
  }
}

RTCRay make_ray(const Vector3d& origin, const Vector3d& unit_direction, float tfar) {
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x());
  ray.org_y = static_cast<float>(origin.y());
  ray.org_z = static_cast<float>(origin.z());
  ray.tnear = 0.0f;
  ray.dir_x = static_cast<float>(unit_direction.x());
  ray.dir_y = static_cast<float>(unit_direction.y());
  ray.dir_z = static_cast<float>(unit_direction.z());
  ray.time = 0.0f;
  ray.tfar = tfar;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  return ray;
}

Vector3d unit_direction(const Vector3d& direction, const char* where) {
  const double length = direction.norm();
  if (!direction.allFinite() || !(length > 0) || !std::isfinite(length)) {
    throw InputError(where, "ray direction is zero or not finite");
  }
  return direction / length;
}

void require_valid_ray(const Vector3d& origin, const Vector3d& direction, const char* where) {
  require_valid_point(origin, where, "ray origin");
  unit_direction(direction, where);
}

}  // namespace

// ---------------------------------------------------------------------------------------

struct MeshQuery::Impl {
  // The double geometry, indexed as the mesh was (indexed_triangles.hpp).
  detail::IndexedTriangles geometry;
  double scale = 0;  // largest vertex coordinate magnitude
  // Closest points: the triangles in blocks of eight (triangle_block.hpp), one Embree user
  // primitive a block, built with the index.
  std::vector<detail::TriangleBlock> blocks;
  std::vector<std::uint32_t> block_of;  // triangle -> its block
  RTCScene point_scene = nullptr;
  // Rays: Embree's own triangles, built on the first ray query (C2M never needs them).
  mutable std::once_flag ray_scene_once;
  mutable RTCScene ray_scene = nullptr;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (point_scene) rtcReleaseScene(point_scene);
    if (ray_scene) rtcReleaseScene(ray_scene);
  }

  void build_point_scene();
  void build_ray_scene() const;
  RTCScene rays() const {
    std::call_once(ray_scene_once, [this] { build_ray_scene(); });
    return ray_scene;
  }
  RayHit cast(const Vector3d& origin, const Vector3d& direction, double t_max) const;
  RayHit refine_in_double(const Vector3d& origin, const Vector3d& direction, double t_max,
                          int embree_triangle, float embree_t) const;
  ClosestPoint closest(const Vector3d& p, double max_distance, int seed_triangle,
                       std::vector<ClosestPointCandidate>& candidates) const;
  int crossing_count(const Vector3d& p, const Vector3d& direction) const;
  RayPlaneHit intersect(const Vector3d& o, const Vector3d& d, int t) const {
    const TriangleCorners c = geometry.corners(static_cast<std::size_t>(t));
    return moller_trumbore(o, d, c[0], c[1], c[2]);
  }
};

namespace {

void validate_mesh(const Mesh& mesh) {
  if (mesh.triangles.empty()) throw InputError("mesh", "has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!is_valid_coordinate(mesh.vertices[i])) {
      throw InputError("mesh", "vertex " + std::to_string(i) + " is not finite or beyond 1e18 mm");
    }
  }
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const long long index = mesh.triangles[t][k];
      if (index < 0 || index >= n) {
        throw InputError("mesh",
                         "triangle " + std::to_string(t) + " has a vertex index out of range");
      }
    }
  }
}

}  // namespace

namespace {

// Creates a scene and attaches `geometry` (released here either way); throws
// tactile::Error("embree", ...) when Embree reports an error.
RTCScene commit_scene(RTCDevice device, RTCGeometry geometry, RTCSceneFlags flags,
                      RTCBuildQuality quality) {
  RTCScene scene = rtcNewScene(device);
  if (!scene) {
    rtcReleaseGeometry(geometry);
    throw_on_embree_error(device, "rtcNewScene");
    throw Error("embree", "rtcNewScene returned no scene");
  }
  rtcSetSceneFlags(scene, flags);
  rtcSetSceneBuildQuality(scene, quality);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);  // the scene keeps it
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    rtcReleaseScene(scene);
    throw Error("embree", "building the BVH failed: " + embree_error_text);
  }
  return scene;
}

}  // namespace

void MeshQuery::Impl::build_point_scene() {
  const RTCDevice device = shared_device();
  RTCGeometry user = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  throw_on_embree_error(device, "rtcNewGeometry");
  rtcSetGeometryUserPrimitiveCount(user, static_cast<unsigned>(blocks.size()));
  rtcSetGeometryUserData(user, blocks.data());
  rtcSetGeometryBoundsFunction(user, block_bounds, blocks.data());
  point_scene = commit_scene(device, user, RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_MEDIUM);
}

void MeshQuery::Impl::build_ray_scene() const {
  const RTCDevice device = shared_device();
  RTCGeometry triangles = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  throw_on_embree_error(device, "rtcNewGeometry");
  rtcSetGeometryBuildQuality(triangles, RTC_BUILD_QUALITY_HIGH);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(triangles, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               geometry.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(triangles, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), geometry.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(triangles);
    throw_on_embree_error(device, "rtcSetNewGeometryBuffer");
    throw Error("embree", "rtcSetNewGeometryBuffer returned no buffer");
  }
  for (std::size_t i = 0; i < geometry.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(geometry.vertices[i][k]);
  }
  for (std::size_t t = 0; t < geometry.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      indices[3 * t + k] = static_cast<unsigned>(geometry.triangles[t][k]);
  }
  // Compact: 63 MB less at the peak of a 10M-point C2M against 2M triangles when C2M still
  // used this scene (821 MB instead of 884), no slower (doc/benchmarks.md).
  ray_scene =
      commit_scene(device, triangles,
                   static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT |
                                              RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION),
                   RTC_BUILD_QUALITY_HIGH);
}

RayHit MeshQuery::Impl::cast(const Vector3d& origin, const Vector3d& direction,
                             double t_max) const {
  const double ray_scale = scale + max_abs(origin);
  RTCRayHit query;
  query.ray = make_ray(origin, direction, conservative_radius(t_max, ray_scale));
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.primID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(rays(), &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return RayHit{};
  return refine_in_double(origin, direction, t_max, static_cast<int>(query.hit.primID),
                          query.ray.tfar);
}

// Embree's float hit names a triangle; the answer is recomputed in double on it. Near its
// edges (or when the double ray misses it by rounding) the triangles around the float hit
// point are intersected in double as well; of those hit within kBarycentricTolerance the
// nearest, then the lowest-index one wins, and its (u, v) are clamped into the triangle.
RayHit MeshQuery::Impl::refine_in_double(const Vector3d& origin, const Vector3d& direction,
                                         double t_max, int embree_triangle, float embree_t) const {
  int triangle = embree_triangle;
  RayPlaneHit best = intersect(origin, direction, embree_triangle);
  const bool clear_inside = best.inside(kEdgeBand) && best.t >= 0 && best.t <= t_max;
  if (!clear_inside) {
    const Vector3d float_hit = origin + static_cast<double>(embree_t) * direction;
    RTCPointQuery around;
    around.x = static_cast<float>(float_hit.x());
    around.y = static_cast<float>(float_hit.y());
    around.z = static_cast<float>(float_hit.z());
    around.time = 0.0f;
    // Float error of Embree's hit point: a few ulp of the coordinates and of t.
    around.radius = conservative_radius(0, 16 * (scale + max_abs(origin) + embree_t));
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    std::vector<int> candidates;
    rtcPointQuery(rays(), &around, &context, collect_candidate, &candidates);
    bool found = false;
    for (const int c : candidates) {
      const RayPlaneHit h = intersect(origin, direction, c);
      if (!h.inside(-kBarycentricTolerance) || !(h.t >= 0 && h.t <= t_max)) continue;
      if (!found || h.t < best.t || (h.t == best.t && c < triangle)) {
        best = h;
        triangle = c;
        found = true;
      }
    }
    if (!found) {
      // Double rounding left a crack where float found the surface: keep Embree's
      // triangle, with its plane intersection in double.
      triangle = embree_triangle;
      best = intersect(origin, direction, embree_triangle);
      if (!best.valid) return RayHit{};
      best.t = std::max(best.t, 0.0);
      if (!(best.t <= t_max)) return RayHit{};
    }
    best.clamp_to_triangle();
  }
  RayHit hit;
  hit.hit = true;
  hit.distance = best.t;
  hit.point = origin + best.t * direction;
  hit.triangle = triangle;
  hit.u = best.u;
  hit.v = best.v;
  const TriangleCorners c = geometry.corners(static_cast<std::size_t>(triangle));
  hit.normal = triangle_normal(c[0], c[1], c[2]);
  return hit;
}

// A seed triangle (e.g. the answer for a nearby point) only shrinks the initial sphere: its
// block is screened first, and so the traversal starts from that block's least upper bound;
// the answer is the same with or without it.
ClosestPoint MeshQuery::Impl::closest(const Vector3d& p, double max_distance, int seed_triangle,
                                      std::vector<ClosestPointCandidate>& candidates) const {
  candidates.clear();
  ClosestPointSearch search(&geometry, blocks.data(), &candidates, p, max_distance,
                            scale + max_abs(p));
  if (seed_triangle >= 0)
    search.screen_seed_block(block_of[static_cast<std::size_t>(seed_triangle)]);
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = search.radius();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(point_scene, &query, &context, visit_closest_point_candidate, &search);
  search.finish();
  return search.result();
}

int MeshQuery::Impl::crossing_count(const Vector3d& p, const Vector3d& direction) const {
  std::vector<unsigned> crossed;
  CrossingRecorder recorder;
  rtcInitIntersectContext(&recorder.context);
  recorder.context.filter = record_crossing;
  recorder.triangles = &crossed;
  RTCRayHit query;
  query.ray = make_ray(p, direction, std::numeric_limits<float>::infinity());
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(rays(), &recorder.context, &query);
  // A triangle split over several BVH leaves may be reported more than once.
  std::sort(crossed.begin(), crossed.end());
  return static_cast<int>(std::unique(crossed.begin(), crossed.end()) - crossed.begin());
}

// ---------------------------------------------------------------------------------------

MeshQuery::MeshQuery(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  validate_mesh(mesh);
  for (const Vector3d& v : mesh.vertices) impl_->scale = std::max(impl_->scale, max_abs(v));
  // On huge pages: faulting in fresh small pages cost a third as much as building the BVH
  // (see huge_pages.hpp).
  detail::IndexedTriangles& g = impl_->geometry;
  detail::assign_on_huge_pages(g.vertices, mesh.vertices.size(), Vector3d::Zero().eval());
  std::copy(mesh.vertices.begin(), mesh.vertices.end(), g.vertices.begin());
  detail::assign_on_huge_pages(g.triangles, mesh.triangles.size(), Eigen::Vector3i::Zero().eval());
  std::copy(mesh.triangles.begin(), mesh.triangles.end(), g.triangles.begin());
  impl_->blocks = detail::build_triangle_blocks(g);
  impl_->block_of.resize(g.size());
  for (std::size_t b = 0; b < impl_->blocks.size(); ++b) {
    for (const std::int32_t t : impl_->blocks[b].id) {
      if (t >= 0) impl_->block_of[static_cast<std::size_t>(t)] = static_cast<std::uint32_t>(b);
    }
  }
  impl_->build_point_scene();
}

MeshQuery::~MeshQuery() = default;
MeshQuery::MeshQuery(MeshQuery&&) noexcept = default;
MeshQuery& MeshQuery::operator=(MeshQuery&&) noexcept = default;

std::size_t MeshQuery::triangle_count() const { return impl_->geometry.size(); }

std::array<Vector3d, 3> MeshQuery::triangle_corners(int triangle) const {
  return impl_->geometry.corners(static_cast<std::size_t>(triangle));
}

RayHit MeshQuery::cast_ray(const Vector3d& origin, const Vector3d& direction, double t_max) const {
  require_valid_point(origin, "cast_ray", "ray origin");
  if (!(t_max >= 0)) throw InputError("cast_ray", "t_max is negative or NaN");
  return impl_->cast(origin, unit_direction(direction, "cast_ray"), t_max);
}

std::vector<RayHit> MeshQuery::cast_rays(const std::vector<Vector3d>& origins,
                                         const std::vector<Vector3d>& directions) const {
  if (origins.size() != directions.size()) {
    throw InputError("cast_rays", "origins and directions differ in number");
  }
  for (std::size_t i = 0; i < origins.size(); ++i) {
    require_valid_ray(origins[i], directions[i], "cast_rays");
  }
  std::vector<RayHit> hits(origins.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        hits[i] = impl_->cast(origins[i],
                                              unit_direction(directions[i], "cast_rays"), kInf);
                      }
                    });
  return hits;
}

ClosestPoint MeshQuery::closest_point(const Vector3d& p, double max_distance) const {
  require_valid_point(p, "closest_point", "query point");
  if (!(max_distance >= 0)) throw InputError("closest_point", "max_distance is negative or NaN");
  std::vector<ClosestPointCandidate> candidates;
  return impl_->closest(p, max_distance, -1, candidates);
}

std::vector<ClosestPoint> MeshQuery::closest_points(const std::vector<Vector3d>& points,
                                                    double max_distance, int threads,
                                                    QueryOrder query_order) const {
  if (threads < 0) throw InputError("closest_points", "threads is negative");
  if (!(max_distance >= 0)) {
    throw InputError("closest_points", "max_distance is negative or NaN");
  }
  for (const Vector3d& p : points) require_valid_point(p, "closest_points", "a query point");
  if (points.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("closest_points", "more than 2^32 - 1 points");
  }
  std::vector<ClosestPoint> results(points.size());
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  arena.execute([&] {
    std::vector<std::uint32_t> order;
    if (query_order == QueryOrder::Morton) {
      order = detail::morton_order(points);
    } else {
      order.resize(points.size());
      std::iota(order.begin(), order.end(), 0u);
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        int seed = -1;  // answer for the previous, nearby point
                        std::vector<ClosestPointCandidate> candidates;  // reused buffer
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          // The Morton order scatters the accesses to points and results:
                          // fetch a few iterations ahead.
                          if (k + kPrefetchDistance < range.end()) {
                            const std::uint32_t ahead = order[k + kPrefetchDistance];
                            __builtin_prefetch(&points[ahead]);
                            __builtin_prefetch(&results[ahead], 1);
                          }
                          const std::uint32_t i = order[k];
                          results[i] = impl_->closest(points[i], max_distance, seed, candidates);
                          if (results[i].triangle >= 0) seed = results[i].triangle;
                        }
                      });
  });
  return results;
}

bool MeshQuery::is_inside(const Vector3d& p) const {
  require_valid_point(p, "is_inside", "query point");
  // Three fixed directions, not parallel to any axis or to each other, so that meshes
  // built on axis-aligned grids are not crossed exactly through edges and vertices.
  static const Vector3d directions[3] = {Vector3d(0.5773, 0.3141, 0.7539).normalized(),
                                         Vector3d(-0.6931, 0.6180, 0.3713).normalized(),
                                         Vector3d(0.2718, -0.8660, -0.4142).normalized()};
  int inside_votes = 0;
  for (const Vector3d& d : directions) inside_votes += impl_->crossing_count(p, d) % 2;
  return inside_votes >= 2;
}

}  // namespace tactile::geom
