#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "usv/collision/collision_world.hpp"
#include "usv/sim/world_simulator.hpp"

using namespace usv;

namespace {
scenario::Scenario makeScenario(
    const std::string& extra_target = "  route: [[200, 0]]\n",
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
  const auto s = makeScenario("  route: [[200, 0]]\n",
                              "  - {id: 1, start: [-200, 200]}\n  - {id: 2, start: [-150, 200], heading_deg: 180}\n");
  sim::WorldSimulator world(s);
  world.applyCommand(1, ahead(5.0));
  world.applyCommand(2, ahead(5.0));
  for (int i = 0; i < 200; ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 2u);
  EXPECT_EQ(world.collisions()[0].kind, sim::CollisionEvent::Kind::kVesselVessel);
  EXPECT_EQ(world.findVessel(2)->status, sim::VesselStatus::kCollided);
  // One contact, one event for each vessel: both count against the strategy.
  const sim::CollisionCounts counts = sim::countByKind(world.collisions());
  EXPECT_EQ(counts.vessel_vessel, 2u);
  EXPECT_EQ(counts.strategy(), 2u);
  EXPECT_EQ(counts.total(), 2u);
}

TEST(WorldSimulator, LeastVesselDistancesEqualEveryPairMeasuredEveryTick) {
  // Nine USVs weaving about one another: the world skips the pairs too far apart to
  // matter, and must still end with the minima of every pair measured at every tick.
  std::string vessels;
  for (int i = 0; i < 9; ++i) {
    vessels += "  - {id: " + std::to_string(i + 1) + ", start: [" + std::to_string(-160 + 40 * (i % 3)) + ", " +
               std::to_string(100 + 40 * (i / 3)) + "], heading_deg: " + std::to_string(40 * i) + "}\n";
  }
  const auto s = makeScenario("  route: [[200, 0]]\n", vessels);
  sim::WorldSimulator world(s);
  const collision::Footprint hull{s.vessel_limits.length_m, s.vessel_limits.beam_m};
  std::vector<double> least(9, std::numeric_limits<double>::infinity());
  double least_of_all = std::numeric_limits<double>::infinity();
  const auto measure = [&] {
    const auto& v = world.vessels();
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        const double d = collision::CollisionWorld::hullDistance({v[i].state.position_m, v[i].state.heading_rad}, hull,
                                                                 {v[j].state.position_m, v[j].state.heading_rad}, hull);
        least[i] = std::min(least[i], d);
        least[j] = std::min(least[j], d);
        least_of_all = std::min(least_of_all, d);
      }
    }
  };
  measure();
  for (int tick = 0; tick < 600; ++tick) {
    for (std::uint16_t id = 1; id <= 9; ++id) {
      // Each turns one way, then the other, at its own rate: paths cross near and far.
      const double yaw_rate = 0.15 * std::sin(0.01 * tick * id + id);
      world.applyCommand(id, ahead(3.0 + 0.5 * id, yaw_rate));
    }
    world.step();
    measure();
  }
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(world.vessels()[i].min_vessel_distance_m, least[i]) << "vessel " << world.vessels()[i].id;
  }
  EXPECT_DOUBLE_EQ(world.leastVesselSeparation().distance_m, least_of_all);
  EXPECT_LT(least_of_all, 40.0);  // the run does bring vessels near one another

  // Two USVs abreast 12 m apart, a third passing them 40 m off: its least distance comes
  // from pairs whose other vessel already has a smaller one.
  const auto s2 = makeScenario("  route: [[200, 0]]\n",
                               "  - {id: 1, start: [-150, 200], heading_deg: 0}\n"
                               "  - {id: 2, start: [-150, 212], heading_deg: 0}\n"
                               "  - {id: 3, start: [50, 252], heading_deg: 180}\n");
  sim::WorldSimulator abreast(s2);
  for (int tick = 0; tick < 400; ++tick) {  // they pass at about tick 250
    for (std::uint16_t id = 1; id <= 3; ++id) abreast.applyCommand(id, ahead(8.0));
    abreast.step();
  }
  const double passing = abreast.findVessel(3)->min_vessel_distance_m;
  EXPECT_NEAR(passing, 40.0 - s.vessel_limits.beam_m, 0.5);
}

