#include "tactile/eval/octree_metrics.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "compensated_sum.hpp"
#include "morton_order.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using Eigen::Vector3d;
using CodedPoint = std::pair<std::uint64_t, std::uint32_t>;  // (Morton code at level 21, index)

constexpr int kMaxLevel = 21;

// Cells whose brute-force pair count exceeds this use a k-d tree instead.
constexpr std::size_t kBruteForcePairs = 1 << 16;

void require_points(const std::vector<Vector3d>& points, const char* what) {
  if (points.empty()) throw InputError("thesis_octree", std::string(what) + " is empty");
  for (const Vector3d& p : points) {
    if (!p.allFinite()) {
      throw InputError("thesis_octree", std::string(what) + " has a non-finite coordinate");
    }
  }
}

// The octree's root cube: the bounding box of both sets, made cubic and enlarged by 1%
// about its centre (CloudCompare's CCMiscTools::MakeMinAndMaxCubical default).
struct Cube {
  Vector3d min;
  double side;
};

Cube common_cube(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  Vector3d lo = a[0], hi = a[0];
  for (const auto* set : {&a, &b}) {
    for (const Vector3d& p : *set) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  double side = (hi - lo).maxCoeff() * 1.01;
  if (!(side > 0)) side = 1.0;  // all points coincide: one cell at every level
  return {0.5 * (lo + hi) - Vector3d::Constant(0.5 * side), side};
}

// Morton codes of the level-21 cells, sorted. The level-L cell of a point is its code
// shifted right by 3 (21 - L): floor(t 2^21) >> s == floor(t 2^(21 - s)) exactly, because
// scaling by a power of two is exact, so every level partitions the same way as
// cell = floor((p - min) / cell_size).
std::vector<CodedPoint> sorted_codes(const std::vector<Vector3d>& points, const Cube& cube) {
  std::vector<CodedPoint> codes(points.size());
  const double cells = static_cast<double>(1 << kMaxLevel);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        std::uint64_t code = 0;
                        for (int d = 0; d < 3; ++d) {
                          const double t = (points[i][d] - cube.min[d]) / cube.side;
                          const double c = std::clamp(std::floor(t * cells), 0.0, cells - 1);
                          code |= detail::spread_bits_3d(static_cast<std::uint64_t>(c)) << d;
                        }
                        codes[i] = {code, static_cast<std::uint32_t>(i)};
                      }
                    });
  tbb::parallel_sort(codes.begin(), codes.end());
  return codes;
}

std::uint64_t cell_at(std::uint64_t code, int level) { return code >> (3 * (kMaxLevel - level)); }

// The non-empty cells of both sets at one level, matched in Morton order.
struct CellRuns {
  std::size_t a_begin, a_end, b_begin, b_end;
};

struct Partition {
  std::vector<CellRuns> shared;  // cells holding points of both sets
  std::size_t a_cells = 0, b_cells = 0, a_only = 0, b_only = 0;
};

std::size_t run_end(const std::vector<CodedPoint>& codes, std::size_t begin, int level) {
  const std::uint64_t cell = cell_at(codes[begin].first, level);
  std::size_t end = begin + 1;
  while (end < codes.size() && cell_at(codes[end].first, level) == cell) ++end;
  return end;
}

Partition partition(const std::vector<CodedPoint>& a, const std::vector<CodedPoint>& b, int level,
                    bool keep_runs) {
  Partition p;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const bool has_a = i < a.size(), has_b = j < b.size();
    const std::uint64_t ca = has_a ? cell_at(a[i].first, level) : 0;
    const std::uint64_t cb = has_b ? cell_at(b[j].first, level) : 0;
    if (has_a && (!has_b || ca < cb)) {
      ++p.a_cells;
      ++p.a_only;
      i = run_end(a, i, level);
    } else if (has_b && (!has_a || cb < ca)) {
      ++p.b_cells;
      ++p.b_only;
      j = run_end(b, j, level);
    } else {
      const std::size_t ie = run_end(a, i, level), je = run_end(b, j, level);
      ++p.a_cells;
      ++p.b_cells;
      if (keep_runs) p.shared.push_back({i, ie, j, je});
      i = ie;
      j = je;
    }
  }
  return p;
}

