// The per-tick logic of the coordinator and agent processes, without DDS: usv::ScenarioHunt
// (coordinator/scenario_hunt.hpp) and usv::VesselGuidance (agents/vessel_guidance.hpp), fed
// the same messages the processes exchange (idl/usv.idl), alone and in a lock-step run
// with the world simulator.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_hunt.hpp"
#include "usv/dds/obstacle_convert.hpp"
#include "usv/dynamics/current_field.hpp"
#include "usv/node/convert.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/world_simulator.hpp"
#include "vessel_guidance.hpp"

using namespace usv;

namespace {

std::string defaultScenarioFile() { return std::string(USV_SOURCE_DIR) + "/deploy/scenarios/default.yaml"; }

/// The world's usv/fleet_state of its current tick, built as the world process builds it.
msg::FleetState fleetStateOf(const sim::WorldSimulator& world, const scenario::Scenario& scenario) {
  msg::FleetState fleet;
  node::fillFleetState(world, scenario.target.behaviour, false, fleet);
  return fleet;
}

/// The agents' copy of the map: through usv/obstacle_map's message, as they receive it.
dds::ObstacleMapData agentsMapOf(const scenario::Scenario& scenario) {
  return dds::fromMessage(dds::toMessage(node::obstacleMapOf(scenario)));
}

bool inHunt(msg::VesselStatus status) { return status == msg::VESSEL_ACTIVE || status == msg::VESSEL_WAITING; }

std::vector<std::uint16_t> idsOf(const std::vector<msg::Assignment>& assignments) {
  std::vector<std::uint16_t> ids;
  for (const msg::Assignment& a : assignments) ids.push_back(a.vessel_id());
  return ids;
}

std::vector<std::uint16_t> idsOf(const hunt::CoordinatorOutput& out) {
  std::vector<std::uint16_t> ids;
  for (const hunt::SlotAssignment& a : out.assignments) ids.push_back(a.vessel_id);
  return ids;
}

/// The vessels the contract says get an assignment: the live ones, in scenario order.
std::vector<std::uint16_t> liveIdsInScenarioOrder(const scenario::Scenario& scenario, const msg::FleetState& fleet) {
  std::vector<std::uint16_t> ids;
  for (const scenario::VesselSpec& spec : scenario.vessels) {
    for (const msg::VesselState& s : fleet.vessels())
      if (s.vessel_id() == spec.id && inHunt(s.status())) ids.push_back(spec.id);
  }
  return ids;
}

// ---- a lock-step run in one process ---------------------------------------------------

struct TickLog {
  msg::FleetState fleet;                     // the world's state of tick k
  std::vector<msg::Assignment> assignments;  // the coordinator's answer to it
  std::size_t active_vessels = 0;            // ScenarioHunt::activeVessels() after it
  std::vector<msg::VesselCommand> commands;  // the agents' answers
};

struct RunLog {
  sim::Outcome outcome = sim::Outcome::kRunning;
  std::optional<double> capture_time_s;
  std::uint64_t final_tick = 0;
  std::uint32_t rejected_commands = 0;
  std::vector<TickLog> ticks;
};

/// Tick k: the world's fleet state -> ScenarioHunt's assignments -> every agent's command
/// -> the world steps to k + 1, until the world decides the outcome. `before_tick` may
/// change the world first (lose a vessel).
RunLog playLockStep(const scenario::Scenario& scenario,
                    const std::function<void(sim::WorldSimulator&)>& before_tick = {}) {
  const dds::ObstacleMapData agents_map = agentsMapOf(scenario);
  sim::WorldSimulator world(scenario);
  ScenarioHunt hunt(scenario);
  std::vector<std::unique_ptr<VesselGuidance>> agents;
  for (std::size_t i = 0; i < scenario.vessels.size(); ++i)
    agents.push_back(std::make_unique<VesselGuidance>(scenario, agents_map));

  RunLog log;
  const auto tick_limit =
      static_cast<std::uint64_t>(std::llround(scenario.simulation.time_limit_s / scenario.simulation.step_s));
  while (world.outcome() == sim::Outcome::kRunning && world.tick() <= tick_limit) {
    if (before_tick) before_tick(world);
    TickLog t;
    t.fleet = fleetStateOf(world, scenario);
    const hunt::CoordinatorOutput out = hunt.update(t.fleet);
    t.active_vessels = hunt.activeVessels();
    for (const hunt::SlotAssignment& a : out.assignments)
      t.assignments.push_back(node::toMessage(a, out.phase, out.epoch, t.fleet.tick()));
    for (std::size_t i = 0; i < scenario.vessels.size(); ++i) {
      const std::uint16_t id = scenario.vessels[i].id;
      const auto own = std::find_if(t.fleet.vessels().begin(), t.fleet.vessels().end(),
                                    [id](const msg::VesselState& s) { return s.vessel_id() == id; });
      const auto assignment = std::find_if(t.assignments.begin(), t.assignments.end(),
                                           [id](const msg::Assignment& a) { return a.vessel_id() == id; });
      // A vessel out of the hunt has no assignment and no agent answering for it.
      if (own == t.fleet.vessels().end() || assignment == t.assignments.end()) continue;
      const guidance::FollowerOutput steer = agents[i]->steer(
          id, node::vesselStateFromMessage(*own), static_cast<double>(own->sim_time_ns()) * 1e-9, *assignment, t.fleet);
      t.commands.push_back(node::toMessage(id, t.fleet.tick(), steer.command));
      if (const auto decoded = node::commandFromMessage(t.commands.back())) world.applyCommand(id, *decoded);
    }
    log.ticks.push_back(std::move(t));
    world.step();
  }
  log.outcome = world.outcome();
  log.capture_time_s = world.captureTime_s();
  log.final_tick = world.tick();
  log.rejected_commands = world.rejectedCommands();
  return log;
}

/// default.yaml's run: played once, shared by the tests that only read it.
const RunLog& defaultRun() {
  static const scenario::Scenario scenario = scenario::loadScenario(defaultScenarioFile());
  static const RunLog log = playLockStep(scenario);
  return log;
}

// ---- small scenarios --------------------------------------------------------------------

/// Four USVs listed out of id order, a target on a route along the north; the hunt by
/// `strategy`, and `extra` appended (an environment).
scenario::Scenario fourVesselScenario(const std::string& strategy, const std::string& extra = "") {
  return scenario::parseScenario(R"(
name: four
map:
  bounds: {min: [-500, -500], max: [500, 500]}
  obstacles:
    - {name: rock, circle: {centre: [-300, 0], radius_m: 10}}
planner: {resolution_m: 2.0}
vessels:
  - {id: 4, start: [-90, -300], heading_deg: 90}
  - {id: 2, start: [-30, -300], heading_deg: 90}
  - {id: 7, start: [30, -300], heading_deg: 90}
  - {id: 1, start: [90, -300], heading_deg: 90}
target:
  start: [-300, 250]
  heading_deg: 0
  route: [[300, 250]]
hunt:
  strategy: )" + strategy + "\n" + extra,
                                 "four.yaml");
}

