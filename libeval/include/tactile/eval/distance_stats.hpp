#pragma once
// Summary statistics of a distance field, as CloudCompare reports them (population std)
// plus RMS, percentiles and a histogram.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tactile::eval {

struct Histogram {
  double min = 0.0;  // lower edge of the first bin
  double max = 0.0;  // upper edge of the last bin
  std::vector<std::size_t> counts;
};

struct DistanceStats {
  std::size_t count = 0;    // valid values
  std::size_t invalid = 0;  // points without a valid match (not in any figure below)
  double mean = 0.0;
  double std = 0.0;  // population standard deviation, sqrt(sum (v - mean)^2 / n)
  double rms = 0.0;
  double min = 0.0;
  double max = 0.0;
  double p50 = 0.0;  // percentiles by linear interpolation between closest ranks
  double p95 = 0.0;
  double p99 = 0.0;
  Histogram histogram;
};

// Statistics of `values` where valid[i] != 0 (valid empty: all valid). Compensated
// summation, so 1M points keep their digits. `bins` histogram bins over [min, max].
DistanceStats compute_stats(const std::vector<double>& values,
                            const std::vector<std::uint8_t>& valid = {}, int bins = 64);

// The same over a strided view, read in place: value i is values[i * stride], i < count
// (e.g. one component of a std::vector<Eigen::Vector3d>: its first double + k, stride 3).
DistanceStats compute_stats(const double* values, std::size_t stride, std::size_t count,
                            const std::vector<std::uint8_t>& valid = {}, int bins = 64);

}  // namespace tactile::eval