// DgmOctree::findBestLevelForComparisonWithOctree (CloudCompare): a linear model of the
// cost of comparing the cells, minimised over the levels; first minimum wins.
int best_level(const std::vector<CodedPoint>& a, const std::vector<CodedPoint>& b) {
  const std::size_t smaller = std::min(a.size(), b.size());
  const std::size_t larger = std::max(a.size(), b.size());
  const int max_level = smaller < 16 ? 5 : larger < 2000000 ? 10 : kMaxLevel;
  int best = 1;
  double best_time = std::numeric_limits<double>::infinity();
  for (int level = 1; level < max_level; ++level) {
    const Partition p = partition(a, b, level, false);
    const double time = static_cast<double>(a.size()) * static_cast<double>(b.size()) /
                            static_cast<double>(p.b_cells) * 0.001 +
                        static_cast<double>(p.a_only);
    if (time < best_time) {
      best_time = time;
      best = level;
    }
  }
  return best;
}

// Farthest point of `from` from the set `to` and its nearest point there (indices into
// `from` / `to` as given; both lists ascending, so lowest index wins every tie).
struct Directed {
  double d2 = -1.0;
  std::uint32_t from = 0, to = 0;
};

Directed directed_hausdorff(const std::vector<Vector3d>& from_points,
                            const std::vector<std::uint32_t>& from,
                            const std::vector<Vector3d>& to_points,
                            const std::vector<std::uint32_t>& to) {
  Directed worst;
  const auto consider = [&](std::uint32_t f, std::uint32_t nearest, double d2) {
    if (d2 > worst.d2) worst = {d2, f, nearest};
  };
  if (from.size() * to.size() <= kBruteForcePairs) {
    for (std::uint32_t f : from) {
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t nearest = 0;
      for (std::uint32_t t : to) {
        const double d2 = (from_points[f] - to_points[t]).squaredNorm();
        if (d2 < best) {
          best = d2;
          nearest = t;
        }
      }
      consider(f, nearest, best);
    }
    return worst;
  }
  std::vector<Vector3d> local(to.size());
  for (std::size_t k = 0; k < to.size(); ++k) local[k] = to_points[to[k]];
  const NearestNeighbors tree(local);
  for (std::uint32_t f : from) {
    const NearestNeighbors::Neighbor m = tree.nearest(from_points[f]);
    consider(f, to[m.index], m.squared_distance);
  }
  return worst;
}

// H(A_i, B_i) and the pair (a_i, b_i) that realises it.
struct CellHausdorff {
  double h = 0.0;
  std::uint32_t a = 0, b = 0;
};

std::vector<std::uint32_t> indices_of(const std::vector<CodedPoint>& codes, std::size_t begin,
                                      std::size_t end) {
  std::vector<std::uint32_t> indices;
  indices.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) indices.push_back(codes[k].second);
  std::sort(indices.begin(), indices.end());
  return indices;
}

CellHausdorff cell_hausdorff(const std::vector<Vector3d>& a_points,
                             const std::vector<CodedPoint>& a_codes,
                             const std::vector<Vector3d>& b_points,
                             const std::vector<CodedPoint>& b_codes, const CellRuns& cell) {
  const std::vector<std::uint32_t> a = indices_of(a_codes, cell.a_begin, cell.a_end);
  const std::vector<std::uint32_t> b = indices_of(b_codes, cell.b_begin, cell.b_end);
  const Directed ab = directed_hausdorff(a_points, a, b_points, b);
  const Directed ba = directed_hausdorff(b_points, b, a_points, a);
  if (ab.d2 >= ba.d2) return {std::sqrt(ab.d2), ab.from, ab.to};
  return {std::sqrt(ba.d2), ba.to, ba.from};
}

using NormalAt = std::function<Vector3d(std::uint32_t reference_index)>;