/// One USV in open water with limits unlike the defaults (so that a follower ignoring the
/// scenario's would show), the target far off.
scenario::Scenario openWaterScenario(const std::string& extra = "") {
  return scenario::parseScenario(R"(
name: open_water
map:
  bounds: {min: [-600, -600], max: [600, 600]}
  obstacles:
    - {name: far_rock, circle: {centre: [-500, -500], radius_m: 5}}
planner:
  resolution_m: 2.0
  turning_radius_m: 20.0
vessel_model:
  max_surge_mps: 8.0
  max_yaw_rate_radps: 0.5
  cruise_speed_mps: 7.0
  length_m: 8.0
  beam_m: 6.0
vessels:
  - {id: 1, start: [0, 0], heading_deg: 0}
target:
  start: [-400, 400]
  heading_deg: 90
  speed_mps: 5.0
  route: [[-400, 500]]
simulation: {step_s: 0.1}
hunt:
  min_vessel_separation_m: 9
)" + extra,
                                 "open_water.yaml");
}

msg::Assignment stillPointAt(std::uint16_t vessel_id, geom::Vec2 point) {
  msg::Assignment a;
  a.vessel_id(vessel_id);
  a.phase(msg::PHASE_PRE_FORM);
  msg::Point2 p;
  p.x_m(point.x);
  p.y_m(point.y);
  a.point(p);
  return a;
}

