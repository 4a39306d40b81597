#include "tactile/eval/distance_stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "compensated_sum.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::CompensatedSum;

// Percentile q (0..100) of the values, numpy's default ("linear"): the value at rank
// h = q/100 (n - 1) interpolated between the closest ranks floor(h) and floor(h) + 1.
// `sorted_from` tells how far `v` is already partitioned: elements before it are final.
double percentile(std::vector<double>& v, double q, std::size_t& sorted_from) {
  const double h = q / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double fraction = h - static_cast<double>(lo);
  // Percentiles are asked in increasing order, so each nth_element only needs the tail
  // that the previous one left unordered.
  std::nth_element(v.begin() + sorted_from, v.begin() + lo, v.end());
  sorted_from = lo;
  const double below = v[lo];
  if (lo + 1 >= v.size() || fraction == 0.0) return below;
  const double above = *std::min_element(v.begin() + lo + 1, v.end());
  return below + (above - below) * fraction;
}

}  // namespace

DistanceStats compute_stats(const std::vector<double>& values,
                            const std::vector<std::uint8_t>& valid, int bins) {
  if (!valid.empty() && valid.size() != values.size()) {
    throw InputError("compute_stats", "valid flags and values differ in number");
  }
  if (bins < 1) throw InputError("compute_stats", "fewer than one histogram bin");
  DistanceStats s;
  std::vector<double> kept;
  kept.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!valid.empty() && valid[i] == 0) {
      ++s.invalid;
      continue;
    }
    if (!std::isfinite(values[i])) {
      throw InputError("compute_stats", "value " + std::to_string(i) + " is not finite");
    }
    kept.push_back(values[i]);
  }
  s.count = kept.size();
  s.histogram.counts.assign(static_cast<std::size_t>(bins), 0);
  if (kept.empty()) return s;

  const double n = static_cast<double>(kept.size());
  CompensatedSum sum, sum_squares;
  s.min = s.max = kept[0];
  for (double v : kept) {
    sum.add(v);
    sum_squares.add(v * v);
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum.value() / n;
  s.rms = std::sqrt(sum_squares.value() / n);
  // Two passes: the deviations from the mean, not sum v^2 - n mean^2, which cancels.
  CompensatedSum deviations;
  for (double v : kept) deviations.add((v - s.mean) * (v - s.mean));
  s.std = std::sqrt(deviations.value() / n);

  s.histogram.min = s.min;
  s.histogram.max = s.max;
  const double width = (s.max - s.min) / bins;
  for (double v : kept) {
    std::size_t bin = 0;
    if (width > 0) {
      bin = static_cast<std::size_t>(std::min<double>((v - s.min) / width, bins - 1));
    }
    ++s.histogram.counts[bin];
  }

  std::size_t sorted_from = 0;
  s.p50 = percentile(kept, 50, sorted_from);
  s.p95 = percentile(kept, 95, sorted_from);
  s.p99 = percentile(kept, 99, sorted_from);
  return s;
}

}  // namespace tactile::eval
