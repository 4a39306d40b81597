#include "ransac_prerejective.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "point_kd_tree.hpp"
#include "umeyama.hpp"

namespace tactile::eval::detail {
namespace {

// An index in [0, n) from the generator. The modulo's bias is below n / 2^64: nothing for
// cloud sizes. (std::uniform_int_distribution would do, but its algorithm is the standard
// library's choice, and the same seed must give the same poses everywhere.)
std::uint32_t draw(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::uint32_t>(rng() % n);
}

struct Hypothesis {
  std::vector<std::uint32_t> source;
  std::vector<std::uint32_t> target;
};

bool similar_edges(const Hypothesis& h, const std::vector<Eigen::Vector3d>& source,
                   const std::vector<Eigen::Vector3d>& target, double similarity) {
  const std::size_t n = h.source.size();
  const double min_ratio2 = similarity * similarity;  // compare squared lengths
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double ls = (source[h.source[i]] - source[h.source[j]]).squaredNorm();
    const double lt = (target[h.target[i]] - target[h.target[j]]).squaredNorm();
    const double ratio = ls < lt ? ls / lt : lt / ls;
    if (!(ratio >= min_ratio2)) return false;  // also refuses 0 / 0
  }
  return true;
}

Eigen::Matrix4d rigid_fit(const Hypothesis& h, const std::vector<Eigen::Vector3d>& source,
                          const std::vector<Eigen::Vector3d>& target) {
  PairMoments m;
  const double n = static_cast<double>(h.source.size());
  for (std::size_t i = 0; i < h.source.size(); ++i) {
    m.mean_src += source[h.source[i]] / n;
    m.mean_dst += target[h.target[i]] / n;
  }
  for (std::size_t i = 0; i < h.source.size(); ++i) {
    const Eigen::Vector3d s = source[h.source[i]] - m.mean_src;
    m.covariance += (target[h.target[i]] - m.mean_dst) * s.transpose() / n;
    m.variance_src += s.squaredNorm() / n;
  }
  const SimilarityParts parts = umeyama(m, false);
  return make_transform(parts.rotation, parts.translation);
}

struct Score {
  bool rejected = false;  // by the edge-length test
  bool accepted = false;  // enough inliers
  std::size_t inliers = 0;
  double error = std::numeric_limits<double>::infinity();
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
};

constexpr int kChunk = 4096;  // hypotheses drawn and scored together

}  // namespace

std::vector<std::vector<std::uint32_t>> nearest_features(const std::vector<Fpfh>& source,
                                                         const std::vector<Fpfh>& target, int k) {
  std::vector<std::vector<std::uint32_t>> out(source.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, source.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<std::pair<double, std::uint32_t>> d(target.size());
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        for (std::size_t j = 0; j < target.size(); ++j) {
                          double sum = 0.0;
                          for (int b = 0; b < kFpfhBins; ++b) {
                            const double diff = source[i][b] - target[j][b];
                            sum += diff * diff;
                          }
                          d[j] = {sum, static_cast<std::uint32_t>(j)};
                        }
                        std::partial_sort(d.begin(), d.begin() + k, d.end());
                        out[i].resize(k);
                        for (int q = 0; q < k; ++q) out[i][q] = d[q].second;
                      }
                    });
  return out;
}

RansacResult ransac_prerejective(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Fpfh>& source_features,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const std::vector<Fpfh>& target_features,
                                 const RansacParams& params) {
  RansacResult result;
  const int samples = params.samples;
  if (samples < 1 || params.randomness < 1 || source.size() < static_cast<std::size_t>(samples) ||
      target.size() < static_cast<std::size_t>(params.randomness)) {
    return result;
  }
  const std::vector<std::vector<std::uint32_t>> similar =
      nearest_features(source_features, target_features, params.randomness);

  const PointKdTree target_tree(target);
  const double max_d2 = params.max_correspondence_mm * params.max_correspondence_mm;
  const std::size_t min_inliers = static_cast<std::size_t>(
      std::ceil(params.inlier_fraction * static_cast<double>(source.size())));
  std::mt19937_64 rng(params.seed);
  Score best;
  int prerejected = 0;
  // Chunks of hypotheses: drawn in iteration order (the same seed gives the same
  // hypotheses), then scored in parallel; memory stays bounded for any iteration count.
  std::vector<Hypothesis> hypotheses;
  std::vector<Score> scores;
  for (std::int64_t first = 0; first < params.iterations; first += kChunk) {
    const std::int64_t count = std::min<std::int64_t>(kChunk, params.iterations - first);
    hypotheses.assign(static_cast<std::size_t>(count), Hypothesis{});
    for (Hypothesis& h : hypotheses) {
      while (h.source.size() < static_cast<std::size_t>(samples)) {
        const std::uint32_t s = draw(rng, source.size());
        if (std::find(h.source.begin(), h.source.end(), s) == h.source.end()) {
          h.source.push_back(s);
        }
      }
      for (std::uint32_t s : h.source) {
        h.target.push_back(similar[s][draw(rng, static_cast<std::size_t>(params.randomness))]);
      }
    }
    scores.assign(hypotheses.size(), Score{});
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, hypotheses.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const Hypothesis& h = hypotheses[k];
                          Score& s = scores[k];
                          if (!similar_edges(h, source, target, params.similarity)) {
                            s.rejected = true;
                            continue;
                          }
                          s.pose = rigid_fit(h, source, target);
                          const Eigen::Matrix3d r = s.pose.topLeftCorner<3, 3>();
                          const Eigen::Vector3d t = s.pose.topRightCorner<3, 1>();
                          double sum = 0.0;
                          std::uint32_t hint = PointKdTree::kNone;
                          for (const Eigen::Vector3d& p : source) {
                            double d2;
                            hint = target_tree.nearest(r * p + t, &d2, hint);
                            if (d2 < max_d2) {
                              ++s.inliers;
                              sum += d2;
                            }
                          }
                          if (s.inliers == 0) continue;
                          s.error = sum / static_cast<double>(s.inliers);
                          s.accepted = s.inliers >= min_inliers;
                        }
                      });
    // In iteration order: the earliest of equal errors wins.
    for (const Score& s : scores) {
      prerejected += s.rejected;
      if (s.accepted && (!best.accepted || s.error < best.error)) best = s;
    }
  }
  result.prerejected = prerejected;
  if (!best.accepted) return result;
  result.found = true;
  result.pose = best.pose;
  result.inliers = best.inliers;
  result.mean_squared_error = best.error;
  return result;
}

}  // namespace tactile::eval::detail