/// The fleet state an agent of openWaterScenario() sees: itself, and the target going
/// north far away (its velocity differs from the still point's: no ring to orbit).
msg::FleetState openWaterFleet(const scenario::Scenario& s, const dynamics::VesselState& own, double time_s) {
  const auto time_ns = static_cast<std::int64_t>(std::llround(time_s * 1e9));
  sim::SimVessel vessel;
  vessel.id = s.vessels[0].id;
  vessel.state = own;
  vessel.status = sim::VesselStatus::kActive;
  dynamics::VesselState target;
  target.position_m = s.target.start_m;
  target.heading_rad = 0.5 * geom::kPi;
  target.surge_mps = s.target.speed_mps;
  msg::FleetState fleet;
  fleet.sim_time_ns(time_ns);
  fleet.vessels().push_back(node::toMessage(vessel, 0, time_ns));
  fleet.target(node::targetToMessage(target, s.target.behaviour, false, 0, time_ns));
  return fleet;
}

dynamics::VesselState stateAt(geom::Vec2 position, double heading_rad, double surge_mps = 0.0) {
  dynamics::VesselState s;
  s.position_m = position;
  s.heading_rad = heading_rad;
  s.surge_mps = surge_mps;
  return s;
}

}  // namespace

// ---- the whole run ---------------------------------------------------------------------

TEST(ProcessLayerRun, DefaultScenarioIsCapturedAtTheTimeOfTheProcesses) {
  const RunLog& run = defaultRun();
  // The same outcome and time as tick_bench and a multi-process run of deploy/run.sh
  // (docs/performance.md): capture at tick 1239 of 0.05 s.
  EXPECT_EQ(run.outcome, sim::Outcome::kCaptured);
  ASSERT_TRUE(run.capture_time_s.has_value());
  EXPECT_NEAR(*run.capture_time_s, 61.95, 1e-9);
  EXPECT_EQ(run.final_tick, 1239u);
  EXPECT_EQ(run.rejected_commands, 0u);
}

TEST(ProcessLayerRun, EveryLiveVesselGetsOneAssignmentOfItsTickInScenarioOrder) {
  const scenario::Scenario scenario = scenario::loadScenario(defaultScenarioFile());
  const RunLog& run = defaultRun();
  ASSERT_FALSE(run.ticks.empty());
  for (const TickLog& t : run.ticks) {
    SCOPED_TRACE("tick " + std::to_string(t.fleet.tick()));
    const std::vector<std::uint16_t> live = liveIdsInScenarioOrder(scenario, t.fleet);
    ASSERT_EQ(idsOf(t.assignments), live);
    EXPECT_EQ(t.active_vessels, live.size());
    std::set<std::uint16_t> slots;
    for (const msg::Assignment& a : t.assignments) {
      EXPECT_EQ(a.tick(), t.fleet.tick());
      EXPECT_TRUE(std::isfinite(a.point().x_m()) && std::isfinite(a.point().y_m()));
      slots.insert(a.slot());
    }
    EXPECT_EQ(slots.size(), t.assignments.size()) << "two vessels share a slot";
  }
}

TEST(ProcessLayerRun, EveryCommandIsOfItsTickAndWithinTheVesselModel) {
  const scenario::Scenario scenario = scenario::loadScenario(defaultScenarioFile());
  const RunLog& run = defaultRun();
  std::size_t commands = 0;
  for (const TickLog& t : run.ticks) {
    for (const msg::VesselCommand& c : t.commands) {
      SCOPED_TRACE("tick " + std::to_string(t.fleet.tick()) + " vessel " + std::to_string(c.vessel_id()));
      EXPECT_EQ(c.tick(), t.fleet.tick());
      const auto decoded = node::commandFromMessage(c);
      ASSERT_TRUE(decoded.has_value());
      EXPECT_EQ(dynamics::checkCommand(*decoded, scenario.vessel_limits), dynamics::CommandCheck::kAccepted);
      ++commands;
    }
  }
  // Every vessel answers every tick: none collides or drops out in this run.
  EXPECT_EQ(commands, run.ticks.size() * scenario.vessels.size());
}

