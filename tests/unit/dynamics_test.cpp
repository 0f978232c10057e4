#include <gtest/gtest.h>

#include <cmath>

#include "usv/dynamics/current_field.hpp"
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

// Ocean current (issue 13).
TEST(CurrentField, NoCurrentStepsExactlyAsStillWater) {
  VesselState s;
  s.heading_rad = 0.3;
  VesselCommand c;
  c.surge_mps = 8.0;
  c.yaw_rate_radps = 0.2;
  VesselState a = s, b = s;
  for (int i = 0; i < 100; ++i) {
    a = dynamics::step(a, c, VesselLimits{}, 0.01);
    b = dynamics::stepInCurrent(b, c, VesselLimits{}, 0.01, dynamics::CurrentField{});
  }
  EXPECT_EQ(a.position_m.x, b.position_m.x);
  EXPECT_EQ(a.position_m.y, b.position_m.y);
  EXPECT_EQ(a.heading_rad, b.heading_rad);
}

TEST(CurrentField, AHullWithZeroThrustDriftsWithTheCurrent) {
  const dynamics::CurrentField current(dynamics::currentFromSet(1.0, 45.0), {});  // to the north-east
  VesselState s;
  s.heading_rad = 1.0;
  for (int i = 0; i < 1000; ++i) s = dynamics::stepInCurrent(s, VesselCommand{}, VesselLimits{}, 0.01, current);
  EXPECT_NEAR(s.position_m.x, 10.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.position_m.y, 10.0 / std::sqrt(2.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.heading_rad, 1.0);  // drift does not turn the hull
}

TEST(CurrentField, SetIsClockwiseFromNorth) {
  const geom::Vec2 north = dynamics::currentFromSet(2.0, 0.0);
  const geom::Vec2 east = dynamics::currentFromSet(2.0, 90.0);
  const geom::Vec2 south_west = dynamics::currentFromSet(1.0, 225.0);
  EXPECT_NEAR(north.x, 0.0, 1e-12);
  EXPECT_NEAR(north.y, 2.0, 1e-12);
  EXPECT_NEAR(east.x, 2.0, 1e-12);
  EXPECT_NEAR(east.y, 0.0, 1e-12);
  EXPECT_NEAR(south_west.x, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(south_west.y, -std::sqrt(0.5), 1e-12);
}

TEST(CurrentField, LambOseenVortexValues) {
  dynamics::Vortex w;
  w.centre_m = {100, 50};
  w.core_radius_m = 40.0;
  w.circulation_m2ps = 800.0;  // counter-clockwise
  const dynamics::CurrentField field({0.5, 0.0}, {w});
  // At the centre only the uniform part.
  EXPECT_NEAR(field.at(w.centre_m).x, 0.5, 1e-12);
  EXPECT_NEAR(field.at(w.centre_m).y, 0.0, 1e-12);
  // East of the centre a counter-clockwise vortex flows north, at its peak speed at 1.12091 rc.
  const geom::Vec2 at_peak = field.at(w.centre_m + geom::Vec2{1.120906 * w.core_radius_m, 0.0}) - geom::Vec2{0.5, 0.0};
  EXPECT_NEAR(at_peak.x, 0.0, 1e-12);
  EXPECT_NEAR(at_peak.y, w.peakSpeed_mps(), 1e-6);
  EXPECT_NEAR(w.peakSpeed_mps(), 0.638173 * 800.0 / (2.0 * geom::kPi * 40.0), 1e-9);
  // Far out it is the point vortex Gamma / (2 pi r); west of the centre it flows south.
  const double r = 2000.0;
  const geom::Vec2 far = field.at(w.centre_m - geom::Vec2{r, 0.0}) - geom::Vec2{0.5, 0.0};
  EXPECT_NEAR(far.y, -800.0 / (2.0 * geom::kPi * r), 1e-9);
  // Inside the core the speed grows with r (solid-body like); it is below the peak at rc / 2.
  const double inner = geom::norm(field.at(w.centre_m + geom::Vec2{0.0, 20.0}) - geom::Vec2{0.5, 0.0});
  EXPECT_GT(inner, 0.0);
  EXPECT_LT(inner, w.peakSpeed_mps());
}

TEST(CurrentField, GroundSpeedHoldingACourseAcrossTheCurrent) {
  const dynamics::CurrentField north(dynamics::currentFromSet(3.0, 0.0), {});
  // Across: the hull spends part of its 15 m/s cancelling the 3 m/s drift.
  EXPECT_NEAR(dynamics::groundSpeedAlong(north, {0, 0}, {100, 0}, 15.0), std::sqrt(15.0 * 15.0 - 9.0), 1e-9);
  EXPECT_NEAR(dynamics::groundSpeedAlong(north, {0, 0}, {0, 100}, 15.0), 18.0, 1e-9);   // with it
  EXPECT_NEAR(dynamics::groundSpeedAlong(north, {0, 0}, {0, -100}, 15.0), 12.0, 1e-9);  // against it
  EXPECT_NEAR(dynamics::groundSpeedAlong(north, {0, 0}, {100, 0}, 2.0), 0.0, 1e-12);    // too strong across
  EXPECT_DOUBLE_EQ(dynamics::groundSpeedAlong(dynamics::CurrentField{}, {0, 0}, {100, 0}, 15.0), 15.0);
}
