// PressureControlEnv: Eq 4.26, the contact curve, determinism, the observation layout.
#include "tactile/rl/pressure_control_env.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "tactile/geom/error.hpp"
#include "tactile/geom/grid_solid.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::rl {
namespace {

// A flat 100 x 100 mm slab, 10 mm high, in front of the arm: the reconstruction is near
// exact, the tool points straight down, so the contact curve has a closed form.
std::shared_ptr<const PressureSurface> flat_surface() {
  static const std::shared_ptr<const PressureSurface> surface = [] {
    geom::GridSurface top;
    top.rows = top.cols = 11;
    for (int r = 0; r < 11; ++r)
      for (int c = 0; c < 11; ++c) top.vertices.emplace_back(10.0 * c, 10.0 * r, 10.0);
    const geom::Mesh mesh =
        sense::place_on_table(geom::close_grid_to_solid(top, Eigen::Vector3d::UnitZ(), 0.0));
    PressureSurfaceOptions options = PressureSurfaceOptions::defaults();
    options.waypoints = 200;
    return std::make_shared<const PressureSurface>(mesh, options);
  }();
  return surface;
}

// Every per-episode randomisation pinned, so that the curve is the nominal one.
PressureControlOptions nominal_options() {
  PressureControlOptions o;
  o.stiffness_scale = {1.0, 1.0};
  o.baro_gain_scale = {1.0, 1.0};
  o.position_bias_mm = {0.0, 0.0};
  o.baro_drift_counts_per_s = {0.0, 0.0};
  o.latency_min_steps = o.latency_max_steps = 1;
  return o;
}

TEST(PressureReward, MatchesEq426AndFigure418) {
  struct Row {
    double baro, reward;
    bool terminal;
  };
  const Row table[] = {{-1.0, 0.0, true},   {0.0, 0.0, true},    {75.0, 0.5, false},
                       {150.0, 1.0, false}, {200.0, 1.0, false}, {250.0, 1.0, false},
                       {300.0, 0.5, false}, {350.0, 0.0, true},  {400.0, 0.0, true}};
  for (const Row& row : table) {
    EXPECT_DOUBLE_EQ(pressure_reward(row.baro), row.reward) << "baro " << row.baro;
    EXPECT_EQ(pressure_terminal(row.baro), row.terminal) << "baro " << row.baro;
  }
  EXPECT_EQ(pressure_reward(std::nan("")), 0.0);
  EXPECT_TRUE(pressure_terminal(std::nan("")));
}

TEST(PressureControlEnv, FlatSurfaceFollowsTheDocumentedContactCurve) {
  PressureControlEnv env(flat_surface(), nominal_options());
  env.reset(3);
  const PressureWaypoint& w = env.waypoint();
  // Nearly straight down: what remains is the estimated normal's sideways component
  // (reconstruction noise) that a 4-DoF arm cannot follow.
  EXPECT_LT(w.residual_tilt_rad, 0.035);
  const sense::CompliantModuleOptions& m = nominal_options().module;
  const double share =
      m.skin_stiffness_N_per_mm / (m.skin_stiffness_N_per_mm + m.stiffness_N_per_mm);
  // With the whole face pressed, the plate's centre gives way by the springs' share of
  // the footprint's mean height (the slope decouples: the footprint's first moments
  // vanish), whatever the small tilt of the estimated normal.
  double mean_height = 0.0;
  for (std::size_t i = 0; i < w.profile.samples.size(); ++i) {
    mean_height += w.profile.samples[i].weight * w.profile.height[i];
  }
  for (double offset : {-5.0, -4.0, -3.0, -2.0}) {
    const double d = share * (mean_height - offset * w.axis_along_normal);
    const double expected =
        m.baro_linear_counts_per_mm * d + m.baro_quadratic_counts_per_mm2 * d * d;
    EXPECT_NEAR(env.static_baro_counts(offset), expected, 1e-6 * (1.0 + expected))
        << "offset " << offset;
  }
  EXPECT_EQ(env.static_baro_counts(3.0), 0.0);  // lifted off: no contact, no counts
  // The band [150, 250] lies inside the action range: about 2-3 mm in.
  EXPECT_LT(env.static_baro_counts(-2.0 + mean_height), 160.0);
  EXPECT_GT(env.static_baro_counts(-3.0 + mean_height), 240.0);
}

TEST(PressureControlEnv, ReconstructionErrorOfTheFlatSlabIsSmall) {
  // Contacts are taken at the barometer trigger (30 counts + latency), so the estimate
  // lies a little inside the slab: p_i indents the module by a fraction of a millimetre.
  EXPECT_LT(flat_surface()->rms_gap_mm(), 1.5);
}

TEST(PressureControlEnv, SameSeedSameEpisodeAndOtherSeedOtherEpisode) {
  PressureControlEnv a(flat_surface()), b(flat_surface());
  const auto [obs_a, info_a] = a.reset(42);
  const auto [obs_b, info_b] = b.reset(42);
  EXPECT_EQ(obs_a, obs_b);
  for (int t = 0; t < 20; ++t) {
    const Action act = Action::Constant(1, -0.5 + 0.02 * t);
    const StepResult ra = a.step(act), rb = b.step(act);
    EXPECT_EQ(ra.obs, rb.obs);
    EXPECT_EQ(ra.reward, rb.reward);
  }
  const auto [obs_c, info_c] = b.reset(43);
  EXPECT_NE(obs_a, obs_c);
}

TEST(PressureControlEnv, ObservationLayoutIsEffortsBaroGravityCommand) {
  PressureControlEnv env(flat_surface(), nominal_options());
  EXPECT_EQ(env.observation_space().size(), kPressureObservationSize);
  EXPECT_EQ(env.action_space().size(), 1);
  env.reset(5);
  const StepResult r = env.step(Action::Constant(1, -0.5));
  // Straight down: the tool axis (tool x) is gravity's direction.
  EXPECT_NEAR(r.obs.segment<3>(kGravityX).norm(), 1.0, 1e-9);
  EXPECT_NEAR(r.obs(kGravityX), 1.0, 1e-3);
  // The noisy reading is the true level within a few noise standard deviations.
  EXPECT_NEAR(r.obs(kBaro), r.info.values.at("true_baro"), 8.0);
  EXPECT_NEAR(r.info.values.at("offset_mm"), -2.5, 1e-12);  // Eq 4.24: 5 mm × a
  // Joint 1 carries no gravity and the contact force is vertical: its effort is ~0, the
  // pitch joints' efforts are not.
  EXPECT_NEAR(r.obs(kEffort1), 0.0, 1e-6);
  EXPECT_GT(r.obs.segment<3>(kEffort1 + 1).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_DOUBLE_EQ(r.obs(kCommand), -0.5);  // the action just sent
}

TEST(PressureControlEnv, LastCommandIsObservedUnlessThesisObservation) {
  PressureControlOptions o = nominal_options();
  o.latency_min_steps = o.latency_max_steps = 2;
  PressureControlEnv env(flat_surface(), o);
  EXPECT_DOUBLE_EQ(env.reset(3).first(kCommand), 0.0);  // Algorithm 2: standing at p_i
  EXPECT_DOUBLE_EQ(env.step(Action::Constant(1, 0.3)).obs(kCommand), 0.3);
  EXPECT_DOUBLE_EQ(env.step(Action::Constant(1, 2.0)).obs(kCommand), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(env.observation_space().low()(kCommand), -1.0);
  EXPECT_DOUBLE_EQ(env.observation_space().high()(kCommand), 1.0);

  o.incremental = true;
  PressureControlEnv incremental(flat_surface(), o);
  EXPECT_DOUBLE_EQ(incremental.observation_space().high()(kCommand), 2.0);
  incremental.reset(3);
  incremental.step(Action::Constant(1, 0.5));
  EXPECT_DOUBLE_EQ(incremental.step(Action::Constant(1, 0.5)).obs(kCommand), 1.0);

  o.incremental = false;
  o.observe_command = false;
  PressureControlEnv thesis(flat_surface(), o);
  EXPECT_EQ(thesis.observation_space().size(), kPressureObservationSize - 1);
  EXPECT_EQ(pressure_observation_size(o), 8);
  EXPECT_EQ(thesis.reset(3).first.size(), 8);
}

TEST(PressureControlEnv, LatencyOfTwoStepsShowsThePreviousCommand) {
  PressureControlOptions o = nominal_options();
  o.latency_min_steps = o.latency_max_steps = 2;
  PressureControlEnv env(flat_surface(), o);
  env.reset(9);
  EXPECT_EQ(env.step(Action::Constant(1, -0.5)).info.values.at("offset_mm"), 0.0);
  EXPECT_EQ(env.step(Action::Constant(1, 0.2)).info.values.at("offset_mm"), -2.5);
  EXPECT_EQ(env.step(Action::Constant(1, 0.2)).info.values.at("offset_mm"), 1.0);
}

TEST(PressureControlEnv, IncrementalVariantAddsToTheLastCommand) {
  PressureControlOptions o = nominal_options();
  o.incremental = true;
  PressureControlEnv env(flat_surface(), o);
  env.reset(9);
  env.step(Action::Constant(1, -0.2));
  EXPECT_NEAR(env.step(Action::Constant(1, -0.2)).info.values.at("offset_mm"), -2.0, 1e-12);
}

TEST(PressureControlEnv, PressingTooHardTerminatesAndEpisodesTruncateAt50) {
  auto env = make_pressure_env(flat_surface(), nominal_options());
  env->reset(1);
  EXPECT_TRUE(env->step(Action::Constant(1, -1.0)).terminated);  // 5 mm in: > 350 counts
  env->reset(1);
  StepResult r;
  int steps = 0;
  do {
    r = env->step(Action::Constant(1, -0.5));
    ++steps;
  } while (!r.terminated && !r.truncated);
  EXPECT_EQ(steps, 50);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(PressureControlEnv, RejectsBadActionsAndOptions) {
  PressureControlEnv env(flat_surface());
  EXPECT_THROW(env.step(Action::Constant(1, 0.0)), Error);  // before reset
  env.reset(1);
  EXPECT_THROW(env.step(Action::Constant(2, 0.0)), InputError);
  EXPECT_THROW(env.step(Action::Constant(1, std::nan(""))), InputError);
  PressureControlOptions bad;
  bad.latency_min_steps = 3;
  bad.latency_max_steps = 2;
  EXPECT_THROW(PressureControlEnv(flat_surface(), bad), InputError);
}

TEST(PressureControlEnv, StepsAreCheap) {
  PressureControlEnv env(flat_surface());
  env.reset(1);
  const int n = 2000;
  const auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < n; ++t) {
    if (env.step(Action::Constant(1, -0.5)).terminated) env.reset(t);
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
      n;
  std::printf("pressure env: %.1f us per step\n", us);
  EXPECT_LT(us, 100.0);  // generous for a loaded machine; measured a few µs
}

}  // namespace
}  // namespace tactile::rl
