// Active probing: reachability of vertical approaches and the next-best-touch planner
// (active_probing.hpp).
#include "tactile/sense/active_probing.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "tactile/geom/error.hpp"

namespace tactile::sense {
bool vertical_approach_reachable(const OpenManipulatorX& arm, const Eigen::Vector2d& xy,
                                 double z_top, double z_bottom, const ReachOptions& reach) {
  if (!xy.allFinite() || !std::isfinite(z_top) || !std::isfinite(z_bottom) ||
      !std::isfinite(reach.pitch_rad)) {
    throw InputError("reach", "approach point, heights and pitch must be finite");
  }
  if (z_top < z_bottom) throw InputError("reach", "z_top is below z_bottom");
  if (reach.heights < 2) throw InputError("reach", "at least 2 heights");
  if (!(reach.max_tilt_rad >= 0.0) || !std::isfinite(reach.max_tilt_rad)) {
    throw InputError("reach", "the tilt limit must be finite and >= 0");
  }
  for (int i = 0; i < reach.heights; ++i) {
    const double z = z_top + (z_bottom - z_top) * i / (reach.heights - 1);
    try {
      const IkResult ik = arm.inverse({xy.x(), xy.y(), z}, reach.pitch_rad);
      if (!ik.exact && std::abs(ik.pitch - reach.pitch_rad) > reach.max_tilt_rad) return false;
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
}

NextBestTouch::NextBestTouch(const OpenManipulatorX& arm, std::vector<Eigen::Vector2d> candidates,
                             double z_top, double z_bottom, const geom::GpHyperparameters& hyper,
                             const ReachOptions& reach, TouchCriterion criterion)
    : candidates_(std::move(candidates)), model_(hyper), criterion_(criterion) {
  if (candidates_.empty()) throw InputError("planner", "no candidate approach points");
  reachable_.resize(candidates_.size());
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (!candidates_[i].allFinite()) {
      throw InputError("planner", "candidate " + std::to_string(i) + " is not finite");
    }
    reachable_[i] = vertical_approach_reachable(arm, candidates_[i], z_top, z_bottom, reach);
  }
  used_.assign(candidates_.size(), false);
  heights_.assign(candidates_.size(), 0.5 * (z_top + z_bottom));
  stddev_.assign(candidates_.size(), 0.0);
}

void NextBestTouch::set_heights(std::vector<double> heights) {
  if (heights.size() != candidates_.size()) {
    throw InputError("planner", "one height per candidate");
  }
  for (double z : heights) {
    if (!std::isfinite(z)) throw InputError("planner", "heights must be finite");
  }
  heights_ = std::move(heights);
  integrated_.reset();
}

void NextBestTouch::set_hyperparameters(const geom::GpHyperparameters& hyper) {
  IncrementalGpVariance model(hyper);
  for (const Eigen::Vector3d& p : contacts_) model.add(p);
  model_ = std::move(model);
  integrated_.reset();
}

void NextBestTouch::add_contact(const Eigen::Vector3d& p) {
  model_.add(p);
  contacts_.push_back(p);
  if (integrated_) integrated_->add(p);
}

const IntegratedVarianceReduction& NextBestTouch::integrated() {
  if (!integrated_) {
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      points.emplace_back(candidates_[i].x(), candidates_[i].y(), heights_[i]);
    }
    integrated_.emplace(model_.hyperparameters(), std::move(points));
    for (const Eigen::Vector3d& p : contacts_) integrated_->add(p);
  }
  return *integrated_;
}

void NextBestTouch::mark_used(std::size_t candidate) {
  if (candidate >= candidates_.size()) throw InputError("planner", "no such candidate");
  used_[candidate] = true;
}

std::optional<std::size_t> NextBestTouch::next() {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    stddev_[i] = 0.0;
    if (reachable_[i] && !used_[i]) open.push_back(i);
  }
  if (open.empty()) return std::nullopt;
  std::vector<double> score(open.size());
  if (criterion_ != TouchCriterion::Variance) {
    const IntegratedVarianceReduction& model = integrated();
    const bool whole_touch = criterion_ == TouchCriterion::IntegratedVariance;
    for (std::size_t k = 0; k < open.size(); ++k) {
      score[k] = whole_touch ? model.reduction(open[k]) : model.value_reduction(open[k]);
      stddev_[open[k]] = std::sqrt(model.variance(open[k]));
    }
  } else {
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i : open)
      points.emplace_back(candidates_[i].x(), candidates_[i].y(), heights_[i]);
    score = model_.variances(points);
    for (std::size_t k = 0; k < open.size(); ++k) stddev_[open[k]] = std::sqrt(score[k]);
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < open.size(); ++k) {
    if (score[k] > score[best]) best = k;
  }
  return open[best];
}

}  // namespace tactile::sense
