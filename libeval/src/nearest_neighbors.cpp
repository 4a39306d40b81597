#include "tactile/eval/nearest_neighbors.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "morton_order.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Points per leaf (at most: radix splits are uneven): small leaves prune well, large ones
// amortise the descent; 16..32 were the fastest on 1M-point clouds, 6 and 10 10-20% slower.
constexpr std::size_t kLeafSize = 16;

// Queries per parallel task of the batched search: large enough that the Morton-order
// seeds pay, small enough to balance two to sixteen threads.
constexpr std::size_t kQueryGrain = 1024;
// Queries between two calls of a batch's progress callback.
constexpr std::size_t kProgressBlock = std::size_t{1} << 18;

// How many points ahead scattered reads and writes are prefetched.
constexpr std::size_t kPrefetchDistance = 16;

// Pruning slack. A subtree is skipped only when the squared distance from the query to its
// box exceeds the best squared distance by more than this relative margin. Both quantities
// are sums of three exactly rounded squares of exactly rounded differences, so each is
// within 4 ulp (relative 1e-15) of its real value: the margin is 1000 times that, and no
// point that could beat or tie the best (under the (distance, index) order) is ever pruned.
constexpr double kPruneSlack = 1e-12;

double pruning_bound(double squared_distance) {
  return squared_distance + squared_distance * kPruneSlack;
}

// A k-d tree node. Inner nodes split along `dim`: every point of the left child has
// coordinate <= lo there, every point of the right child >= hi (lo < hi).
struct Node {
  double lo = 0;
  double hi = 0;
  std::uint32_t first = 0;  // leaf: first point (tree order); inner: index of the right child
  std::uint32_t last = 0;   // leaf: one past its last point
  std::int32_t dim = -1;    // split axis 0..2; -1 for a leaf. The left child is node + 1.
};

void require_finite(const Vector3d& p, const char* where, const char* what) {
  if (!p.allFinite()) throw InputError(where, std::string(what) + " has a non-finite coordinate");
}

void check_batch(const std::vector<Vector3d>& queries, double max_distance, int threads) {
  if (threads < 0) throw InputError("nearest", "threads is negative");
  if (!(max_distance >= 0)) throw InputError("nearest", "max_distance is negative or NaN");
  if (queries.size() >= kNone) throw InputError("nearest", "2^32 queries or more");
  for (const Vector3d& q : queries) require_finite(q, "nearest", "a query point");
}

}  // namespace

struct NearestNeighbors::Impl {
  std::vector<Vector3d> points;      // tree order
  std::vector<std::uint32_t> ids;    // tree order -> index given by the caller
  std::vector<std::uint32_t> where;  // index given by the caller -> tree order
  std::vector<Node> nodes;           // node 0 is the root

  void build(const std::vector<Vector3d>& input);
  struct Box {
    Vector3d min, max;
  };
  Box build_subtree(std::vector<Node>& out, const std::vector<detail::MortonCode>& codes,
                    std::size_t begin, std::size_t end) const;

  template <class Result>
  void descend(std::uint32_t node_index, const Vector3d& q, Vector3d& offset, double bound,
               Result& result) const;

  template <class Found, class Prefetch>
  void search_batch(const std::vector<Vector3d>& queries, double max_distance, int threads,
                    const BatchProgress& progress, const Found& found,
                    const Prefetch& prefetch) const;
};

namespace {

// The best candidate under the order (squared distance, caller's index).
struct BestResult {
  const std::uint32_t* ids;
  double d2 = kInf;
  std::uint32_t position = kNone;  // tree order
  std::uint32_t id = kNone;

  double bound() const { return pruning_bound(d2); }
  void offer(double candidate_d2, std::uint32_t candidate_position) {
    if (candidate_d2 > d2) return;  // the common case: no index needed
    const std::uint32_t candidate_id = ids[candidate_position];
    if (candidate_d2 < d2 || candidate_id < id) {
      d2 = candidate_d2;
      position = candidate_position;
      id = candidate_id;
    }
  }
};

// The k best candidates, sorted by (squared distance, index).
struct KnnResult {
  const std::uint32_t* ids;
  std::size_t k;
  std::vector<std::pair<double, std::uint32_t>> best;  // (d2, caller's index)

