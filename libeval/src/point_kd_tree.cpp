#include "point_kd_tree.hpp"

#include <algorithm>
#include <numeric>

namespace tactile::eval::detail {
namespace {

constexpr std::uint32_t kLeafSize = 10;
// Depth of a balanced tree over < 2^32 points is < 32; each level keeps at most one
// deferred (far) child on the stack, so 64 entries never overflow.
constexpr int kStackSize = 64;

struct Pending {
  std::uint32_t node;
  double bound;  // lower bound of the squared distance from q to the node's region
};

}  // namespace

PointKdTree::PointKdTree(const std::vector<Eigen::Vector3d>& points) : points_(points) {
  ids_.resize(points.size());
  std::iota(ids_.begin(), ids_.end(), 0u);
  if (points.empty()) return;
  nodes_.reserve(2 * (points.size() / kLeafSize + 1));
  build(0, static_cast<std::uint32_t>(points.size()));
  // Store the points in tree order so that a leaf is one contiguous run.
  slot_of_.resize(ids_.size());
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    points_[i] = points[ids_[i]];
    slot_of_[ids_[i]] = static_cast<std::uint32_t>(i);
  }
}

std::uint32_t PointKdTree::build(std::uint32_t begin, std::uint32_t end) {
  const std::uint32_t self = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    nodes_[self].begin = begin;
    nodes_[self].end = end;
    return self;
  }
  Eigen::Vector3d lo = points_[ids_[begin]], hi = lo;
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[ids_[i]]);
    hi = hi.cwiseMax(points_[ids_[i]]);
  }
  int dim = 0;
  (hi - lo).maxCoeff(&dim);
  // Median split by count (not by value): balanced even with many equal coordinates.
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end,
      [&](std::uint32_t a, std::uint32_t b) { return points_[a][dim] < points_[b][dim]; });
  const double split = points_[ids_[mid]][dim];
  const std::uint32_t left = build(begin, mid);
  const std::uint32_t right = build(mid, end);
  Node& node = nodes_[self];
  node.split = split;
  node.dim = static_cast<std::int8_t>(dim);
  node.begin = left;
  node.end = right;
  return self;
}

std::uint32_t PointKdTree::nearest(const Eigen::Vector3d& q, double* dist2,
                                   std::uint32_t hint) const {
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t best_id = kNone;
  if (hint != kNone && hint < slot_of_.size()) {
    best = (points_[slot_of_[hint]] - q).squaredNorm();
    best_id = hint;
  }
  Pending stack[kStackSize];
  int top = 0;
  if (!nodes_.empty()) stack[top++] = {0, 0.0};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.bound >= best) continue;
    const Node& node = nodes_[p.node];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const double d = (points_[i] - q).squaredNorm();
        if (d < best) {
          best = d;
          best_id = ids_[i];
        }
      }
      continue;
    }
    const double diff = q[node.dim] - node.split;
    const std::uint32_t near_child = diff < 0.0 ? node.begin : node.end;
    const std::uint32_t far_child = diff < 0.0 ? node.end : node.begin;
    stack[top++] = {far_child, std::max(p.bound, diff * diff)};
    stack[top++] = {near_child, p.bound};
  }
  *dist2 = best;
  return best_id;
}

void PointKdTree::k_nearest(const Eigen::Vector3d& q, int k, std::uint32_t* idx,
                            double* dist2) const {
  int found = 0;
  auto worst = [&]() { return found < k ? std::numeric_limits<double>::infinity() : dist2[k - 1]; };
  Pending stack[kStackSize];
  int top = 0;
  if (!nodes_.empty() && k > 0) stack[top++] = {0, 0.0};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.bound >= worst()) continue;
    const Node& node = nodes_[p.node];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const double d = (points_[i] - q).squaredNorm();
        if (d >= worst()) continue;
        // Insertion into the sorted prefix (k is small: 10..30).
        int j = found < k ? found++ : k - 1;
        while (j > 0 && dist2[j - 1] > d) {
          dist2[j] = dist2[j - 1];
          idx[j] = idx[j - 1];
          --j;
        }
        dist2[j] = d;
        idx[j] = ids_[i];
      }
      continue;
    }
    const double diff = q[node.dim] - node.split;
    const std::uint32_t near_child = diff < 0.0 ? node.begin : node.end;
    const std::uint32_t far_child = diff < 0.0 ? node.end : node.begin;
    stack[top++] = {far_child, std::max(p.bound, diff * diff)};
    stack[top++] = {near_child, p.bound};
  }
}

void PointKdTree::within_radius(const Eigen::Vector3d& q, double radius,
                                std::vector<std::uint32_t>* idx, std::vector<double>* dist2) const {
  idx->clear();
  dist2->clear();
  const double r2 = radius * radius;
  Pending stack[kStackSize];
  int top = 0;
  if (!nodes_.empty() && radius >= 0.0) stack[top++] = {0, 0.0};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.bound > r2) continue;
    const Node& node = nodes_[p.node];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const double d = (points_[i] - q).squaredNorm();
        if (d <= r2) {
          idx->push_back(ids_[i]);
          dist2->push_back(d);
        }
      }
      continue;
    }
    const double diff = q[node.dim] - node.split;
    const std::uint32_t near_child = diff < 0.0 ? node.begin : node.end;
    const std::uint32_t far_child = diff < 0.0 ? node.end : node.begin;
    stack[top++] = {far_child, std::max(p.bound, diff * diff)};
    stack[top++] = {near_child, p.bound};
  }
}

}  // namespace tactile::eval::detail