TEST(ProcessLayerRun, TwoRunsAreIdentical) {
  const scenario::Scenario scenario = scenario::loadScenario(defaultScenarioFile());
  const RunLog& first = defaultRun();
  const RunLog second = playLockStep(scenario);
  ASSERT_EQ(second.ticks.size(), first.ticks.size());
  for (std::size_t k = 0; k < first.ticks.size(); ++k) {
    // Bit for bit: every state, assignment and command of every tick.
    ASSERT_TRUE(second.ticks[k].fleet == first.ticks[k].fleet) << "fleet state differs at tick " << k;
    ASSERT_TRUE(second.ticks[k].assignments == first.ticks[k].assignments) << "assignments differ at tick " << k;
    ASSERT_TRUE(second.ticks[k].commands == first.ticks[k].commands) << "commands differ at tick " << k;
  }
  EXPECT_EQ(second.outcome, first.outcome);
  EXPECT_EQ(second.capture_time_s, first.capture_time_s);
}

TEST(ProcessLayerRun, LostVesselGetsNoMoreAssignments) {
  const scenario::Scenario scenario = scenario::loadScenario(defaultScenarioFile());
  constexpr std::uint64_t kLostAt = 400;  // 20 s: in the U-shaped ambush
  const RunLog run = playLockStep(scenario, [](sim::WorldSimulator& world) {
    if (world.tick() == kLostAt) {
      EXPECT_TRUE(world.markLost(2, "test"));
    }
  });
  ASSERT_GT(run.ticks.size(), kLostAt + 100);
  const std::vector<std::uint16_t> all{1, 2, 3};
  const std::vector<std::uint16_t> without_2{1, 3};
  for (const TickLog& t : run.ticks) {
    SCOPED_TRACE("tick " + std::to_string(t.fleet.tick()));
    const bool lost = t.fleet.tick() >= kLostAt;
    ASSERT_EQ(t.fleet.vessels()[1].status() == msg::VESSEL_LOST, lost);
    ASSERT_EQ(idsOf(t.assignments), lost ? without_2 : all);
    EXPECT_EQ(t.active_vessels, lost ? 2u : 3u);
  }
}

// ---- ScenarioHunt alone -----------------------------------------------------------------

class ScenarioHuntStrategy : public ::testing::TestWithParam<const char*> {};

TEST_P(ScenarioHuntStrategy, OnlyActiveAndWaitingVesselsAreAssignedInScenarioOrder) {
  const scenario::Scenario s = fourVesselScenario(GetParam());
  sim::WorldSimulator world(s);
  ScenarioHunt hunt(s);

  // Tick 0: every vessel waits for its agent's first command, and is in the hunt.
  const msg::FleetState start = fleetStateOf(world, s);
  EXPECT_EQ(idsOf(hunt.update(start)), (std::vector<std::uint16_t>{4, 2, 7, 1}));
  EXPECT_EQ(hunt.activeVessels(), 4u);

  // Tick 1: 4 active, 2 collided, 7 lost, 1 waiting; the sample lists them backwards.
  world.step();
  msg::FleetState fleet = fleetStateOf(world, s);
  std::reverse(fleet.vessels().begin(), fleet.vessels().end());
  for (msg::VesselState& v : fleet.vessels()) {
    const std::uint16_t id = v.vessel_id();
    v.status(id == 4   ? msg::VESSEL_ACTIVE
             : id == 2 ? msg::VESSEL_COLLIDED
             : id == 7 ? msg::VESSEL_LOST
                       : msg::VESSEL_WAITING);
  }
  const hunt::CoordinatorOutput out = hunt.update(fleet);
  EXPECT_EQ(idsOf(out), (std::vector<std::uint16_t>{4, 1}));
  EXPECT_EQ(hunt.activeVessels(), 2u);
  ASSERT_EQ(out.assignments.size(), 2u);
  EXPECT_NE(out.assignments[0].slot, out.assignments[1].slot);
}

TEST_P(ScenarioHuntStrategy, VesselMissingFromTheSampleIsNotAssigned) {
  const scenario::Scenario s = fourVesselScenario(GetParam());
  sim::WorldSimulator world(s);
  ScenarioHunt hunt(s);
  msg::FleetState fleet = fleetStateOf(world, s);
  auto& vessels = fleet.vessels();
  vessels.erase(
      std::find_if(vessels.begin(), vessels.end(), [](const msg::VesselState& v) { return v.vessel_id() == 7; }));
  EXPECT_EQ(idsOf(hunt.update(fleet)), (std::vector<std::uint16_t>{4, 2, 1}));
  EXPECT_EQ(hunt.activeVessels(), 3u);
}

