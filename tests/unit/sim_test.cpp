#include <gtest/gtest.h>

#include <cmath>

#include "usv/sim/world_simulator.hpp"

using namespace usv;

namespace {
scenario::Scenario makeScenario(const std::string& extra_target = "  route: [[200, 0]]\n",
                                const std::string& vessels = "  - {id: 1, start: [-100, -100]}\n  - {id: 2, start: [-100, 100]}\n") {
  return scenario::parseScenario(R"(
name: sim
map:
  bounds: {min: [-300, -300], max: [300, 300]}
  safety_margin_m: 1.0
  obstacles:
    - {name: rock, circle: {centre: [0, -100], radius_m: 10}}
vessels:
)" + vessels + R"(
target:
  start: [0, 0]
  heading_deg: 0
)" + extra_target + "simulation: {step_s: 0.05, time_limit_s: 60}\n",
                                 "sim.yaml");
}

dynamics::VesselCommand ahead(double surge, double yaw_rate = 0.0) {
  dynamics::VesselCommand c;
  c.surge_mps = surge;
  c.yaw_rate_radps = yaw_rate;
  return c;
}
}  // namespace

TEST(WorldSimulator, RouteTargetReachesItsWaypoint) {
  const auto s = makeScenario("  route: [[100, 50]]\n");
  sim::WorldSimulator world(s);
  double closest = 1e9;
  for (int i = 0; i < 400; ++i) {
    world.step();
    closest = std::min(closest, geom::distance(world.target().position_m, {100, 50}));
  }
  EXPECT_LT(closest, s.target.waypoint_radius_m + 1.0);
}

TEST(WorldSimulator, VesselHittingAnIslandIsStoppedAndCounted) {
  const auto s = makeScenario();
  sim::WorldSimulator world(s);
  ASSERT_EQ(world.applyCommand(1, ahead(10.0)), sim::CommandResult::kAccepted);  // heading east into the rock
  for (int i = 0; i < 400 && world.collisions().empty(); ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 1u);
  EXPECT_EQ(world.collisions()[0].kind, sim::CollisionEvent::Kind::kVesselObstacle);
  EXPECT_EQ(world.collisions()[0].other, "rock");
  EXPECT_EQ(world.findVessel(1)->status, sim::VesselStatus::kCollided);
  EXPECT_DOUBLE_EQ(world.findVessel(1)->min_obstacle_distance_m, 0.0);
  // It hit at about x = -10 - 3 (hull half-length): 87 m sailed.
  EXPECT_NEAR(world.findVessel(1)->path_length_m, 87.0, 1.5);
}

TEST(WorldSimulator, VesselVesselCollisionMarksBoth) {
  const auto s = makeScenario("  route: [[200, 0]]\n", "  - {id: 1, start: [-200, 200]}\n  - {id: 2, start: [-150, 200], heading_deg: 180}\n");
  sim::WorldSimulator world(s);
  world.applyCommand(1, ahead(5.0));
  world.applyCommand(2, ahead(5.0));
  for (int i = 0; i < 200; ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 2u);
  EXPECT_EQ(world.collisions()[0].kind, sim::CollisionEvent::Kind::kVesselVessel);
  EXPECT_EQ(world.findVessel(2)->status, sim::VesselStatus::kCollided);
}

TEST(WorldSimulator, InvalidCommandsAreRejectedAndCounted) {
  const auto s = makeScenario();
  sim::WorldSimulator world(s);
  std::string why;
  EXPECT_EQ(world.applyCommand(9, ahead(1.0), &why), sim::CommandResult::kUnknownVessel);
  EXPECT_NE(why.find("unknown vessel id 9"), std::string::npos);
  EXPECT_EQ(world.applyCommand(1, ahead(std::nan("")), &why), sim::CommandResult::kInvalid);
  EXPECT_EQ(world.applyCommand(1, ahead(99.0), &why), sim::CommandResult::kInvalid);
  EXPECT_EQ(world.applyCommand(1, ahead(5.0, 3.0), &why), sim::CommandResult::kInvalid);
  EXPECT_EQ(world.rejectedCommands(), 4u);
  EXPECT_EQ(world.findVessel(1)->status, sim::VesselStatus::kWaiting);
}

TEST(WorldSimulator, EscapingTargetReachesTheBoundary) {
  const auto s = makeScenario("  behaviour: escape\n");
  sim::WorldSimulator world(s);
  for (int i = 0; i < 2000 && world.outcome() == sim::Outcome::kRunning; ++i) world.step();
  EXPECT_EQ(world.outcome(), sim::Outcome::kEscaped);
  EXPECT_TRUE(world.collisions().empty());
}

TEST(WorldSimulator, EscapingTargetTurnsAwayFromAUsvAhead) {
  // Nearest boundary is east; a USV sits on that way.
  const auto s = makeScenario("  behaviour: escape\n  detection_range_m: 100\n",
                              "  - {id: 1, start: [60, 0]}\n  - {id: 2, start: [-250, -250]}\n");
  sim::WorldSimulator world(s);
  for (int i = 0; i < 40; ++i) world.step();
  EXPECT_TRUE(world.targetEvading());
  EXPECT_GT(std::abs(world.target().heading_rad), 0.5);  // no longer heading straight at it
}

TEST(WorldSimulator, TimeoutAndAllLostAreOutcomes) {
  const auto s = makeScenario("  route: [[100, 0], [-100, 0]]\n  loop_route: true\n");
  sim::WorldSimulator world(s);
  for (int i = 0; i < 5000 && world.outcome() == sim::Outcome::kRunning; ++i) world.step();
  EXPECT_EQ(world.outcome(), sim::Outcome::kTimeout);
  EXPECT_NEAR(world.simTime_s(), 60.0, 1e-9);

  sim::WorldSimulator lost_world(s);
  lost_world.markLost(1);
  lost_world.markLost(2);
  lost_world.step();
  EXPECT_EQ(lost_world.outcome(), sim::Outcome::kFailed);
}

TEST(WorldSimulator, SameCommandsGiveTheSameRun) {
  const auto s = makeScenario("  behaviour: escape\n");
  sim::WorldSimulator a(s), b(s);
  for (int i = 0; i < 300; ++i) {
    const auto c = ahead(8.0, 0.3 * std::sin(i * 0.05));
    a.applyCommand(1, c);
    b.applyCommand(1, c);
    a.step();
    b.step();
  }
  EXPECT_EQ(a.findVessel(1)->state.position_m, b.findVessel(1)->state.position_m);
  EXPECT_EQ(a.target().position_m, b.target().position_m);
}