  double bound() const { return best.size() < k ? kInf : pruning_bound(best.back().first); }
  void offer(double candidate_d2, std::uint32_t candidate_position) {
    const std::pair<double, std::uint32_t> candidate(candidate_d2, ids[candidate_position]);
    if (best.size() == k) {
      if (!(candidate < best.back())) return;
      best.pop_back();
    }
    best.insert(std::upper_bound(best.begin(), best.end(), candidate), candidate);
  }
};

// Every candidate within a squared radius.
struct RadiusResult {
  const std::uint32_t* ids;
  double r2;
  std::vector<std::pair<double, std::uint32_t>> found;

  double bound() const { return pruning_bound(r2); }
  void offer(double candidate_d2, std::uint32_t candidate_position) {
    if (candidate_d2 <= r2) found.emplace_back(candidate_d2, ids[candidate_position]);
  }
};

}  // namespace

// The tree is the binary radix tree of the points' Morton codes: the points are sorted
// along the Z curve (radix sort, O(n)), and each node splits its run at the highest bit in
// which the run's codes differ, i.e. at a power-of-two plane of the grid along axis
// bit % 3. The shape adapts to the data (empty space costs no nodes), the build is O(n)
// after the sort, and the points of every subtree are contiguous in memory. The split
// bounds lo / hi come from the actual coordinates, so pruning stays exact.
void NearestNeighbors::Impl::build(const std::vector<Vector3d>& input) {
  const std::vector<detail::MortonCode> codes = detail::sorted_morton_codes(input);
  geom::detail::assign_on_huge_pages(points, codes.size(), Vector3d::Zero().eval());
  geom::detail::assign_on_huge_pages(ids, codes.size(), std::uint32_t{0});
  geom::detail::assign_on_huge_pages(where, codes.size(), std::uint32_t{0});
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, codes.size(), 16384),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        // A gather from scattered memory: fetch ahead so that misses overlap.
                        if (i + kPrefetchDistance < range.end()) {
                          __builtin_prefetch(&input[codes[i + kPrefetchDistance].second]);
                        }
                        points[i] = input[codes[i].second];
                        ids[i] = codes[i].second;
                        where[codes[i].second] = static_cast<std::uint32_t>(i);
                      }
                    });
  geom::detail::reserve_on_huge_pages(nodes, 4 * codes.size() / kLeafSize + 16);
  build_subtree(nodes, codes, 0, codes.size());
}

// Appends the subtree over [begin, end) in pre-order (left child right after its parent)
// and returns the bounding box of its points.
NearestNeighbors::Impl::Box NearestNeighbors::Impl::build_subtree(
    std::vector<Node>& out, const std::vector<detail::MortonCode>& codes, std::size_t begin,
    std::size_t end) const {
  const std::uint32_t index = static_cast<std::uint32_t>(out.size());
  out.emplace_back();
  const std::uint64_t differing = codes[begin].first ^ codes[end - 1].first;
  if (end - begin <= kLeafSize || differing == 0) {  // equal codes: (nearly) equal points
    Box box{points[begin], points[begin]};
    for (std::size_t i = begin + 1; i < end; ++i) {
      box.min = box.min.cwiseMin(points[i]);
      box.max = box.max.cwiseMax(points[i]);
    }
    out[index].first = static_cast<std::uint32_t>(begin);
    out[index].last = static_cast<std::uint32_t>(end);
    out[index].dim = -1;
    return box;
  }
  const int bit = 63 - __builtin_clzll(differing);
  const std::uint64_t mask = std::uint64_t{1} << bit;
  // The run shares every bit above `bit`, so `bit` is 0 then 1 along it.
  const std::size_t split = static_cast<std::size_t>(
      std::partition_point(codes.begin() + begin, codes.begin() + end,
                           [mask](const detail::MortonCode& c) { return (c.first & mask) == 0; }) -
      codes.begin());
  const int dim = bit % 3;
  const Box left = build_subtree(out, codes, begin, split);
  const std::uint32_t right_index = static_cast<std::uint32_t>(out.size());
  const Box right = build_subtree(out, codes, split, end);
  Node& node = out[index];
  node.lo = left.max[dim];
  node.hi = right.min[dim];
  node.first = right_index;
  node.dim = dim;
  return {left.min.cwiseMin(right.min), left.max.cwiseMax(right.max)};
}

