// The active-probing loop (active_probing_cli.hpp).
#include "active_probing_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/sense/active_probing.hpp"
#include "tactile/sense/contact_flags.hpp"
#include "tactile/sense/probing_contacts.hpp"

namespace tactile::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Height of the GPIS mean's zero crossing above each candidate: Newton steps along z from
// the contacts' mean height, clamped to the descent's range.
std::vector<double> candidate_heights(const geom::GpImplicitSurface& surface,
                                      const std::vector<Eigen::Vector2d>& candidates, double z_top,
                                      double z_bottom) {
  double z0 = 0.0;
  for (const geom::Contact& c : surface.contacts()) z0 += c.position.z();
  z0 /= static_cast<double>(surface.contacts().size());
  std::vector<double> out(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    double z = z0;
    for (int k = 0; k < 6; ++k) {
      Eigen::Vector3d gradient;
      const double f = surface.mean({candidates[i].x(), candidates[i].y(), z}, &gradient);
      z = std::clamp(z - f / std::max(0.2, gradient.z()), z_bottom, z_top);
    }
    out[i] = z;
  }
  return out;
}

}  // namespace

bool usable_contact(const geom::Contact& contact, bool strict_flags) {
  const std::uint32_t ignored = strict_flags ? 0u : sense::kArmTouchedFirst;
  return (contact.flags & ~ignored) == 0;
}

std::vector<geom::Contact> usable_contacts(const std::vector<geom::Contact>& contacts,
                                           bool strict_flags) {
  std::vector<geom::Contact> good;
  for (const geom::Contact& c : contacts) {
    if (usable_contact(c, strict_flags)) good.push_back(c);
  }
  return good;
}

geom::GpImplicitSurface fit_gpis(const std::vector<geom::Contact>& contacts,
                                 const std::optional<geom::GpHyperparameters>& warm,
                                 bool fit_noise) {
  geom::GpImplicitSurfaceOptions options;
  options.fit_noise = fit_noise;
  if (warm) {
    options.initial_length_scale = warm->length_scale;
    options.initial_signal_std = warm->signal_std;
    if (fit_noise) {  // the noise the last fit found is where this one starts
      options.value_noise = warm->value_noise;
      options.gradient_noise = warm->gradient_noise;
    }
    options.fit.sweeps = 0;
    options.fit.nelder_mead_steps = 15;
  }
  return geom::GpImplicitSurface(contacts, options);
}

std::vector<Eigen::Vector2d> area_lattice(const ProbingArea& area, double step_mm) {
  const Eigen::Vector2d size = area.hi - area.lo;
  const int cols = std::max(2, static_cast<int>(std::ceil(size.x() / step_mm - 1e-9)) + 1);
  const int rows = std::max(2, static_cast<int>(std::ceil(size.y() / step_mm - 1e-9)) + 1);
  std::vector<Eigen::Vector2d> out;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      out.emplace_back(area.lo.x() + size.x() * c / (cols - 1),
                       area.lo.y() + size.y() * r / (rows - 1));
    }
  }
  return out;
}

sense::TouchCriterion touch_criterion(const std::string& name) {
  if (name == "integrated") return sense::TouchCriterion::IntegratedVariance;
  if (name == "integrated-value") return sense::TouchCriterion::IntegratedValueVariance;
  if (name == "variance") return sense::TouchCriterion::Variance;
  throw InputError(
      "active probing",
      "criterion must be integrated, integrated-value or variance, not '" + name + "'");
}