ThesisOctreeMetrics compute(const std::vector<Vector3d>& compared,
                            const std::vector<Vector3d>& reference, const NormalAt* normal_at,
                            const ThesisOctreeOptions& options) {
  if (options.level < 0 || options.level > kMaxLevel) {
    throw InputError("thesis_octree", "octree level outside 0..21");
  }
  if (options.threads < 0) throw InputError("thesis_octree", "threads is negative");
  ThesisOctreeMetrics m;
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  arena.execute([&] {
    const Cube cube = common_cube(compared, reference);
    const std::vector<CodedPoint> a = sorted_codes(compared, cube);
    const std::vector<CodedPoint> b = sorted_codes(reference, cube);
    m.level = options.level > 0 ? options.level : best_level(a, b);
    const Partition p = partition(a, b, m.level, true);
    m.cells = p.shared.size();
    m.compared_only_cells = p.a_only;
    m.reference_only_cells = p.b_only;

    std::vector<CellHausdorff> per_cell(p.shared.size());
    std::vector<Vector3d> normals(normal_at ? p.shared.size() : 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.shared.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          per_cell[i] = cell_hausdorff(compared, a, reference, b, p.shared[i]);
                          if (normal_at) normals[i] = (*normal_at)(per_cell[i].b);
                        }
                      });

    // Sums in Morton order of the cells, compensated: deterministic and accurate.
    detail::CompensatedSum cc[3], ucm, scm[3];
    for (std::size_t i = 0; i < per_cell.size(); ++i) {
      const CellHausdorff& c = per_cell[i];
      const Vector3d cc_i = reference[c.b] - compared[c.a];  // H u_i, Eq 4.20
      ucm.add(c.h);                                          // Eq 4.21
      for (int d = 0; d < 3; ++d) {
        cc[d].add(cc_i[d]);
        if (normal_at) scm[d].add(c.h * normals[i][d]);  // Eq 4.22
      }
    }
    if (m.cells == 0) return;
    const double k = static_cast<double>(m.cells);
    for (int d = 0; d < 3; ++d) {
      m.c2c_vector[d] = cc[d].value() / k;
      m.c2m_signed_vector[d] = scm[d].value() / k;
    }
    m.c2c = m.c2c_vector.norm();
    m.c2m_unsigned = ucm.value() / k;
    m.c2m_signed = m.c2m_signed_vector.norm();
  });
  return m;
}

}  // namespace

ThesisOctreeMetrics thesis_octree_metrics(const std::vector<Vector3d>& compared,
                                          const std::vector<Vector3d>& reference,
                                          const std::vector<Vector3d>& reference_normals,
                                          const ThesisOctreeOptions& options) {
  require_points(compared, "the compared cloud");
  require_points(reference, "the reference cloud");
  if (!reference_normals.empty() && reference_normals.size() != reference.size()) {
    throw InputError("thesis_octree", "reference normals and points differ in number");
  }
  if (reference_normals.empty()) return compute(compared, reference, nullptr, options);
  const NormalAt normal_at = [&](std::uint32_t i) { return reference_normals[i]; };
  return compute(compared, reference, &normal_at, options);
}

ThesisOctreeMetrics thesis_octree_metrics(const std::vector<Vector3d>& compared,
                                          const geom::Mesh& reference,
                                          const std::vector<Vector3d>& reference_samples,
                                          const ThesisOctreeOptions& options) {
  require_points(compared, "the compared cloud");
  require_points(reference_samples, "the reference samples");
  const C2MReference mesh(reference);
  const NormalAt normal_at = [&](std::uint32_t i) {
    const geom::ClosestPoint c = mesh.query().closest_point(reference_samples[i]);
    return mesh.pseudo_normal(c.triangle, c.feature);
  };
  return compute(compared, reference_samples, &normal_at, options);
}

int cloudcompare_best_level(const std::vector<Vector3d>& compared,
                            const std::vector<Vector3d>& reference) {
  require_points(compared, "the compared cloud");
  require_points(reference, "the reference cloud");
  const Cube cube = common_cube(compared, reference);
  return best_level(sorted_codes(compared, cube), sorted_codes(reference, cube));
}

}  // namespace tactile::eval
