// Active probing (active_probing.hpp, ProbingSession): the incremental GP variance against
// GpRegression built from scratch, the reach screen against exact inverse kinematics, the
// planner never choosing an unreachable candidate (although those have the larger
// variance), and ProbingSession reproducing simulate_probing's recording.
#include "tactile/sense/active_probing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/sense/probing_simulator.hpp"
#include "test_support.hpp"

namespace tactile::sense {
namespace {

geom::GpHyperparameters hyper() { return testing::active_probing_gp(); }

TEST(IncrementalGpVariance, EqualsTheFullFactorisation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  IncrementalGpVariance model(hyper());
  geom::GpObservations obs;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.1 * u(rng));
    model.add(p);
    obs.value_points.push_back(p);
    obs.values.push_back(0.0);
    obs.gradient_points.push_back(p);
    obs.gradients.push_back(Eigen::Vector3d::UnitZ());
  }
  const geom::GpRegression full(obs, hyper());
  ASSERT_EQ(full.jitter(), 0.0);
  std::vector<Eigen::Vector3d> queries;
  for (int i = 0; i < 40; ++i) queries.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  const std::vector<double> v = model.variances(queries);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    EXPECT_NEAR(v[i], full.variance(queries[i]), 1e-9 * 9.0) << i;
    EXPECT_NEAR(model.variance(queries[i]), v[i], 1e-12);
  }
  // At a contact the value is known to within its noise.
  EXPECT_LT(model.variance(obs.value_points[0]), 2 * 0.05 * 0.05);
}

TEST(IncrementalGpVariance, NoContactsGivesThePrior) {
  const IncrementalGpVariance model(hyper());
  EXPECT_DOUBLE_EQ(model.variance({1, 2, 3}), 9.0);
  geom::GpHyperparameters bad = hyper();
  bad.length_scale = 0.0;
  EXPECT_THROW(IncrementalGpVariance{bad}, InputError);
}

bool exactly_reachable(const OpenManipulatorX& arm, const Eigen::Vector2d& xy, double z_top,
                       double z_bottom) {
  IkOptions exact;
  exact.closest_pitch = false;
  for (int i = 0; i <= 20; ++i) {
    const double z = z_top + (z_bottom - z_top) * i / 20.0;
    try {
      arm.inverse({xy.x(), xy.y(), z}, M_PI_2, exact);
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
}

TEST(NextBestTouch, NeverChoosesAnUnreachableCandidate) {
  const OpenManipulatorX arm;
  const double z_top = 60.0, z_bottom = -10.0;
  // A footprint from well inside the reach to far beyond it (the OMX reaches ~ 300 mm).
  std::vector<Eigen::Vector2d> candidates;
  for (double x = 100.0; x <= 450.0; x += 10.0) {
    for (double y = -60.0; y <= 60.0; y += 10.0) candidates.emplace_back(x, y);
  }
  ReachOptions reach;
  reach.max_tilt_rad = 0.0;  // the exact straight-down pitch only
  for (const TouchCriterion criterion :
       {TouchCriterion::IntegratedVariance, TouchCriterion::Variance}) {
    NextBestTouch planner(arm, candidates, z_top, z_bottom, hyper(), reach, criterion);
    std::size_t reachable = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      reachable += planner.reachable()[i];
      // The screen (5 heights) agrees with exact inverse kinematics at 21 heights here.
      EXPECT_EQ(planner.reachable()[i], exactly_reachable(arm, candidates[i], z_top, z_bottom))
          << candidates[i].transpose();
    }
    ASSERT_GT(reachable, 20u);
    ASSERT_LT(reachable, candidates.size() - 20);

    // Seed contacts at the near end: the unreachable far end has the largest variance.
    const IncrementalGpVariance* model = &planner.model();
    for (double x : {110.0, 150.0}) {
      for (double y : {-50.0, 0.0, 50.0}) planner.add_contact({x, y, 20.0});
    }
    double far_variance = 0.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!planner.reachable()[i]) {
        far_variance =
            std::max(far_variance, model->variance({candidates[i].x(), candidates[i].y(), 20.0}));
      }
    }
    for (int touch = 0; touch < 40; ++touch) {
      const std::optional<std::size_t> next = planner.next();
      ASSERT_TRUE(next.has_value());
      const Eigen::Vector2d& xy = candidates[*next];
      ASSERT_TRUE(planner.reachable()[*next]);
      ASSERT_TRUE(exactly_reachable(arm, xy, z_top, z_bottom)) << xy.transpose();
      ASSERT_FALSE(planner.used()[*next]);
      if (touch == 0) {
        EXPECT_GT(far_variance, planner.model().variance({xy.x(), xy.y(), 20.0}));
      }
      planner.mark_used(*next);
      planner.add_contact({xy.x(), xy.y(), 20.0});
    }
    // With every reachable candidate used there is nothing left to choose.
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (planner.reachable()[i]) planner.mark_used(i);
    }
    EXPECT_FALSE(planner.next().has_value());
  }
}

