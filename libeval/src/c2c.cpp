#include "tactile/eval/c2c.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval {
namespace {

void validate(const std::vector<Eigen::Vector3d>& compared, const C2COptions& options) {
  if (compared.empty()) throw InputError("c2c", "the compared cloud is empty");
  if (options.threads < 0) throw InputError("c2c", "threads is negative");
  if (!(options.max_distance >= 0)) throw InputError("c2c", "max_distance is negative or NaN");
}

}  // namespace

void c2c_distances(const std::vector<Eigen::Vector3d>& compared, const NearestNeighbors& reference,
                   const C2COptions& options, DistanceField& out) {
  validate(compared, options);
  // The matched points land in c2c_delta and become deltas in place: one buffer less.
  const std::vector<NearestNeighbors::Neighbor> nearest = reference.nearest(
      compared, options.max_distance, options.threads, &out.c2c_delta, options.progress);
  const std::size_t n = compared.size();
  geom::detail::assign_on_huge_pages(out.c2c, n, 0.0);
  geom::detail::assign_on_huge_pages(out.c2c_valid, n, std::uint8_t{0});
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          const NearestNeighbors::Neighbor& m = nearest[i];
                          if (m.index == NearestNeighbors::npos) continue;
                          out.c2c[i] = std::sqrt(m.squared_distance);
                          out.c2c_delta[i] = compared[i] - out.c2c_delta[i];
                          out.c2c_valid[i] = 1;
                        }
                      });
  });
}

void c2c_distances(const std::vector<Eigen::Vector3d>& compared,
                   const std::vector<Eigen::Vector3d>& reference, const C2COptions& options,
                   DistanceField& out) {
  validate(compared, options);
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  NearestNeighbors tree = arena.execute([&] { return NearestNeighbors(reference); });
  c2c_distances(compared, tree, options, out);
}

}  // namespace tactile::eval
