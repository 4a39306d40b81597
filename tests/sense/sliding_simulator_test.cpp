#include "tactile/sense/sliding_simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tactile/geom/error.hpp"

namespace tactile::sense {
namespace {

// An idealised adjustment to 160-240 counts: a test input (the simulator knows no band).
SlidingSimulationOptions targeted(double lo = 160.0, double hi = 240.0) {
  SlidingSimulationOptions o;
  o.adjustment.target_min_counts = lo;
  o.adjustment.target_max_counts = hi;
  return o;
}

SlidingSimulation slide(const std::string& surface, bool adjust, std::uint64_t seed = 3,
                        bool drag = true) {
  SlidingSimulationOptions o = targeted();
  o.adjustment.on = adjust;
  o.arm_drag.on = drag;
  o.seed = seed;
  o.reconstruction_seed = 5;
  return simulate_sliding(surface, thesis_trajectories(3)[1], o);
}

TEST(SlidingSimulator, RecordsAt120HzWithAllChannels) {
  const SlidingSimulation s = slide("3b", true);
  EXPECT_NEAR(s.recording.mean_rate(), 120.0, 1e-6);
  EXPECT_TRUE(s.recording.channels.mag && s.recording.channels.baro && s.recording.channels.joints);
  EXPECT_GT(s.recording.size(), 300u);  // 20 mm at 6 mm/s plus still phases
}

TEST(SlidingSimulator, AdjustedPressureStaysNearTheBand) {
  const SlidingSimulation s = slide("3a", true);
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < s.true_counts.size(); ++i) {
    lo = std::min(lo, s.true_counts[i]);
    hi = std::max(hi, s.true_counts[i]);
  }
  EXPECT_GT(lo, 100.0);
  EXPECT_LT(hi, 300.0);
}

// Slips that release at least a third of the largest release, while sliding at constant
// speed (after the start ramp, before the stop); jitter adds many small ones.
int slips_at_constant_speed(const SlidingSimulation& s) {
  const double largest = *std::max_element(s.slip_N.begin(), s.slip_N.end());
  int n = 0;
  for (std::size_t i = 90; i + 90 < s.slip_N.size(); ++i) n += s.slip_N[i] > largest / 3.0;
  return n;
}

// RMS of the stick-slip vibration over the same frames.
double vibration_rms(const SlidingSimulation& s) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 90; i + 90 < s.vibration_mps2.size(); ++i, ++n)
    sum += s.vibration_mps2[i] * s.vibration_mps2[i];
  return std::sqrt(sum / static_cast<double>(n));
}

TEST(SlidingSimulator, SkinSlipsOncePerRidgeAtSpeedOverPitch) {
  // 6 mm/s: 5 mm ridges slip 1.2 times a second, 2 mm ridges 3 times (the skin alone: the
  // arm's drag, which stands the face still for part of the slide, off).
  for (const auto& [surface, pitch] :
       {std::pair<const char*, double>{"3a", 5.0}, {"3b", 3.0}, {"3c", 2.0}}) {
    const SlidingSimulation s = slide(surface, true, 3, false);
    const double seconds = (s.slip_N.size() - 180.0) / 120.0;
    EXPECT_NEAR(slips_at_constant_speed(s) / seconds, 6.0 / pitch, 0.25 * 6.0 / pitch) << surface;
  }
}

TEST(SlidingSimulator, SlipsRingTheFaceAtTenthsOfAG) {
  const SlidingSimulation s = slide("3b", true);
  const double rms = vibration_rms(s);
  EXPECT_GT(rms, 0.2);
  EXPECT_LT(rms, 3.0);
}

// The same slide pressed to a given level.
SlidingSimulation pressed(double counts, bool drag = true) {
  SlidingSimulationOptions o = targeted(counts, counts);
  o.seed = 3;
  o.arm_drag.on = drag;
  return simulate_sliding("3b", thesis_trajectories(3)[1], o);
}

TEST(SlidingSimulator, VibrationFollowsTheNormalForceAndVanishesWithoutContact) {
  // No level-dependent gain: without the arm's drag the slips' ringing grows with N.
  const double light = vibration_rms(pressed(40.0, false));
  const double moderate = vibration_rms(pressed(200.0, false));
  EXPECT_LT(light, 0.5 * moderate);
  EXPECT_GT(vibration_rms(pressed(400.0, false)), moderate);
  // Frames without contact carry no interlock.
  const SlidingSimulation s = slide("3b", false);
  for (std::size_t i = 0; i < s.touching.size(); ++i)
    if (!s.touching[i]) {
      EXPECT_EQ(s.interlock_N[i], 0.0);
    }
}

TEST(SlidingSimulator, HeavierPressureMakesTheArmLagAndStandLonger) {
  // The lag while sliding is (mu_k N + c_a v) / k_a; the face stands after the start until
  // k_a x = mu_s N: both grow with N (the "too heavy" failure, Section 5.4).
  auto stuck_frames = [](const SlidingSimulation& s) {
    return std::count(s.stuck.begin(), s.stuck.end(), true);
  };
  const SlidingSimulation moderate = pressed(200.0), heavy = pressed(450.0);
  const double lag_moderate = *std::max_element(moderate.lag_mm.begin(), moderate.lag_mm.end());
  const double lag_heavy = *std::max_element(heavy.lag_mm.begin(), heavy.lag_mm.end());
  EXPECT_GT(lag_heavy, 1.3 * lag_moderate);
  EXPECT_GT(stuck_frames(heavy), stuck_frames(moderate));
  const SlidingSimulation off = pressed(200.0, false);
  EXPECT_EQ(*std::max_element(off.lag_mm.begin(), off.lag_mm.end()), 0.0);
}

