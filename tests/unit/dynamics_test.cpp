#include <gtest/gtest.h>

#include <cmath>

#include "usv/dynamics/vessel_model.hpp"

using namespace usv;
using dynamics::VesselCommand;
using dynamics::VesselLimits;
using dynamics::VesselState;

TEST(VesselModel, ConstantTurnTracesTheCircleOfRadiusUOverR) {
  VesselState s;
  s.surge_mps = 10.0;
  s.yaw_rate_radps = 0.5;
  // Exact integration: after a quarter turn the vessel is at (R, R) for R = u / r = 20 m.
  const double quarter_turn_s = (geom::kPi / 2) / 0.5;
  const VesselState end = dynamics::integratePose(s, quarter_turn_s);
  EXPECT_NEAR(end.position_m.x, 20.0, 1e-9);
  EXPECT_NEAR(end.position_m.y, 20.0, 1e-9);
  EXPECT_NEAR(end.heading_rad, geom::kPi / 2, 1e-12);
}

TEST(VesselModel, CommandsAreClampedToTheLimits) {
  VesselLimits limits;
  VesselState s;
  VesselCommand c;
  c.surge_mps = 100.0;
  c.yaw_rate_radps = 5.0;
  for (int i = 0; i < 400; ++i) s = dynamics::step(s, c, limits, 0.05);
  EXPECT_NEAR(s.surge_mps, limits.max_surge_mps, 1e-6);
  EXPECT_NEAR(s.yaw_rate_radps, limits.max_yaw_rate_radps, 1e-6);
}

TEST(VesselModel, FirstOrderSurgeResponse) {
  VesselLimits limits;
  limits.surge_time_constant_s = 2.0;
  VesselState s;
  VesselCommand c;
  c.surge_mps = 10.0;
  for (int i = 0; i < 40; ++i) s = dynamics::step(s, c, limits, 0.05);  // t = tau
  EXPECT_NEAR(s.surge_mps, 10.0 * (1.0 - std::exp(-1.0)), 1e-9);
}

TEST(VesselModel, HeadingModeConvergesWithoutOvershootingTheWrap) {
  VesselLimits limits;
  VesselState s;
  s.heading_rad = 3.0;
  VesselCommand c;
  c.mode = VesselCommand::Mode::kHeading;
  c.surge_mps = 5.0;
  c.heading_rad = -3.0;  // 0.28 rad away through the wrap, not 6 rad the other way
  for (int i = 0; i < 200; ++i) s = dynamics::step(s, c, limits, 0.05);
  EXPECT_NEAR(geom::angleDifference(s.heading_rad, -3.0), 0.0, 1e-3);
}

TEST(VesselModel, ValidationNamesTheProblem) {
  VesselLimits limits;
  VesselCommand c;
  c.surge_mps = std::nan("");
  EXPECT_EQ(dynamics::checkCommand(c, limits), dynamics::CommandCheck::kNotFinite);
  c.surge_mps = -1.0;
  EXPECT_EQ(dynamics::checkCommand(c, limits), dynamics::CommandCheck::kSurgeOutOfRange);
  c.surge_mps = 5.0;
  c.yaw_rate_radps = 1.5;
  EXPECT_EQ(dynamics::checkCommand(c, limits), dynamics::CommandCheck::kYawRateOutOfRange);
  c.yaw_rate_radps = 0.5;
  EXPECT_EQ(dynamics::checkCommand(c, limits), dynamics::CommandCheck::kAccepted);
}
