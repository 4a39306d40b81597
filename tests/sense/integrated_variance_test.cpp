// The expected reduction of integrated variance (integrated_variance.hpp) against
// geom::GpRegression refitted from scratch with the candidate's value observation added,
// and NextBestTouch's integrated criterion choosing the interior where the variance
// criterion chooses the edge.
#include "tactile/sense/integrated_variance.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tactile/geom/error.hpp"
#include "tactile/sense/active_probing.hpp"
#include "test_support.hpp"

namespace tactile::sense {
namespace {

geom::GpHyperparameters hyper() { return testing::active_probing_gp(); }

void observe_contact(geom::GpObservations& obs, const Eigen::Vector3d& p) {
  obs.value_points.push_back(p);
  obs.values.push_back(0.0);
  obs.gradient_points.push_back(p);
  obs.gradients.push_back(Eigen::Vector3d::UnitZ());
}

TEST(IntegratedVarianceReduction, EqualsTheVarianceDropOfARefittedGp) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 30; ++i) points.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  IntegratedVarianceReduction model(hyper(), points, 10);  // every 3rd point integrates
  ASSERT_EQ(model.integration_points().size(), 10u);
  EXPECT_EQ(model.integration_points()[1], 3u);
  geom::GpObservations obs;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.1 * u(rng));
    model.add(p);
    observe_contact(obs, p);
  }
  const geom::GpRegression before(obs, hyper());
  std::vector<Eigen::Vector3d> at_integration;
  for (std::size_t i : model.integration_points()) at_integration.push_back(points[i]);
  const std::vector<double> var_before = before.variances(at_integration);
  double mean_before = 0.0;
  for (double v : var_before) mean_before += v / 10.0;
  EXPECT_NEAR(model.integrated_variance(), mean_before, 1e-9);
  for (std::size_t j : {0u, 4u, 17u, 29u}) {
    EXPECT_NEAR(model.variance(j), before.variance(points[j]), 1e-9) << j;
    // The mean variance drop at the integration points once the candidate is observed.
    const auto drop_after = [&](const geom::GpObservations& with_candidate) {
      const std::vector<double> var_after =
          geom::GpRegression(with_candidate, hyper()).variances(at_integration);
      double drop = 0.0;
      for (std::size_t i = 0; i < var_before.size(); ++i)
        drop += (var_before[i] - var_after[i]) / 10.0;
      return drop;
    };
    geom::GpObservations value_only = obs;
    value_only.value_points.push_back(points[j]);
    value_only.values.push_back(0.0);
    EXPECT_NEAR(model.value_reduction(j), drop_after(value_only), 1e-8 * 9.0) << j;
    geom::GpObservations touch = obs;  // value and gradient, as a contact gives
    observe_contact(touch, points[j]);
    EXPECT_NEAR(model.reduction(j), drop_after(touch), 1e-8 * 9.0) << j;
    // The normal adds information: a touch lowers the variance more than its value alone.
    EXPECT_GT(model.reduction(j), model.value_reduction(j) + 1e-6) << j;
    EXPECT_GT(model.value_reduction(j), 0.0);
  }
}

TEST(IntegratedVarianceReduction, BeforeAnyContactIsTheKernelsClosedForm) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {10, 0, 0}, {30, 0, 0}};
  const IntegratedVarianceReduction model(hyper(), points);
  geom::Matern52 k;
  k.length_scale = 25.0;
  k.signal_std = 3.0;
  const double expected =
      (k.value(10) * k.value(10) + k.value(0) * k.value(0) + k.value(20) * k.value(20)) /
      (k.value(0) + 0.05 * 0.05) / 3.0;
  EXPECT_NEAR(model.value_reduction(1), expected, 1e-12);
  // A touch adds the gradient, independent of the value a priori at the same point:
  // cov(grad f(p), f(x)) = -g(r) (p - x), of squared norm g(r)^2 r^2.
  const auto gradient_term = [&](double r) { return k.g(r) * k.g(r) * r * r; };
  const double gradient_expected =
      (gradient_term(10) + gradient_term(0) + gradient_term(20)) / (k.g(0) + 0.02 * 0.02) / 3.0;
  EXPECT_NEAR(model.reduction(1), expected + gradient_expected, 1e-12);
  EXPECT_DOUBLE_EQ(model.variance(2), 9.0);
  EXPECT_THROW(IntegratedVarianceReduction(hyper(), {}), InputError);
  EXPECT_THROW(IntegratedVarianceReduction(hyper(), {{0, 0, NAN}}), InputError);
  EXPECT_THROW(IntegratedVarianceReduction(hyper(), points, 0), InputError);
}

TEST(NextBestTouch, TheIntegratedCriterionTouchesInsideWhereTheVarianceGoesToTheEdge) {
  const OpenManipulatorX arm;
  std::vector<Eigen::Vector2d> candidates;
  for (double x = 150.0; x <= 250.0; x += 5.0) candidates.emplace_back(x, 0.0);
  const std::vector<double> heights(candidates.size(), 20.0);
  NextBestTouch by_variance(arm, candidates, 60.0, -10.0, hyper(), {}, TouchCriterion::Variance);
  NextBestTouch integrated(arm, candidates, 60.0, -10.0, hyper());
  EXPECT_EQ(integrated.criterion(), TouchCriterion::IntegratedVariance);
  for (NextBestTouch* planner : {&by_variance, &integrated}) {
    planner->set_heights(heights);
    planner->add_contact({150, 0, 20});
    planner->mark_used(0);
  }
  EXPECT_EQ(by_variance.next().value(), candidates.size() - 1);  // x = 250, the far edge
  const std::size_t inside = integrated.next().value();
  EXPECT_GT(candidates[inside].x(), 175.0);
  EXPECT_LT(candidates[inside].x(), 245.0);
  // The reported std is the posterior's, whichever criterion ranks.
  EXPECT_NEAR(integrated.last_stddev()[inside],
              std::sqrt(integrated.model().variance({candidates[inside].x(), 0, 20})), 1e-9);
  // A contact after the choice and new hyperparameters keep the model in step.
  integrated.mark_used(inside);
  integrated.add_contact({candidates[inside].x(), 0, 20});
  geom::GpHyperparameters h = hyper();
  h.length_scale = 10.0;
  integrated.set_hyperparameters(h);
  const std::size_t third = integrated.next().value();
  EXPECT_NEAR(integrated.last_stddev()[third],
              std::sqrt(integrated.model().variance({candidates[third].x(), 0, 20})), 1e-9);
}

}  // namespace
}  // namespace tactile::sense