TEST(SlidingSimulator, AdjustedPlacementNeedsTargetLevels) {
  SlidingSimulationOptions o;  // no target levels
  EXPECT_THROW(simulate_sliding("3a", thesis_trajectories(1)[0], o), InputError);
  o.adjustment.on = false;
  EXPECT_NO_THROW(simulate_sliding("3a", thesis_trajectories(1)[0], o));
  o = targeted();
  o.arm_drag.kinetic_friction = 2.0;  // above mu_s
  EXPECT_THROW(simulate_sliding("3a", thesis_trajectories(1)[0], o), InputError);
}

TEST(SlidingSimulator, SameSeedSameBitsOtherSeedOtherNoise) {
  const SlidingSimulation a = slide("3d", false, 9), b = slide("3d", false, 9),
                          c = slide("3d", false, 10);
  ASSERT_EQ(a.recording.size(), b.recording.size());
  for (std::size_t i = 0; i < a.recording.size(); ++i) {
    ASSERT_EQ(a.recording.frames[i].acc, b.recording.frames[i].acc);
    ASSERT_EQ(a.recording.frames[i].baro, b.recording.frames[i].baro);
  }
  EXPECT_NE(a.recording.frames[50].acc, c.recording.frames[50].acc);
}

TEST(SlidingSimulator, WithoutAdjustmentPressureVariesMore) {
  double spread_on = 0.0, spread_off = 0.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SlidingSimulationOptions o = targeted();
    o.seed = seed;
    o.reconstruction_seed = seed;
    for (bool on : {true, false}) {
      o.adjustment.on = on;
      const SlidingSimulation s = simulate_sliding("3b", thesis_trajectories(1)[0], o);
      const auto [lo, hi] = std::minmax_element(s.true_counts.begin(), s.true_counts.end());
      (on ? spread_on : spread_off) += *hi - *lo;
    }
  }
  EXPECT_GT(spread_off, 1.5 * spread_on);
}

// Mean gyro x over the first standing phase (frames 5..25): the bias plus averaged noise.
double standing_gyro_x(std::uint64_t seed, std::uint64_t device_seed) {
  SlidingSimulationOptions o = targeted();
  o.seed = seed;
  o.device_seed = device_seed;
  const SlidingSimulation s = simulate_sliding("3a", thesis_trajectories(1)[0], o);
  double sum = 0.0;
  for (int i = 5; i < 25; ++i) sum += s.recording.frames[static_cast<std::size_t>(i)].gyro.x();
  return sum / 20.0;
}

TEST(SlidingSimulator, ExecutionsOfOneDeviceShareTheirBiases) {
  // Gyro noise averaged over 20 frames: ~0.0005 rad/s; biases are drawn in +-0.17 rad/s.
  EXPECT_NEAR(standing_gyro_x(1, 4), standing_gyro_x(2, 4), 0.003);
  EXPECT_GT(std::abs(standing_gyro_x(1, 4) - standing_gyro_x(1, 5)), 0.003);
}

TEST(SlidingSimulator, RejectsInvalidStickSlipOptions) {
  SlidingSimulationOptions o = targeted();
  o.stick_slip.moving_mass_kg = 0.0;
  EXPECT_THROW(simulate_sliding("3a", thesis_trajectories(1)[0], o), InputError);
  o = targeted();
  o.stick_slip.release_fraction = 1.0;
  EXPECT_THROW(simulate_sliding("3a", thesis_trajectories(1)[0], o), InputError);
}

TEST(SlidingSimulator, RejectsFlatSurfaceNamesAndOffSurfaceWaypoints) {
  EXPECT_THROW(simulate_sliding("mug", thesis_trajectories(1)[0]), InputError);
  SlidingTrajectory t{"bad", {{-20.0, 10.0}, {-10.0, 10.0}}, {}};
  EXPECT_THROW(simulate_sliding("3a", t), InputError);
  EXPECT_THROW(thesis_trajectories(0), InputError);
}

// Joint poses (librl's planned or adjusted pose_i) are commanded as they are: without
// repeatability and jitter the arm starts and ends on them, and the pressure follows.
TEST(SlidingSimulator, JointPosesAreCommandedAsGiven) {
  const SlidingSimulation placed = slide("3c", true);
  SlidingTrajectory poses{"poses", {}, {}};
  poses.joint_waypoints = {placed.recording.frames.front().joints,
                           placed.recording.frames.back().joints};
  SlidingSimulationOptions o = targeted();
  o.adjustment.repeatability_std_mm = 0.0;
  o.motion.jitter_std_ticks = 0.0;
  o.quantise_joints = false;
  const SlidingSimulation s = simulate_sliding("3c", poses, o);
  EXPECT_LT((s.recording.frames.front().joints - poses.joint_waypoints.front()).norm(), 1e-12);
  EXPECT_LT((s.recording.frames.back().joints - poses.joint_waypoints.back()).norm(), 1e-12);
  EXPECT_NEAR(s.true_counts.front(), placed.true_counts.front(), 40.0);
  EXPECT_TRUE(std::all_of(s.touching.begin(), s.touching.end(), [](bool b) { return b; }));

  poses.joint_waypoints.back()(1) = std::nan("");
  EXPECT_THROW(simulate_sliding("3c", poses, o), InputError);
  poses.joint_waypoints.pop_back();
  EXPECT_THROW(simulate_sliding("3c", poses, o), InputError);
}

}  // namespace
}  // namespace tactile::sense