INSTANTIATE_TEST_SUITE_P(ProcessLayer, ScenarioHuntStrategy, ::testing::Values("paper", "approaching", "apf"));

TEST(ScenarioHunt, TargetSnapshotIsOverGroundInACurrent) {
  // The approaching method's points move with the target's snapshot (velocity) and start
  // straight ahead of it (heading): both must be over ground, not through the water.
  const scenario::Scenario still = fourVesselScenario("approaching");
  const scenario::Scenario current =
      fourVesselScenario("approaching", "environment:\n  current: {speed_mps: 3.0, direction_deg: 0}\n");
  const geom::Vec2 set_north{0.0, 3.0};
  ASSERT_NEAR(geom::distance(current.environment.current.at({0, 0}), set_north), 0.0, 1e-12);

  for (const scenario::Scenario* s : {&still, &current}) {
    SCOPED_TRACE(s == &still ? "no current" : "current");
    const geom::Vec2 flow = s == &still ? geom::Vec2{} : set_north;
    sim::WorldSimulator world(*s);
    msg::FleetState fleet = fleetStateOf(world, *s);
    // The bus carries the target's surge through the water: 10 m/s east.
    msg::TargetState target = fleet.target();
    target.heading_rad(0.0);
    target.surge_mps(10.0);
    target.sway_mps(0.0);
    fleet.target(target);
    ScenarioHunt hunt(*s);
    const hunt::CoordinatorOutput out = hunt.update(fleet);
    ASSERT_EQ(out.assignments.size(), 4u);
    const geom::Vec2 over_ground = geom::Vec2{10.0, 0.0} + flow;
    const geom::Vec2 centre{target.x_m(), target.y_m()};
    for (const hunt::SlotAssignment& a : out.assignments) {
      EXPECT_NEAR(geom::distance(a.point.velocity_mps, over_ground), 0.0, 1e-9) << "vessel " << a.vessel_id;
      if (a.slot != 0) continue;
      // Slot 0 lies on the course over ground, atan2(3, 10) left of the bow with the current.
      const double bearing = geom::headingOf(a.point.position_m - centre);
      EXPECT_NEAR(geom::angleDifference(bearing, geom::headingOf(over_ground)), 0.0, 1e-9);
    }
  }
}

TEST(ScenarioHunt, PaperHuntSeesTheCurrent) {
  // The paper's strategy predicts the target's track over ground (and times the USVs at
  // their ground speed): a current across the target's route moves the points of tick 0.
  std::ifstream file(defaultScenarioFile());
  std::stringstream text;
  text << file.rdbuf();
  const scenario::Scenario still = scenario::parseScenario(text.str(), "default.yaml");
  const scenario::Scenario drifting = scenario::parseScenario(
      text.str() + "environment:\n  current: {speed_mps: 2.0, direction_deg: 180}\n", "default_current.yaml");
  ASSERT_TRUE(still.environment.current.none());
  ASSERT_FALSE(drifting.environment.current.none());

  const msg::FleetState fleet = fleetStateOf(sim::WorldSimulator(still), still);  // same start in both
  ScenarioHunt still_hunt(still);
  ScenarioHunt drifting_hunt(drifting);
  const hunt::CoordinatorOutput a = still_hunt.update(fleet);
  const hunt::CoordinatorOutput b = drifting_hunt.update(fleet);
  ASSERT_EQ(idsOf(a), idsOf(b));
  double largest_shift_m = 0.0;
  for (std::size_t i = 0; i < a.assignments.size(); ++i)
    largest_shift_m =
        std::max(largest_shift_m, geom::distance(a.assignments[i].point.position_m, b.assignments[i].point.position_m));
  EXPECT_GT(largest_shift_m, 5.0);
}

// ---- VesselGuidance alone ---------------------------------------------------------------

