#include "tactile/eval/distance_stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "compensated_sum.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::CompensatedSum;

// The kept values (valid, or all when `valid` is empty) of a metric, read in place.
// Value i is values[i * stride] (a strided view: a component of 3-vectors needs no copy).
struct KeptValues {
  const double* values;
  std::size_t stride;
  std::size_t count;
  const std::vector<std::uint8_t>& valid;
  double at(std::size_t i) const { return values[i * stride]; }
  template <class F>
  void for_each(F f) const {
    for (std::size_t i = 0; i < count; ++i) {
      if (valid.empty() || valid[i]) f(at(i));
    }
  }
};

// Exact order statistics of the kept values without copying them all (a 10M-point metric
// would need another 80 MB): a histogram of 2^16 bins over [lo, hi] finds the bin that
// holds rank k; when that bin holds at most 2^16 values they are copied and partially
// sorted, otherwise the window narrows to the bin's value range and the histogram repeats
// (until the values left are all equal). A value's bin is a monotonic function of the value,
// so the window always holds exactly the ranks [below, below + its count). The first
// histogram, over all values, is shared by every rank asked.
class OrderStatistics {
 public:
  OrderStatistics(const KeptValues& kept, double min, double max)
      : kept_(kept), min_(min), max_(max) {
    if (max > min) first_ = histogram(Bins(min, max));
  }

  // The k-th smallest (0-based), as a sort would give it.
  double kth_smallest(std::size_t k) const {
    double lo = min_, hi = max_;
    std::size_t below = 0;
    if (!(hi > lo)) return lo;
    std::vector<std::size_t> counts = first_;
    while (true) {
      const Bins bins(lo, hi);
      std::size_t b = 0;
      while (below + counts[b] <= k) below += counts[b++];
      if (counts[b] <= kBins) return nth_in_bin(bins, b, k - below, counts[b]);
      double bin_lo = hi, bin_hi = lo;  // the bin's exact value range
      kept_.for_each([&](double v) {
        if (bins.contains(v) && bins.of(v) == b) {
          bin_lo = std::min(bin_lo, v);
          bin_hi = std::max(bin_hi, v);
        }
      });
      if (!(bin_hi > bin_lo)) return bin_lo;  // all equal
      if (bin_lo == lo && bin_hi == hi) return nth_in_bin(bins, b, k - below, counts[b]);
      lo = bin_lo;
      hi = bin_hi;
      counts = histogram(Bins(lo, hi));
    }
  }

 private:
  static constexpr std::size_t kBins = std::size_t{1} << 16;

  // The window [lo, hi] cut into kBins bins (hi > lo).
  struct Bins {
    double lo, hi, scale;
    Bins(double l, double h) : lo(l), hi(h), scale(static_cast<double>(kBins) / (h - l)) {}
    bool contains(double v) const { return v >= lo && v <= hi; }
    std::size_t of(double v) const {
      return std::min(static_cast<std::size_t>((v - lo) * scale), kBins - 1);
    }
  };

  std::vector<std::size_t> histogram(const Bins& bins) const {
    std::vector<std::size_t> counts(kBins, 0);
    kept_.for_each([&](double v) {
      if (bins.contains(v)) ++counts[bins.of(v)];
    });
    return counts;
  }

  // The r-th smallest of the n values of bin b.
  double nth_in_bin(const Bins& bins, std::size_t b, std::size_t r, std::size_t n) const {
    std::vector<double> values;
    values.reserve(n);
    kept_.for_each([&](double v) {
      if (bins.contains(v) && bins.of(v) == b) values.push_back(v);
    });
    const auto nth = values.begin() + static_cast<std::ptrdiff_t>(r);
    std::nth_element(values.begin(), nth, values.end());
    return *nth;
  }

  const KeptValues& kept_;
  double min_, max_;
  std::vector<std::size_t> first_;
};

// Percentile q (0..100), numpy's default ("linear"): the value at rank h = q/100 (n - 1)
// interpolated between the closest ranks floor(h) and floor(h) + 1.
double percentile(const OrderStatistics& order, std::size_t count, double q) {
  const double h = q / 100.0 * static_cast<double>(count - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double fraction = h - static_cast<double>(lo);
  const double below = order.kth_smallest(lo);
  if (lo + 1 >= count || fraction == 0.0) return below;
  const double above = order.kth_smallest(lo + 1);
  return below + (above - below) * fraction;
}

}  // namespace

DistanceStats compute_stats(const std::vector<double>& values,
                            const std::vector<std::uint8_t>& valid, int bins) {
  return compute_stats(values.data(), 1, values.size(), valid, bins);
}

DistanceStats compute_stats(const double* values, std::size_t stride, std::size_t count,
                            const std::vector<std::uint8_t>& valid, int bins) {
  if (!valid.empty() && valid.size() != count) {
    throw InputError("compute_stats", "valid flags and values differ in number");
  }
  if (bins < 1) throw InputError("compute_stats", "fewer than one histogram bin");
  if (stride < 1) throw InputError("compute_stats", "stride below 1");
  DistanceStats s;
  const KeptValues kept{values, stride, count, valid};
  for (std::size_t i = 0; i < count; ++i) {
    if (!valid.empty() && valid[i] == 0) {
      ++s.invalid;
      continue;
    }
    if (!std::isfinite(kept.at(i))) {
      throw InputError("compute_stats", "value " + std::to_string(i) + " is not finite");
    }
    ++s.count;
  }
  s.histogram.counts.assign(static_cast<std::size_t>(bins), 0);
  if (s.count == 0) return s;

  const double n = static_cast<double>(s.count);
  CompensatedSum sum, sum_squares;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  kept.for_each([&](double v) {
    sum.add(v);
    sum_squares.add(v * v);
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  });
  s.mean = sum.value() / n;
  s.rms = std::sqrt(sum_squares.value() / n);
  // Two passes: the deviations from the mean, not sum v^2 - n mean^2, which cancels.
  CompensatedSum deviations;
  kept.for_each([&](double v) { deviations.add((v - s.mean) * (v - s.mean)); });
  s.std = std::sqrt(deviations.value() / n);

  s.histogram.min = s.min;
  s.histogram.max = s.max;
  const double width = (s.max - s.min) / bins;
  kept.for_each([&](double v) {
    std::size_t bin = 0;
    if (width > 0) {
      bin = static_cast<std::size_t>(std::min<double>((v - s.min) / width, bins - 1));
    }
    ++s.histogram.counts[bin];
  });

  const OrderStatistics order(kept, s.min, s.max);
  s.p50 = percentile(order, s.count, 50);
  s.p95 = percentile(order, s.count, 95);
  s.p99 = percentile(order, s.count, 99);
  return s;
}

}  // namespace tactile::eval
