#pragma once
// The active-probing loop that `tactile probe --active` and `tactile experiment active`
// share (doc/probing.md, "Active probing"): a coarse seed grid over the probing area, then
// each next approach point chosen among candidates on a lattice over the area (active: the
// largest expected reduction of the GPIS posterior variance over the footprint, or the
// largest variance, sense::NextBestTouch; random: a seeded draw), probed in
// the probing simulator (sense::ProbingSession: the real contact model and noise), its
// contact extracted from the recording by the real-data code (extract_contacts).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tactile/geom/contact.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/sense/active_probing.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::cli {

struct ActiveProbingOptions {
  std::string order = "active";  // active | random
  // The active order's choice: integrated (expected reduction of the integrated variance
  // by a touch's value and gradient), integrated-value (by its value alone) or variance
  // (the largest variance); sense::TouchCriterion.
  std::string criterion = "integrated";
  std::uint64_t order_seed = 1;    // random order's generator
  int seed_grid = 3;               // seed: seed_grid x seed_grid over the area (corners included)
  double candidate_step_mm = 5.0;  // candidate lattice over the area
  double max_tilt_deg = 10.0;      // sense::ReachOptions::max_tilt_rad
  double refit_growth = 1.5;       // hyperparameters refitted when the contacts grew this much
  std::vector<int> checkpoints;    // contact counts (probed approaches) for on_checkpoint
  // Which contacts the GP uses. false: kArmTouchedFirst is ignored (every other flag drops
  // the contact); true: every flagged contact is dropped. The exception dates from when
  // extract_contacts' effort test spanned the whole transit from the previous contact, whose
  // change of posture alone tripped it in the active and random orders; it now looks at the
  // vertical descent only, and the two settings gave the same contacts and the same
  // active.json on the default experiment (doc/probing.md, "Flags").
  bool strict_flags = false;
  // The GP's noise levels: fitted by marginal likelihood (true) or the library's fixed
  // defaults (geom::GpImplicitSurfaceOptions::fit_noise).
  bool fit_noise = geom::GpImplicitSurfaceOptions{}.fit_noise;
};

// The rectangle probed (base frame xy, mm).
struct ProbingArea {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
};

struct ActiveProbingRun {
  sense::ProbingSimulation simulation;      // the whole session (1 x n plan)
  std::vector<geom::Contact> contacts;      // extracted from the final recording
  std::vector<Eigen::Vector2d> candidates;  // the lattice
  std::vector<bool> reachable;              // per candidate
  std::vector<std::size_t> chosen;          // candidate index per approach after the seed
  std::vector<double> plan_seconds;         // per chosen approach: GP update + choice
  int refits = 0;
  double refit_seconds = 0.0;      // hyperparameters by marginal likelihood, all refits
  double refit_max_seconds = 0.0;  // the longest refit
  double extract_seconds = 0.0;
  geom::GpHyperparameters hyper;  // the last fit
};

// Called at each checkpoint with the usable contacts so far and the GPIS fitted on them
// (the planner's current hyperparameters).
using CheckpointFn = std::function<void(int approaches, const std::vector<geom::Contact>& contacts,
                                        const geom::GpImplicitSurface& surface)>;

// The candidate lattice over the area (rows along y, cols along x, both ends included).
std::vector<Eigen::Vector2d> area_lattice(const ProbingArea& area, double step_mm);

// The criterion named "integrated", "integrated-value" or "variance"; throws InputError("active
// probing", ...) for any other name.
sense::TouchCriterion touch_criterion(const std::string& name);

// The criteria as `--criterion` offers them, for the help of every command that has it.
inline constexpr const char* kCriterionHelp =
    "integrated (largest expected reduction of the GPIS variance over the footprint by a "
    "touch's value and normal), integrated-value (the same for its value alone) or variance "
    "(largest variance)";

// Probes `truth` (base frame) with `budget` approaches in all (the seed's included).
// Throws InputError("active probing", ...) for a budget below the seed's size, an area of
// zero width, an order other than active/random, a criterion other than
// integrated/variance, or when no candidate is reachable; and
// what the simulator throws.
ActiveProbingRun run_active_probing(const geom::Mesh& truth, const ProbingArea& area,
                                    double module_offset_mm, int budget,
                                    const sense::ProbingSimulationOptions& simulation,
                                    const ActiveProbingOptions& options,
                                    const CheckpointFn& on_checkpoint = {});

// The GPIS of the experiments and of the active loop: the given contacts, the default
// noise levels, fixed or (fit_noise) fitted with the other hyperparameters by marginal
// likelihood (from `warm`, when given, by Nelder-Mead only).
geom::GpImplicitSurface fit_gpis(const std::vector<geom::Contact>& contacts,
                                 const std::optional<geom::GpHyperparameters>& warm,
                                 bool fit_noise);

// The contacts the GP uses (ActiveProbingOptions::strict_flags).
bool usable_contact(const geom::Contact& contact, bool strict_flags);
std::vector<geom::Contact> usable_contacts(const std::vector<geom::Contact>& contacts,
                                           bool strict_flags);

}  // namespace tactile::cli
