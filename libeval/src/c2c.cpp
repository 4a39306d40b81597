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
  // The squared distances land in c2c and the matched points in c2c_delta, and both become
  // the result in place: no per-query (index, distance) array, two buffers less.
  reference.nearest_squared_distances(compared, options.max_distance, options.threads, out.c2c,
                                      out.c2c_delta, options.progress);
  const std::size_t n = compared.size();
  geom::detail::assign_on_huge_pages(out.c2c_valid, n, std::uint8_t{0});
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          if (std::isinf(out.c2c[i])) {  // nothing within max_distance
                            out.c2c[i] = 0.0;
                            continue;
                          }
                          out.c2c[i] = std::sqrt(out.c2c[i]);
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
