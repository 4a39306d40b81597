// The hand-made pressure controllers of pressure_baselines.hpp: their control laws.
#include "tactile/rl/pressure_baselines.hpp"

#include <gtest/gtest.h>

#include "tactile/geom/error.hpp"
#include "tactile/rl/pressure_control_env.hpp"

namespace tactile::rl {
namespace {

Obs observation(double baro, double command) {
  Obs obs = Obs::Zero(kPressureObservationSize);
  obs(kBaro) = baro;
  obs(kCommand) = command;
  return obs;
}

TEST(PressureBaselines, ProportionalBacksOffWhenPressingHard) {
  ProportionalPressureController p;
  p.bias = -0.5;
  p.gain = 0.5;
  EXPECT_DOUBLE_EQ(p(observation(200.0, 0.0))(0), -0.5);
  EXPECT_DOUBLE_EQ(p(observation(300.0, 0.0))(0), 0.0);    // 100 counts over: retreat
  EXPECT_DOUBLE_EQ(p(observation(-900.0, 0.0))(0), -1.0);  // clamped to the action space
}

TEST(PressureBaselines, IntegralAddsTheErrorToTheLastCommand) {
  IntegralPressureController c;
  c.gain = 0.2;
  EXPECT_DOUBLE_EQ(c(observation(200.0, -0.4))(0), -0.4);  // in the band's middle: hold
  EXPECT_DOUBLE_EQ(c(observation(250.0, -0.4))(0), -0.3);
  EXPECT_DOUBLE_EQ(c(observation(100.0, -0.4))(0), -0.6);  // too light: press further
  EXPECT_DOUBLE_EQ(c(observation(2000.0, 0.9))(0), 1.0);
  EXPECT_THROW(c(Obs::Zero(kPressureObservationSize - 1)), InputError);
}

}  // namespace
}  // namespace tactile::rl
