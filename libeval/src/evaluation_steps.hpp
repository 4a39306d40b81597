#pragma once
// The steps of an evaluation that evaluate() (whole clouds) and evaluate_in_chunks()
// (a cloud streamed from a file) share, so that both give the same statistics, fits and
// output columns from the same per-point distances (not installed).
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "cloud_io_common.hpp"
#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/evaluation.hpp"

namespace tactile::eval::detail {

// Records each finished step in the result and tells the caller.
class StepTimer {
 public:
  using Clock = std::chrono::steady_clock;
  StepTimer(EvaluationResult& result, const ProgressCallback& progress)
      : result_(result), progress_(progress), start_(Clock::now()), last_(start_) {}
  void done(const std::string& step) {
    const Clock::time_point now = Clock::now();
    result_.timings.emplace_back(step, std::chrono::duration<double>(now - last_).count());
    last_ = now;
    if (progress_) progress_(step, std::chrono::duration<double>(now - start_).count());
  }

 private:
  EvaluationResult& result_;
  const ProgressCallback& progress_;
  Clock::time_point start_;
  Clock::time_point last_;
};

// A cloud geometry's own points; InputError("evaluation", "a cloud without points") when it
// has none.
const geom::PointCloud& own_points(const Geometry& g);

// The kernels' options as the evaluation's ask; the kernel progress goes to
// options.kernel_progress under `step`.
C2MOptions c2m_options(const EvaluationOptions& options, const std::string& step = "c2m");
C2COptions c2c_options(const EvaluationOptions& options, const std::string& step = "c2c");

// CloudCompare's -MAX_DIST (MaxDistanceMode::Clamp; nothing otherwise): points beyond
// max_distance take that value and become valid. Idempotent, and point by point, so a
// field clamped block by block is the whole field clamped.
void clamp_c2m(DistanceField& field, const EvaluationOptions& options);
void clamp_c2c(DistanceField& field, const EvaluationOptions& options);

// Once result.field holds C2M (or C2C) for every point: the clamp of
// MaxDistanceMode::Clamp, then the statistics; c2m_unsigned_only drops the signed values.
void finish_c2m(EvaluationResult& result, const EvaluationOptions& options);
void finish_c2c(EvaluationResult& result, const EvaluationOptions& options);

// The Gaussian and Weibull fits of every metric with two values or more.
void add_distribution_fits(EvaluationResult& result);

// (field name, column) of every metric `field` holds, sorted by name (the order of
// PointCloud::scalars); invalid points read NaN. With `horizontal_split` C2C is written as
// c2c_xy and c2c_z, computed into `horizontal`, which must outlive the columns.
std::vector<std::pair<std::string, PlyColumn>> distance_columns(const DistanceField& field,
                                                                bool horizontal_split,
                                                                std::vector<double>* horizontal);

}  // namespace tactile::eval::detail