ActiveProbingRun run_active_probing(const geom::Mesh& truth, const ProbingArea& area,
                                    double module_offset_mm, int budget,
                                    const sense::ProbingSimulationOptions& simulation,
                                    const ActiveProbingOptions& o,
                                    const CheckpointFn& on_checkpoint) {
  const bool active = o.order == "active";
  if (!active && o.order != "random") {
    throw InputError("active probing", "order must be active or random, not '" + o.order + "'");
  }
  const sense::TouchCriterion criterion = touch_criterion(o.criterion);
  if (o.seed_grid < 2) throw InputError("active probing", "the seed grid needs >= 2 x 2");
  if (budget < o.seed_grid * o.seed_grid) {
    throw InputError("active probing", "the budget " + std::to_string(budget) +
                                           " is below the seed's " +
                                           std::to_string(o.seed_grid * o.seed_grid) + " touches");
  }
  if (!area.lo.allFinite() || !area.hi.allFinite() || (area.hi - area.lo).minCoeff() <= 0.0) {
    throw InputError("active probing", "the probing area has no width");
  }
  if (!(o.candidate_step_mm > 0.0)) {
    throw InputError("active probing", "the candidate step must be > 0");
  }
  ActiveProbingRun run;
  run.candidates = area_lattice(area, o.candidate_step_mm);
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = module_offset_mm;
  const sense::OpenManipulatorX arm(geometry);
  const auto kinematics = [&arm](const Eigen::Vector4d& q) { return arm.forward(q).position; };
  sense::ProbingSession session(truth, module_offset_mm, simulation, o.candidate_step_mm);
  sense::ReachOptions reach;
  reach.max_tilt_rad = o.max_tilt_deg * M_PI / 180.0;
  geom::GpHyperparameters hyper;  // until the seed's fit
  sense::NextBestTouch planner(arm, run.candidates, session.hover_z(), session.lowest_z(), hyper,
                               reach, criterion);
  run.reachable = planner.reachable();
  if (std::none_of(run.reachable.begin(), run.reachable.end(), [](bool b) { return b; })) {
    throw InputError("active probing", "no candidate approach point is within the arm's reach");
  }
  std::mt19937_64 rng(o.order_seed);

  std::vector<geom::Contact> contacts;
  const auto extract = [&] {
    const auto t = std::chrono::steady_clock::now();
    contacts = sense::extract_contacts(session.simulation().recording, session.simulation().plan,
                                       kinematics)
                   .contacts;
    run.extract_seconds += seconds_since(t);
  };
  const auto nearest_candidate = [&](const Eigen::Vector2d& xy) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < run.candidates.size(); ++i) {
      if ((run.candidates[i] - xy).squaredNorm() < (run.candidates[best] - xy).squaredNorm()) {
        best = i;
      }
    }
    return best;
  };
  // Seed: a coarse grid over the area, reachable points only.
  int approaches = 0;
  for (int r = 0; r < o.seed_grid; ++r) {
    for (int c = 0; c < o.seed_grid; ++c) {
      const Eigen::Vector2d xy(area.lo.x() + (area.hi.x() - area.lo.x()) * c / (o.seed_grid - 1),
                               area.lo.y() + (area.hi.y() - area.lo.y()) * r / (o.seed_grid - 1));
      if (!sense::vertical_approach_reachable(arm, xy, session.hover_z(), session.lowest_z(),
                                              reach)) {
        continue;
      }
      const std::size_t k = nearest_candidate(xy);
      if ((run.candidates[k] - xy).norm() < 1e-9) planner.mark_used(k);
      session.probe(xy);
      ++approaches;
    }
  }
  extract();
  const auto usable = [&] { return usable_contacts(contacts, o.strict_flags); };
  if (usable().size() < 3) {
    throw InputError("active probing", "the seed gave fewer than 3 usable contacts");
  }
  for (const geom::Contact& c : usable()) planner.add_contact(c.position);
  std::optional<geom::GpImplicitSurface> surface;
  int fitted_at = 0;
  const auto refit = [&] {
    const auto t = std::chrono::steady_clock::now();
    std::optional<geom::GpHyperparameters> warm;
    if (surface) warm = surface->gp().hyperparameters();
    surface.emplace(fit_gpis(usable(), warm, o.fit_noise));
    run.hyper = surface->gp().hyperparameters();
    if (active) {
      planner.set_hyperparameters(run.hyper);
      planner.set_heights(
          candidate_heights(*surface, run.candidates, session.hover_z(), session.lowest_z()));
    }
    run.refit_seconds += seconds_since(t);
    run.refit_max_seconds = std::max(run.refit_max_seconds, seconds_since(t));
    ++run.refits;
    fitted_at = approaches;
  };
  const auto is_checkpoint = [&](int n) {
    return std::find(o.checkpoints.begin(), o.checkpoints.end(), n) != o.checkpoints.end();
  };
  refit();
  if (on_checkpoint && is_checkpoint(approaches)) {
    on_checkpoint(approaches, usable(), *surface);
  }
  std::vector<std::size_t> random_order;
  for (std::size_t i = 0; i < run.candidates.size(); ++i) {
    if (run.reachable[i] && !planner.used()[i]) random_order.push_back(i);
  }
  std::shuffle(random_order.begin(), random_order.end(), rng);
  std::size_t random_next = 0;

  while (approaches < budget) {
    auto t = std::chrono::steady_clock::now();
    std::optional<std::size_t> choice;
    if (active) {
      choice = planner.next();
    } else if (random_next < random_order.size()) {
      choice = random_order[random_next++];
    }
    double planning = seconds_since(t);
    if (!choice) break;
    planner.mark_used(*choice);
    run.chosen.push_back(*choice);
    session.probe(run.candidates[*choice]);
    ++approaches;
    extract();
    const int col = approaches - 1;
    for (const geom::Contact& c : contacts) {
      if (c.col == col && usable_contact(c, o.strict_flags) && active) {
        t = std::chrono::steady_clock::now();
        planner.add_contact(c.position);
        planning += seconds_since(t);
      }
    }
    run.plan_seconds.push_back(planning);
    const bool checkpoint = is_checkpoint(approaches);
    if (checkpoint || (active && approaches >= o.refit_growth * fitted_at)) refit();
    if (on_checkpoint && checkpoint) on_checkpoint(approaches, usable(), *surface);
  }
  run.simulation = session.simulation();
  run.contacts = contacts;
  return run;
}

}  // namespace tactile::cli