TEST(WorldSimulator, TargetRunningOntoAnIslandIsNotTheStrategysCollision) {
  // The reef lies 47 m ahead of the target's bow: turning at most 0.05 rad/s, it cannot
  // turn away in time.
  const auto s = scenario::parseScenario(R"(
name: aground
map:
  bounds: {min: [-300, -300], max: [300, 300]}
  safety_margin_m: 1.0
  obstacles:
    - {name: reef, circle: {centre: [60, 0], radius_m: 10}}
vessels:
  - {id: 1, start: [-100, -100]}
  - {id: 2, start: [-100, 100]}
target:
  start: [0, 0]
  heading_deg: 0
  route: [[200, 0]]
  limits: {max_yaw_rate_radps: 0.05}
simulation: {step_s: 0.05, time_limit_s: 60}
)",
                                         "aground.yaml");
  sim::WorldSimulator world(s);
  for (int i = 0; i < 200 && world.collisions().empty(); ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 1u);
  const sim::CollisionEvent& e = world.collisions()[0];
  EXPECT_EQ(e.kind, sim::CollisionEvent::Kind::kTargetObstacle);
  EXPECT_STREQ(sim::toString(e.kind), "target-obstacle");
  EXPECT_EQ(e.vessel_id, 0u);
  EXPECT_EQ(e.other, "reef");
  EXPECT_FALSE(sim::countsAgainstStrategy(e.kind));
  const sim::CollisionCounts counts = sim::countByKind(world.collisions());
  EXPECT_EQ(counts.target_obstacle, 1u);
  EXPECT_EQ(counts.strategy(), 0u);
  EXPECT_EQ(counts.total(), 1u);
  EXPECT_EQ(world.countWithStatus(sim::VesselStatus::kCollided), 0u);
  // Aground, it is not counted again on the next ticks.
  for (int i = 0; i < 20; ++i) world.step();
  EXPECT_EQ(world.collisions().size(), 1u);
}

TEST(WorldSimulator, VesselRammingTheTargetCountsAgainstTheStrategy) {
  const auto s = makeScenario("  speed_mps: 1\n  route: [[200, 0]]\n",
                              "  - {id: 1, start: [-60, 0]}\n  - {id: 2, start: [-100, 100]}\n");
  sim::WorldSimulator world(s);
  ASSERT_EQ(world.applyCommand(1, ahead(10.0)), sim::CommandResult::kAccepted);
  for (int i = 0; i < 400 && world.collisions().empty(); ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 1u);
  EXPECT_EQ(world.collisions()[0].kind, sim::CollisionEvent::Kind::kVesselTarget);
  EXPECT_EQ(world.collisions()[0].vessel_id, 1u);
  EXPECT_TRUE(sim::countsAgainstStrategy(world.collisions()[0].kind));
  const sim::CollisionCounts counts = sim::countByKind(world.collisions());
  EXPECT_EQ(counts.vessel_target, 1u);
  EXPECT_EQ(counts.strategy(), 1u);
}

TEST(WorldSimulator, VesselLostTwiceIsListedOnceWithItsFirstReason) {
  const auto s = makeScenario();
  sim::WorldSimulator world(s);
  world.applyCommand(1, ahead(2.0));
  world.applyCommand(2, ahead(2.0));
  for (int i = 0; i < 10; ++i) world.step();
  EXPECT_TRUE(world.markLost(1, "silent"));
  EXPECT_FALSE(world.markLost(1, "process gone"));  // already lost: no second record
  world.step();
  world.readmit(1);
  EXPECT_EQ(world.findVessel(1)->status, sim::VesselStatus::kActive);
  ASSERT_EQ(world.lostVessels().size(), 1u);
  EXPECT_EQ(world.lostVessels()[0].final_status, sim::VesselStatus::kActive);
  world.step();
  EXPECT_TRUE(world.markLost(1, "process gone"));
  const auto lost = world.lostVessels();
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].id, 1u);
  EXPECT_EQ(lost[0].reason, "silent");
  EXPECT_NEAR(lost[0].first_lost_s, 0.5, 1e-9);
  EXPECT_EQ(lost[0].times_lost, 2);
  EXPECT_EQ(lost[0].final_status, sim::VesselStatus::kLost);
  EXPECT_FALSE(world.markLost(9, "silent"));  // unknown id
}