TEST(VesselGuidance, FollowerConfigComesFromTheScenario) {
  const scenario::Scenario s = openWaterScenario("environment:\n  current: {speed_mps: 1.0, direction_deg: 90}\n");
  const guidance::FollowerConfig c = followerConfig(s);
  EXPECT_DOUBLE_EQ(c.cruise_speed_mps, 7.0);
  EXPECT_DOUBLE_EQ(c.limits.max_surge_mps, 8.0);
  EXPECT_DOUBLE_EQ(c.limits.max_yaw_rate_radps, 0.5);
  EXPECT_DOUBLE_EQ(c.turning_radius_m, 20.0);
  EXPECT_DOUBLE_EQ(c.station_radius_m, 60.0);  // 3 x the turning radius
  EXPECT_DOUBLE_EQ(c.look_ahead_m, 24.0);      // max(2 x resolution, 1.2 x turning radius)
  EXPECT_DOUBLE_EQ(c.hull_radius_m, 5.0);      // half the diagonal of 8 m x 6 m
  EXPECT_DOUBLE_EQ(c.min_separation_m, 9.0);   // hunt.min_vessel_separation_m
  EXPECT_DOUBLE_EQ(c.heading_gain_per_s, s.vessel_limits.heading_gain_per_s);
  EXPECT_DOUBLE_EQ(c.control_step_s, 0.1);                                    // the world's tick
  EXPECT_NEAR(geom::distance(c.current.at({0, 0}), {1.0, 0.0}), 0.0, 1e-12);  // flowing east
}

TEST(VesselGuidance, IdleStopsTheVessel) {
  const scenario::Scenario s = openWaterScenario();
  VesselGuidance guidance(s, agentsMapOf(s));
  // Under way to a point first, so that idle() is not just the state of a fresh follower.
  dynamics::VesselState own = stateAt({0, 0}, 0.0, 7.0);
  const guidance::FollowerOutput going =
      guidance.steer(1, own, 0.0, stillPointAt(1, {300, 0}), openWaterFleet(s, own, 0.0));
  ASSERT_GT(going.command.surge_mps, 1.0);

  const guidance::FollowerOutput stop = guidance.idle();
  EXPECT_EQ(stop.mode, guidance::FollowerMode::kIdle);
  EXPECT_EQ(stop.command.mode, dynamics::VesselCommand::Mode::kYawRate);
  EXPECT_EQ(stop.command.surge_mps, 0.0);
  EXPECT_EQ(stop.command.yaw_rate_radps, 0.0);
  // Held for 10 s, the hull comes to rest (surge lag 1 s).
  for (int i = 0; i < 100; ++i) own = dynamics::step(own, stop.command, s.vessel_limits, s.simulation.step_s);
  EXPECT_LT(std::abs(own.surge_mps), 0.01);
  EXPECT_LT(std::abs(own.yaw_rate_radps), 0.01);
}

TEST(VesselGuidance, TurnsTowardAPointToEitherSide) {
  const scenario::Scenario s = openWaterScenario();
  const dds::ObstacleMapData map = agentsMapOf(s);
  const dynamics::VesselState own = stateAt({0, 0}, 0.0, 5.0);  // heading east
  struct Case {
    geom::Vec2 point;
    int yaw_sign;
  };
  for (const Case& c : {Case{{0, 250}, +1}, Case{{0, -250}, -1}, Case{{-100, 150}, +1}, Case{{-100, -150}, -1}}) {
    SCOPED_TRACE("point " + std::to_string(c.point.x) + ", " + std::to_string(c.point.y));
    VesselGuidance guidance(s, map);
    const guidance::FollowerOutput out =
        guidance.steer(1, own, 0.0, stillPointAt(1, c.point), openWaterFleet(s, own, 0.0));
    EXPECT_GT(c.yaw_sign * out.command.yaw_rate_radps, 0.1);
    EXPECT_GT(out.command.surge_mps, 0.0);
  }
}

TEST(VesselGuidance, CommandsStayWithinTheScenariosLimits) {
  const scenario::Scenario s = openWaterScenario();
  const dds::ObstacleMapData map = agentsMapOf(s);
  VesselGuidance guidance(s, map);
  double time_s = 0.0;
  bool yaw_at_limit = false;
  // Every heading against points all round, near and far.
  for (int h = 0; h < 8; ++h) {
    for (int b = 0; b < 8; ++b) {
      for (double range : {20.0, 80.0, 300.0}) {
        const double bearing = 2.0 * geom::kPi * b / 8.0 + 0.1;
        const dynamics::VesselState own = stateAt({0, 0}, 2.0 * geom::kPi * h / 8.0 - geom::kPi, 6.0);
        const guidance::FollowerOutput out = guidance.steer(
            1, own, time_s, stillPointAt(1, geom::unitVector(bearing) * range), openWaterFleet(s, own, time_s));
        SCOPED_TRACE("heading " + std::to_string(h) + " bearing " + std::to_string(b) + " range " +
                     std::to_string(range));
        EXPECT_EQ(dynamics::checkCommand(out.command, s.vessel_limits), dynamics::CommandCheck::kAccepted);
        EXPECT_LE(out.command.surge_mps, 8.0);
        EXPECT_LE(std::abs(out.command.yaw_rate_radps), 0.5);
        yaw_at_limit = yaw_at_limit || std::abs(out.command.yaw_rate_radps) == 0.5;
        time_s += s.simulation.step_s;
      }
    }
  }
  // The limit was reached, not only stayed below: it is the scenario's 0.5 rad/s that holds.
  EXPECT_TRUE(yaw_at_limit);
}