TEST(NextBestTouch, ChoosesTheLargestVarianceAndRebuildsWithNewHyperparameters) {
  const OpenManipulatorX arm;
  std::vector<Eigen::Vector2d> candidates = {{150, 0}, {170, 0}, {210, 0}};
  NextBestTouch planner(arm, candidates, 60.0, -10.0, hyper(), {}, TouchCriterion::Variance);
  planner.set_heights({20.0, 20.0, 20.0});
  planner.add_contact({150, 0, 20});
  EXPECT_EQ(planner.next().value(), 2u);  // the farthest from the contact
  geom::GpHyperparameters h = hyper();
  h.length_scale = 5.0;
  planner.set_hyperparameters(h);
  EXPECT_EQ(planner.model().contacts(), 1);
  EXPECT_NEAR(planner.last_stddev()[2], 3.0, 0.1);  // before the rebuild: far, ~prior
  EXPECT_THROW(planner.set_heights({1.0}), InputError);
  EXPECT_THROW(NextBestTouch(arm, {}, 60.0, -10.0, hyper()), InputError);
}

// A 140 x 140 mm plate 20 mm high, in front of the arm.
geom::Mesh plate() {
  geom::Mesh m;
  const Eigen::Vector3d lo(90, -70, 0), hi(230, 70, 20);
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  return m;
}

TEST(ProbingSession, RepeatsSimulateProbingOnTheSameListOfPoints) {
  ProbingSimulationOptions options;
  options.motion.hover_duration_s = 1.0;
  options.motion.hold_s = 0.5;
  options.seed = 5;
  const std::vector<Eigen::Vector2d> points = {{150, 0}, {190, 30}, {120, -40}};
  GridPlan plan;
  plan.rows = 1;
  plan.cols = static_cast<int>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    plan.points.push_back({0, static_cast<int>(i), points[i]});
  }
  const geom::Mesh mesh = plate();
  const ProbingSimulation batch = simulate_probing(mesh, plan, options);
  ProbingSession session(mesh, 0.0, options);
  for (const Eigen::Vector2d& p : points) EXPECT_TRUE(session.probe(p).contact);
  EXPECT_THROW(session.probe({600, 0}), InputError);  // out of reach: nothing recorded
  const ProbingSimulation& s = session.simulation();
  ASSERT_EQ(s.recording.frames.size(), batch.recording.frames.size());
  ASSERT_EQ(s.plan.points.size(), points.size());
  for (std::size_t i = 0; i < s.recording.frames.size(); ++i) {
    ASSERT_EQ(s.recording.frames[i].baro, batch.recording.frames[i].baro) << i;
    ASSERT_EQ(s.recording.frames[i].acc, batch.recording.frames[i].acc) << i;
    ASSERT_EQ(s.recording.frames[i].joints, batch.recording.frames[i].joints) << i;
  }
  EXPECT_NEAR(s.approaches[1].face_centre.z(), 20.0, 2.0);  // indented by ~1 mm
}

// A servo move presses wherever the path takes the module: the barometer reads nothing
// above the plate and more the deeper the commanded pose, with one frame per 1 / rate.
TEST(ProbingSession, FollowsAServoPathWithoutStoppingOnContact) {
  ProbingSimulationOptions options;
  options.motion.hover_duration_s = 0.2;
  options.seed = 3;
  ProbingSession session(plate(), 0.0, options);
  session.probe({150, 0});
  const OpenManipulatorX arm;
  auto at = [&](double z) { return arm.inverse({150, 0, z}, options.motion.pitch_rad).joints; };
  const auto& frames = session.simulation().recording.frames;
  const std::size_t before = frames.size();
  session.follow({at(25.0)}, {0.5});
  const double air = frames.back().baro;
  EXPECT_EQ(frames.size() - before, 50u);  // 0.5 s at 100 Hz
  session.follow({at(19.5), at(19.0)}, {0.5, 0.6});
  const double light = frames.back().baro;
  session.follow({at(18.5)}, {0.1});
  const double firm = frames.back().baro;
  EXPECT_LT(std::abs(air), 10.0);
  EXPECT_GT(light, 30.0);
  EXPECT_GT(firm, light + 20.0);
  EXPECT_NEAR(frames.back().joints[1], at(18.5)[1], 0.01);  // where commanded (encoder ticks)
  for (std::size_t i = before + 1; i < frames.size(); ++i) ASSERT_GT(frames[i].t, frames[i - 1].t);
  const std::size_t n = frames.size();
  EXPECT_THROW(session.follow({}, {}), InputError);
  EXPECT_THROW(session.follow({at(20.0)}, {0.0}), InputError);
  EXPECT_THROW(session.follow({at(20.0), at(21.0)}, {0.2, 0.1}), InputError);
  EXPECT_THROW(session.follow({Eigen::Vector4d::Constant(NAN)}, {0.1}), InputError);
  EXPECT_EQ(frames.size(), n);  // nothing recorded
}

}  // namespace
}  // namespace tactile::sense