TEST(WorldSimulator, CollidedVesselIsNeverListedLost) {
  // Collided, then its agent goes: it stays collided, not lost.
  const auto s = makeScenario();
  sim::WorldSimulator world(s);
  world.applyCommand(1, ahead(10.0));
  for (int i = 0; i < 400 && world.collisions().empty(); ++i) world.step();
  ASSERT_EQ(world.findVessel(1)->status, sim::VesselStatus::kCollided);
  EXPECT_FALSE(world.markLost(1, "process gone"));
  EXPECT_EQ(world.findVessel(1)->status, sim::VesselStatus::kCollided);
  EXPECT_TRUE(world.lostVessels().empty());

  // Lost, then rammed while it lies stopped: its collision is its record, and the event
  // says it was lost then.
  const auto s2 = makeScenario("  route: [[200, 0]]\n",
                               "  - {id: 1, start: [-200, 200]}\n  - {id: 2, start: [-150, 200], heading_deg: 180}\n");
  sim::WorldSimulator rammed(s2);
  ASSERT_TRUE(rammed.markLost(2, "never joined"));
  rammed.applyCommand(1, ahead(5.0));
  for (int i = 0; i < 400 && rammed.collisions().empty(); ++i) rammed.step();
  ASSERT_EQ(rammed.collisions().size(), 2u);
  for (const sim::CollisionEvent& e : rammed.collisions()) {
    EXPECT_EQ(e.kind, sim::CollisionEvent::Kind::kVesselVessel);
    EXPECT_EQ(e.while_lost, e.vessel_id == 2) << "vessel " << e.vessel_id;
  }
  EXPECT_EQ(rammed.findVessel(2)->status, sim::VesselStatus::kCollided);
  EXPECT_TRUE(rammed.lostVessels().empty());
  EXPECT_EQ(rammed.countWithStatus(sim::VesselStatus::kLost), 0u);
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

TEST(WorldSimulator, FleeWeightSetsHowHardTheEscapingTargetTurnsAway) {
  // The USV of the test above, on the way to the nearest boundary (east), 60 m ahead.
  const std::string usvs = "  - {id: 1, start: [60, 0]}\n  - {id: 2, start: [-250, -250]}\n";
  const auto heading = [&](const std::string& flee) {
    const auto s = makeScenario("  behaviour: escape\n  detection_range_m: 100\n" + flee, usvs);
    sim::TargetController controller(s.target, s.map, s.vessel_limits.max_surge_mps);
    dynamics::VesselState target;
    target.surge_mps = s.target.speed_mps;
    bool evading = false;
    const double h = controller.decide(target, {{60, 0}}, &evading).heading_rad;
    EXPECT_TRUE(evading);
    return h;
  };
  EXPECT_GT(std::abs(heading("")), 0.5);                     // the default (3) turns it away
  EXPECT_LT(std::abs(heading("  flee_weight: 0\n")), 1e-9);  // weight 0: straight for the boundary
  EXPECT_GT(std::abs(heading("  flee_weight: 30\n")), std::abs(heading("")) - 1e-9);
}

TEST(WorldSimulator, TimeoutAndAllLostAreOutcomes) {
  const auto s = makeScenario("  route: [[100, 0], [-100, 0]]\n  loop_route: true\n");
  sim::WorldSimulator world(s);
  for (int i = 0; i < 5000 && world.outcome() == sim::Outcome::kRunning; ++i) world.step();
  EXPECT_EQ(world.outcome(), sim::Outcome::kTimeout);
  EXPECT_NEAR(world.simTime_s(), 60.0, 1e-9);

  sim::WorldSimulator lost_world(s);
  lost_world.markLost(1, "silent");
  lost_world.markLost(2, "silent");
  lost_world.step();
  EXPECT_EQ(lost_world.outcome(), sim::Outcome::kFailed);
}

TEST(WorldSimulator, EveryVesselCollidedIsALostHuntAndOneLostAmongThemAFault) {
  // Vessels 1 and 2 meet head on; vessel 3 (in the mixed run) is lost instead.
  const std::string head_on = "  - {id: 1, start: [-200, 200]}\n  - {id: 2, start: [-150, 200], heading_deg: 180}\n";
  const auto run_until_over = [](sim::WorldSimulator& world) {
    for (int i = 0; i < 400 && world.outcome() == sim::Outcome::kRunning; ++i) {
      world.applyCommand(1, ahead(5.0));
      world.applyCommand(2, ahead(5.0));
      world.step();
    }
  };
  sim::WorldSimulator collided_world(makeScenario("  route: [[200, 0]]\n", head_on));
  run_until_over(collided_world);
  EXPECT_EQ(collided_world.countWithStatus(sim::VesselStatus::kCollided), 2u);
  EXPECT_EQ(collided_world.outcome(), sim::Outcome::kAllCollided);
  EXPECT_STREQ(sim::toString(collided_world.outcome()), "all_collided");

  sim::WorldSimulator mixed_world(makeScenario("  route: [[200, 0]]\n", head_on + "  - {id: 3, start: [100, 100]}\n"));
  ASSERT_TRUE(mixed_world.markLost(3, "silent"));
  run_until_over(mixed_world);
  EXPECT_EQ(mixed_world.countWithStatus(sim::VesselStatus::kCollided), 2u);
  EXPECT_EQ(mixed_world.outcome(), sim::Outcome::kFailed);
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

// The open-water evader (issue 13).
namespace {
scenario::Scenario openWaterScenario(const std::string& vessels, const std::string& extra = "") {
  return scenario::parseScenario(R"(
name: open_water
map:
  bounds: {min: [-300, -300], max: [300, 300]}
  expansion_coefficient: 0.0
  safety_margin_m: 1.0
  obstacles:
    - {name: north_wall, polygon: [[-150, 40], [150, 40], [150, 120], [-150, 120]]}
vessels:
)" + vessels + R"(
target:
  start: [0, 0]
  heading_deg: 0
  behaviour: open_water
  detection_range_m: 250
simulation: {step_s: 0.05, time_limit_s: 120}
)" + extra,
                                 "open_water.yaml");
}
}  // namespace

TEST(OpenWaterEvader, TurnsAwayFromAUsvAheadTowardsTheOpenSide) {
  // Heading east at a USV 70 m ahead; an island wall 40 m to the north.
  const auto s = openWaterScenario("  - {id: 1, start: [70, 0], heading_deg: 180}\n");
  sim::TargetController controller(s.target, s.map, s.vessel_limits.max_surge_mps);
  dynamics::VesselState target;
  target.heading_rad = 0.0;
  target.surge_mps = s.target.speed_mps;
  bool evading = false;
  const dynamics::VesselCommand c = controller.decide(target, {{70, 0}}, &evading);
  EXPECT_TRUE(evading);
  const geom::Vec2 u = geom::unitVector(c.heading_rad);
  EXPECT_LT(geom::dot(u, {1, 0}), 0.0) << "heading " << c.heading_rad << " still closes on the USV";
  // Ahead of a USV in open water west and south-west are as good as west and north-west;
  // the wall makes the south the open side.
  EXPECT_LT(u.y, 0.0) << "heading " << c.heading_rad << " not towards the open water to the south";
  // The same USV behind it: no reason to turn round, it keeps going away from it.
  bool behind_evading = false;
  const dynamics::VesselCommand away = controller.decide(target, {{-70, 0}}, &behind_evading);
  EXPECT_TRUE(behind_evading);
  EXPECT_GT(geom::dot(geom::unitVector(away.heading_rad), {1, 0}), 0.5);
}

TEST(OpenWaterEvader, StaysWithinItsTurnRateAndSpeedAndRepeatsExactly) {
  const std::string fleet =
      "  - {id: 1, start: [120, 0], heading_deg: 180}\n  - {id: 2, start: [-100, -120], heading_deg: 45}\n"
      "  - {id: 3, start: [-200, 150], heading_deg: -45}\n";
  const auto s = openWaterScenario(fleet);
  auto run = [&](std::vector<geom::Vec2>* track) {
    sim::WorldSimulator world(s);
    const double limit = s.target.limits.max_yaw_rate_radps;
    double previous_heading = world.target().heading_rad;
    int evading_ticks = 0;
    for (int i = 0; i < 1200 && world.outcome() == sim::Outcome::kRunning; ++i) {
      // The USVs sweep in turns, so that the threat keeps moving.
      for (std::uint16_t id = 1; id <= 3; ++id) world.applyCommand(id, ahead(9.0, 0.15));
      world.step();
      const dynamics::VesselState& t = world.target();
      EXPECT_LE(std::abs(t.yaw_rate_radps), limit + 1e-12) << "tick " << i;
      EXPECT_LE(std::abs(geom::angleDifference(t.heading_rad, previous_heading)), limit * s.simulation.step_s + 1e-9);
      EXPECT_LE(t.surge_mps, s.target.speed_mps + 1e-12);
      previous_heading = t.heading_rad;
      evading_ticks += world.targetEvading() ? 1 : 0;
      track->push_back(t.position_m);
    }
    EXPECT_GT(evading_ticks, 0);
  };
  std::vector<geom::Vec2> first, second;
  run(&first);
  run(&second);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x, second[i].x);
    EXPECT_EQ(first[i].y, second[i].y);
  }
}