// Depth-first search, nearer child first. `offset` holds, per axis, a lower bound of the
// distance from q to the current node's region, and `bound` its squared norm, a lower
// bound of the squared distance to every point below. Offsets only grow on the way down,
// so `bound` is updated by adding (new^2 - old^2) = (new - old)(new + old) >= 0: no
// cancellation, and no reload of the offset vector just written (which stalled on store
// forwarding when the norm was recomputed).
template <class Result>
void NearestNeighbors::Impl::descend(std::uint32_t node_index, const Vector3d& q, Vector3d& offset,
                                     double bound, Result& result) const {
  const Node& node = nodes[node_index];
  if (node.dim < 0) {
    for (std::uint32_t i = node.first; i < node.last; ++i) {
      result.offer((points[i] - q).squaredNorm(), i);
    }
    return;
  }
  const int d = node.dim;
  const double beyond_left = q[d] - node.lo;   // > 0: q lies past the left child's points
  const double before_right = node.hi - q[d];  // > 0: q lies short of the right child's points
  const double saved = offset[d];
  const auto visit = [&](std::uint32_t child, double axis_offset) {
    const double grown = std::max(saved, axis_offset);
    const double child_bound = bound + (grown - saved) * (grown + saved);
    if (child_bound <= result.bound()) {
      offset[d] = grown;
      descend(child, q, offset, child_bound, result);
      offset[d] = saved;
    }
  };
  if (beyond_left < before_right) {
    visit(node_index + 1, beyond_left);
    visit(node.first, before_right);
  } else {
    visit(node.first, before_right);
    visit(node_index + 1, beyond_left);
  }
}

NearestNeighbors::NearestNeighbors(const std::vector<Vector3d>& points)
    : impl_(std::make_unique<Impl>()) {
  if (points.empty()) throw InputError("nearest neighbors", "no points");
  if (points.size() >= kNone) throw InputError("nearest neighbors", "2^32 points or more");
  for (const Vector3d& p : points) require_finite(p, "nearest neighbors", "a point");
  impl_->build(points);
}

NearestNeighbors::~NearestNeighbors() = default;
NearestNeighbors::NearestNeighbors(NearestNeighbors&&) noexcept = default;
NearestNeighbors& NearestNeighbors::operator=(NearestNeighbors&&) noexcept = default;

std::size_t NearestNeighbors::size() const { return impl_->points.size(); }

const Vector3d& NearestNeighbors::point(std::size_t index) const {
  if (index >= size()) throw InputError("nearest neighbors", "point index out of range");
  return impl_->points[impl_->where[index]];
}

NearestNeighbors::Neighbor NearestNeighbors::nearest(const Vector3d& query) const {
  require_finite(query, "nearest", "the query point");
  BestResult best{impl_->ids.data()};
  Vector3d offset = Vector3d::Zero();
  impl_->descend(0, query, offset, 0.0, best);
  return {best.id, best.d2};
}

// The batched search behind both nearest(queries) and nearest_squared_distances (which
// check the input first, with check_batch, before they allocate their outputs): walks the
// queries along a Morton curve (each answer seeds the next search) and hands
// every answer within max_distance to found(query index, squared distance, tree position);
// prefetch(query index) is called a few queries ahead, for the caller's output slots.
template <class Found, class Prefetch>
void NearestNeighbors::Impl::search_batch(const std::vector<Vector3d>& queries, double max_distance,
                                          int threads, const BatchProgress& progress,
                                          const Found& found, const Prefetch& prefetch) const {
  // Nothing beyond max_distance can be the answer: start from a ball a hair larger (so
  // that rounding cannot drop a point at exactly max_distance) and filter exactly below.
  const double limit_d2 = pruning_bound(pruning_bound(max_distance * max_distance));
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  const std::vector<std::uint32_t> order =
      arena.execute([&] { return detail::morton_order(queries); });
  const auto search = [&](const tbb::blocked_range<std::size_t>& range) {
    std::uint32_t seed = kNone;  // tree position of the previous query's answer
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      if (k + kPrefetchDistance < range.end()) {
        const std::uint32_t ahead = order[k + kPrefetchDistance];
        __builtin_prefetch(&queries[ahead]);
        prefetch(ahead);
      }
      const std::uint32_t i = order[k];
      const Vector3d& q = queries[i];
      BestResult best{ids.data()};
      best.d2 = limit_d2;
      // A seed only shrinks the first ball; the minimum is the same without it.
      if (seed != kNone) best.offer((points[seed] - q).squaredNorm(), seed);
      Vector3d offset = Vector3d::Zero();
      descend(0, q, offset, 0.0, best);
      if (best.id != kNone && std::sqrt(best.d2) <= max_distance) {
        found(i, best.d2, best.position);
        seed = best.position;
      }
    }
  };
  // Blocks of consecutive Morton order, so that progress can be told between them.
  for (std::size_t start = 0; start < order.size(); start += kProgressBlock) {
    const std::size_t stop = std::min(order.size(), start + kProgressBlock);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(start, stop, kQueryGrain), search);
    });
    if (progress) progress(stop, order.size());
  }
}

