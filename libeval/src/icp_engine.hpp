#pragma once
// Private to libeval: the ICP machinery with the reference side (k-d tree, normals)
// built once, so that coarse alignment can run many short ICPs from different starting
// poses against the same reference.
#include <Eigen/Core>
#include <vector>

#include "point_kd_tree.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval::detail {

class IcpEngine {
 public:
  // Checks the reference (InputError("ICP", ...)), builds the tree, and takes or (when
  // with_normals and the cloud has none) estimates the normals. Must be called inside
  // the TBB arena that sets the thread count. Keeps a reference to `reference`, which
  // must outlive the engine.
  IcpEngine(const geom::PointCloud& reference, bool with_normals);

  // One ICP run (icp()'s contract). Point-to-plane needs the engine built with normals.
  AlignmentResult run(const std::vector<Eigen::Vector3d>& compared, const Eigen::Matrix4d& initial,
                      const IcpOptions& options) const;

  const PointKdTree& tree() const { return tree_; }
  const std::vector<Eigen::Vector3d>& normals() const { return *normals_; }
  bool has_normals() const { return normals_ != nullptr; }

 private:
  const std::vector<Eigen::Vector3d>& points_;
  PointKdTree tree_;
  std::vector<Eigen::Vector3d> estimated_normals_;
  const std::vector<Eigen::Vector3d>* normals_ = nullptr;  // the cloud's or the estimated
};

// Checks the options (InputError("ICP", ...)).
void validate_icp_options(const IcpOptions& options);

// `limit` indices out of n (all when limit is 0 or >= n), drawn uniformly without
// replacement from a generator seeded by `seed`, in increasing order.
std::vector<std::size_t> sample_indices(std::size_t n, std::size_t limit, std::uint64_t seed);

}  // namespace tactile::eval::detail