// Ocean current in the world (issue 13).
TEST(WorldCurrent, HullsWithoutThrustDriftWithTheCurrentAndStillWaterKeepsThemPut) {
  const std::string fleet = "  - {id: 1, start: [-100, -100]}\n  - {id: 2, start: [-200, 100]}\n";
  const auto still = openWaterScenario(fleet);
  const auto flowing = openWaterScenario(fleet, "environment:\n  current: {speed_mps: 1.0, direction_deg: 180}\n");
  sim::WorldSimulator calm(still), drifting(flowing);
  for (int i = 0; i < 200; ++i) {  // 10 s, no command: the vessels wait with zero thrust
    calm.step();
    drifting.step();
  }
  EXPECT_EQ(calm.findVessel(1)->state.position_m.x, -100.0);
  EXPECT_EQ(calm.findVessel(1)->state.position_m.y, -100.0);
  EXPECT_NEAR(drifting.findVessel(1)->state.position_m.x, -100.0, 1e-9);
  EXPECT_NEAR(drifting.findVessel(1)->state.position_m.y, -110.0, 1e-6);  // 10 s at 1 m/s to the south
  EXPECT_NEAR(drifting.findVessel(2)->state.position_m.y, 90.0, 1e-6);
  // The target is carried too: its track differs from the one in still water by the drift.
  EXPECT_NE(calm.target().position_m.y, drifting.target().position_m.y);
}