std::vector<NearestNeighbors::Neighbor> NearestNeighbors::nearest(
    const std::vector<Vector3d>& queries, double max_distance, int threads,
    std::vector<Vector3d>* matched, const BatchProgress& progress) const {
  check_batch(queries, max_distance, threads);
  std::vector<Neighbor> results;
  geom::detail::assign_on_huge_pages(results, queries.size(), Neighbor{});
  if (matched)
    geom::detail::assign_on_huge_pages(*matched, queries.size(), Vector3d::Zero().eval());
  impl_->search_batch(
      queries, max_distance, threads, progress,
      [&](std::uint32_t i, double d2, std::uint32_t position) {
        results[i] = {impl_->ids[position], d2};
        if (matched) (*matched)[i] = impl_->points[position];
      },
      [&](std::uint32_t ahead) {
        __builtin_prefetch(&results[ahead], 1);
        if (matched) __builtin_prefetch(&(*matched)[ahead], 1);
      });
  return results;
}

void NearestNeighbors::nearest_squared_distances(const std::vector<Vector3d>& queries,
                                                 double max_distance, int threads,
                                                 std::vector<double>& squared_distances,
                                                 std::vector<Vector3d>& matched,
                                                 const BatchProgress& progress) const {
  check_batch(queries, max_distance, threads);
  geom::detail::assign_on_huge_pages(squared_distances, queries.size(), kInf);
  geom::detail::assign_on_huge_pages(matched, queries.size(), Vector3d::Zero().eval());
  impl_->search_batch(
      queries, max_distance, threads, progress,
      [&](std::uint32_t i, double d2, std::uint32_t position) {
        squared_distances[i] = d2;
        matched[i] = impl_->points[position];
      },
      [&](std::uint32_t ahead) {
        __builtin_prefetch(&squared_distances[ahead], 1);
        __builtin_prefetch(&matched[ahead], 1);
      });
}

std::vector<NearestNeighbors::Neighbor> NearestNeighbors::knn(const Vector3d& query,
                                                              std::size_t k) const {
  require_finite(query, "knn", "the query point");
  KnnResult result{impl_->ids.data(), std::min(k, size()), {}};
  std::vector<Neighbor> out;
  if (result.k == 0) return out;
  result.best.reserve(result.k + 1);
  Vector3d offset = Vector3d::Zero();
  impl_->descend(0, query, offset, 0.0, result);
  out.reserve(result.best.size());
  for (const auto& [d2, id] : result.best) out.push_back({id, d2});
  return out;
}

std::vector<NearestNeighbors::Neighbor> NearestNeighbors::radius_search(const Vector3d& query,
                                                                        double radius) const {
  require_finite(query, "radius_search", "the query point");
  if (!(radius >= 0)) throw InputError("radius_search", "radius is negative or NaN");
  RadiusResult result{impl_->ids.data(), radius * radius, {}};
  Vector3d offset = Vector3d::Zero();
  impl_->descend(0, query, offset, 0.0, result);
  std::sort(result.found.begin(), result.found.end());
  std::vector<Neighbor> out;
  out.reserve(result.found.size());
  for (const auto& [d2, id] : result.found) out.push_back({id, d2});
  return out;
}

}  // namespace tactile::eval