/// 90 s of an agent steering to a still point 250 m abeam to port (a turn, then a run north),
/// its hull moved by the scenario's vessel model in the scenario's current; the final state.
dynamics::VesselState sailToStillPointAbeam(const scenario::Scenario& s, geom::Vec2 point) {
  VesselGuidance guidance(s, agentsMapOf(s));
  dynamics::VesselState own = stateAt({0, 0}, 0.0);
  const double dt = s.simulation.step_s;
  for (double time_s = 0.0; time_s < 90.0; time_s += dt) {
    const guidance::FollowerOutput out =
        guidance.steer(1, own, time_s, stillPointAt(1, point), openWaterFleet(s, own, time_s));
    own = dynamics::stepInCurrent(own, out.command, s.vessel_limits, dt, s.environment.current);
  }
  return own;
}

TEST(VesselGuidance, ReachesAStillPointInFreeWater) {
  const geom::Vec2 point{0, 250};
  const dynamics::VesselState own = sailToStillPointAbeam(openWaterScenario(), point);
  EXPECT_LT(geom::distance(own.position_m, point), 1.0);
  EXPECT_LT(own.surge_mps, 0.5);  // holding the still point, not sailing past it
}

TEST(VesselGuidance, HoldsAStillPointOverGroundInACrossCurrent) {
  // The fleet state carries velocities through the water; the follower adds the current and
  // steers the crab angle: in 1.5 m/s flowing east the hull still settles on the point.
  const geom::Vec2 point{0, 250};
  const dynamics::VesselState own =
      sailToStillPointAbeam(openWaterScenario("environment:\n  current: {speed_mps: 1.5, direction_deg: 90}\n"), point);
  EXPECT_LT(geom::distance(own.position_m, point), 1.0);
}

TEST(VesselGuidance, RingSlotMovingWithTheTargetIsOrbitedInACurrent) {
  // A ring slot moves with the target over ground (the coordinator's snapshot). Within
  // reach of the ring the follower goes round the target to it (station mode), which needs
  // the target's velocity over ground too: the fleet state's is through the water.
  for (const std::string& environment : {std::string(), std::string("environment:\n  current: {speed_mps: 2.0, "
                                                                    "direction_deg: 0}\n")}) {
    SCOPED_TRACE(environment.empty() ? "no current" : "current");
    const scenario::Scenario s = openWaterScenario(environment);
    VesselGuidance guidance(s, agentsMapOf(s));
    // The target at the origin, 5 m/s east through the water; the vessel 70 m ahead of it,
    // its slot 35 m behind: near the ring, far from the slot (beyond the station radius).
    const dynamics::VesselState own = stateAt({70, 0}, geom::kPi, 5.0);
    msg::FleetState fleet = openWaterFleet(s, own, 0.0);
    msg::TargetState target = fleet.target();
    target.x_m(0.0);
    target.y_m(0.0);
    target.heading_rad(0.0);
    target.surge_mps(5.0);
    fleet.target(target);
    const geom::Vec2 target_over_ground = geom::Vec2{5.0, 0.0} + s.environment.current.at({0, 0});
    msg::Assignment slot = stillPointAt(1, {-35, 0});
    slot.phase(msg::PHASE_ENCIRCLE);
    slot.point_vx_mps(target_over_ground.x);
    slot.point_vy_mps(target_over_ground.y);
    ASSERT_GT(70.0 + 35.0, followerConfig(s).station_radius_m);
    EXPECT_EQ(guidance.steer(1, own, 0.0, slot, fleet).mode, guidance::FollowerMode::kStation);
  }
}
