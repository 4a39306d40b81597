#pragma once
// Exact nearest-neighbour search over a fixed 3-D point set: a k-d tree built once and
// queried many times (C2C distances, Hausdorff distances, ICP correspondences, normal
// estimation). All distances are computed in double from the original coordinates, so the
// answers are exact: the nearest point is the minimum over all points under the order
// (squared distance, index), i.e. among equidistant points the LOWEST index wins, whatever
// the tree layout, the query order or the thread count. Immutable once built: all const
// member functions may be called from any number of threads at once. See doc/metrics.md.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace tactile::eval {

class NearestNeighbors {
 public:
  // "No neighbour" (e.g. none within a max distance).
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  struct Neighbor {
    std::size_t index = npos;  // into the points given to the constructor
    double squared_distance = std::numeric_limits<double>::infinity();  // mm^2
  };

  // Builds the tree over a copy of `points` (mm), so the vector may change afterwards.
  // Throws InputError("nearest neighbors", ...) when `points` is empty, holds a non-finite
  // coordinate, or has 2^32 points or more.
  explicit NearestNeighbors(const std::vector<Eigen::Vector3d>& points);
  ~NearestNeighbors();
  NearestNeighbors(NearestNeighbors&&) noexcept;
  NearestNeighbors& operator=(NearestNeighbors&&) noexcept;  // a moved-from object may only
  NearestNeighbors(const NearestNeighbors&) = delete;        // be destroyed or assigned to
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  std::size_t size() const;
  // The point with this index, as given. Throws InputError("nearest neighbors", ...) for an
  // index >= size().
  const Eigen::Vector3d& point(std::size_t index) const;

  // Nearest point to `query`. Throws InputError("nearest", ...) for a non-finite query.
  Neighbor nearest(const Eigen::Vector3d& query) const;

  // Nearest point to each query, in parallel on `threads` TBB threads (0 = all). Result i
  // equals nearest(queries[i]) bit for bit, except that a neighbour farther than
  // max_distance (mm, inclusive: sqrt(squared_distance) <= max_distance is kept) is
  // reported as {npos, inf}. Queries are processed along a Morton curve so that each
  // answer seeds the next search; the answers do not depend on it. When `matched` is given
  // it receives, per query, the neighbour's coordinates (zero where there is none), read
  // while they are in cache: cheaper than point(index) afterwards. Throws
  // InputError("nearest", ...) for a non-finite query, max_distance < 0 or NaN, or
  // threads < 0.
  // `progress` is called on the calling thread after each block of queries.
  using BatchProgress = std::function<void(std::size_t done, std::size_t total)>;
  std::vector<Neighbor> nearest(const std::vector<Eigen::Vector3d>& queries,
                                double max_distance = std::numeric_limits<double>::infinity(),
                                int threads = 0, std::vector<Eigen::Vector3d>* matched = nullptr,
                                const BatchProgress& progress = {}) const;

  // What C2C needs of nearest(queries), without the 16-byte Neighbor per query: the
  // squared distance to the nearest point (inf where none lies within max_distance) and
  // that point's coordinates (zero where none), resized to one per query. The same answers
  // as nearest(queries), bit for bit, and the same errors.
  void nearest_squared_distances(const std::vector<Eigen::Vector3d>& queries, double max_distance,
                                 int threads, std::vector<double>& squared_distances,
                                 std::vector<Eigen::Vector3d>& matched,
                                 const BatchProgress& progress = {}) const;

  // The k nearest points (all points when k >= size()), sorted by (squared distance,
  // index). Throws InputError("knn", ...) for a non-finite query.
  std::vector<Neighbor> knn(const Eigen::Vector3d& query, std::size_t k) const;

  // Every point with squared distance <= radius^2 (computed in double), sorted by
  // (squared distance, index). Throws InputError("radius_search", ...) for a non-finite
  // query or a negative / NaN radius.
  std::vector<Neighbor> radius_search(const Eigen::Vector3d& query, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tactile::eval
