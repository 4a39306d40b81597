#pragma once
// Private to libeval: a static k-d tree over 3D points for exact nearest-neighbour and
// k-nearest queries, built once and queried from many threads (all queries are const).
//
// Why our own: nanoflann is not installed on the build machines (issue 3 names it), and
// ICP needs one extra thing nanoflann lacks, a "hint" (the previous iteration's match)
// that starts the search with a tight bound. To be replaced by libeval's shared
// NearestNeighbors class once that lands.
//
// Layout: balanced median splits along the widest extent, buckets of <= kLeafSize points
// stored contiguously in tree order, so that a leaf scan reads one cache-friendly run.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace tactile::eval::detail {

class PointKdTree {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  // Copies the points (finite, at most 2^32 - 2 of them: callers check).
  explicit PointKdTree(const std::vector<Eigen::Vector3d>& points);

  std::size_t size() const { return ids_.size(); }

  // Index (into the constructor's vector) of the point closest to q, its squared distance
  // in *dist2. `hint` (kNone: none) is any index; its distance bounds the search from the
  // start, which makes repeated queries from nearby positions cheap. Ties keep the first
  // point met. Returns kNone only for an empty tree.
  std::uint32_t nearest(const Eigen::Vector3d& q, double* dist2, std::uint32_t hint = kNone) const;

  // The k closest points (k <= size()), nearest first: indices in idx[0..k), squared
  // distances in dist2[0..k).
  void k_nearest(const Eigen::Vector3d& q, int k, std::uint32_t* idx, double* dist2) const;

  // Every point p with |p - q| <= radius: indices appended to *idx and squared distances
  // to *dist2 (both cleared first), in the tree's order (the same for the same tree and
  // query, so sums over the result repeat exactly).
  void within_radius(const Eigen::Vector3d& q, double radius, std::vector<std::uint32_t>* idx,
                     std::vector<double>* dist2) const;

 private:
  struct Node {
    double split = 0.0;       // coordinate of the split plane (internal nodes)
    std::uint32_t begin = 0;  // leaf: first point; internal: left child
    std::uint32_t end = 0;    // leaf: one past the last point; internal: right child
    std::int8_t dim = -1;     // split axis, -1 for a leaf
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);

  std::vector<Eigen::Vector3d> points_;  // in tree order
  std::vector<std::uint32_t> ids_;       // tree order -> constructor index
  std::vector<std::uint32_t> slot_of_;   // constructor index -> tree order
  std::vector<Node> nodes_;              // nodes_[0] is the root
};

}  // namespace tactile::eval::detail
