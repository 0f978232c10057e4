// TickClient trusts only the owner of a topic (docs/topics.md section 6.9), with real DDS
// participants in one process: the obstacle map only from the world's participant, the
// assignment only from the coordinator in charge, and from its successor once it has gone.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <string>
#include <thread>

#include "usv/dds/obstacle_convert.hpp"
#include "component_support.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/node/tick_client.hpp"

namespace usv {
namespace {

using test::localhostOptions;

using namespace std::chrono_literals;

constexpr auto kMatchTimeout = 10s;

msg::FleetState fleet(std::uint64_t tick) {
  msg::FleetState f;
  f.tick(tick);
  f.status().tick(tick);
  f.target().tick(tick);
  msg::VesselState v;
  v.vessel_id(1);
  v.tick(tick);
  v.status(msg::VESSEL_ACTIVE);
  f.vessels().push_back(v);
  return f;
}

msg::ObstacleMap map(const std::string& name) {
  dds::ObstacleMapData data;
  data.scenario_name = name;
  data.bounds_min = {0.0, 0.0};
  data.bounds_max = {100.0, 100.0};
  return dds::toMessage(data);
}

/// The coordinator's sample of a tick: vessel 1 (the agent's) at `slot`, vessel 2 elsewhere.
msg::FleetAssignment assignment(std::uint64_t tick, std::uint16_t slot) {
  msg::Assignment a;
  a.vessel_id(1);
  a.tick(tick);
  a.slot(slot);
  msg::Assignment other = a;
  other.vessel_id(2);
  other.slot(static_cast<std::uint16_t>(slot + 1));
  msg::FleetAssignment f;
  f.tick(tick);
  f.assignments({other, a});
  return f;
}

node::TickClientOptions agentOptions() {
  node::TickClientOptions o;
  o.vessel_ids = {1};
  o.own_vessel = 1;
  o.wait_for_assignment = true;
  o.want_map = true;
  o.last_tick = 1000;
  return o;
}

// The world: fleet states, the map, and a command reader for the agent's answers.
struct World {
  dds::Participant participant{localhostOptions(), "world"};
  dds::Publisher<dds::FleetStateTopic> fleet_states{participant, 1};
  dds::Publisher<dds::ObstacleMapTopic> maps{participant, 1};
  dds::Subscriber<dds::VesselCommandTopic> commands{participant, 1};
};

struct Coordinator {
  explicit Coordinator(const char* name) : participant(localhostOptions(), name) {}
  dds::Participant participant;
  dds::Publisher<dds::FleetAssignmentTopic> assignments{participant, 1};
};

TEST(TickClientTrust, TheMapComesFromTheWorldsParticipantAndAForgedOneIsCounted) {
  dds::Participant stranger(localhostOptions(), "stranger");
  dds::Publisher<dds::ObstacleMapTopic> forged_maps(stranger, 1);
  ASSERT_TRUE(forged_maps.write(map("forged")));  // before the world, kept for late joiners
  World world;
  ASSERT_TRUE(world.maps.write(map("real")));
  ASSERT_TRUE(world.fleet_states.write(fleet(0)));
  dds::Participant agent(localhostOptions(), "agent");
  node::TickClient client(agent, agentOptions());
  ASSERT_EQ(client.waitForMap(), node::TickWait::kReady);
  EXPECT_EQ(client.map()->scenario_name(), "real");
  // The forged map is counted whenever it arrives, never taken.
  Coordinator coordinator("coordinator");
  ASSERT_TRUE(coordinator.assignments.write(assignment(0, 1)));
  const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
  while (client.foreignMaps() == 0 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_EQ(client.waitForTick(0), node::TickWait::kReady);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(client.foreignMaps(), 1u);
  EXPECT_EQ(client.map()->scenario_name(), "real");
}

TEST(TickClientTrust, AssignmentsComeFromTheCoordinatorInChargeThenFromItsSuccessor) {
  World world;
  auto first = std::make_unique<Coordinator>("coordinator");
  dds::Participant agent(localhostOptions(), "agent");
  node::TickClientOptions options = agentOptions();
  options.want_map = false;
  node::TickClient client(agent, options);

  ASSERT_TRUE(world.fleet_states.write(fleet(0)));
  ASSERT_TRUE(first->assignments.write(assignment(0, 1)));
  ASSERT_EQ(client.waitForTick(0), node::TickWait::kReady);
  EXPECT_EQ(client.assignment()->slot(), 1);

  // A stranger's assignment for the next tick, while the coordinator is in charge.
  {
    Coordinator stranger("stranger");
    ASSERT_TRUE(stranger.assignments.waitForMatched(1, kMatchTimeout));
    ASSERT_TRUE(stranger.assignments.write(assignment(1, 9)));
    ASSERT_TRUE(stranger.assignments.waitForAcknowledgments(kMatchTimeout));
    // And one far beyond the world's tick.
    ASSERT_TRUE(stranger.assignments.write(assignment(500, 9)));
    ASSERT_TRUE(stranger.assignments.waitForAcknowledgments(kMatchTimeout));
    ASSERT_TRUE(world.fleet_states.write(fleet(1)));
    ASSERT_TRUE(first->assignments.write(assignment(1, 1)));
    ASSERT_EQ(client.waitForTick(1), node::TickWait::kReady);
    EXPECT_EQ(client.assignment()->slot(), 1);
    EXPECT_EQ(client.refusedAssignments(), 2u);
  }

  // A restarted coordinator writes while the old one is still matched (as after kill -9):
  // held, then taken once the old one has gone.
  Coordinator successor("successor");
  ASSERT_TRUE(successor.assignments.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(successor.assignments.write(assignment(2, 2)));
  ASSERT_TRUE(successor.assignments.waitForAcknowledgments(kMatchTimeout));
  ASSERT_TRUE(world.fleet_states.write(fleet(2)));
  auto waited = std::async(std::launch::async, [&client] { return client.waitForTick(2); });
  EXPECT_EQ(waited.wait_for(500ms), std::future_status::timeout) << "took the successor while the first was there";
  first.reset();  // the first coordinator leaves
  ASSERT_EQ(waited.wait_for(kMatchTimeout), std::future_status::ready);
  ASSERT_EQ(waited.get(), node::TickWait::kReady);
  EXPECT_EQ(client.assignment()->slot(), 2);
  EXPECT_EQ(client.assignment()->tick(), 2u);
  EXPECT_EQ(client.coordinatorChanges(), 1u);
}

/// A world, its coordinator and an agent's client (no map) that has taken tick 0.
struct AgentPastTickZero {
  World world;
  Coordinator coordinator{"coordinator"};
  dds::Participant agent{localhostOptions(), "agent"};
  node::TickClient client{agent, withoutMap(agentOptions())};

  static node::TickClientOptions withoutMap(node::TickClientOptions options) {
    options.want_map = false;
    return options;
  }
  /// False (and a test failure) when tick 0 could not be written or taken.
  bool takeTickZero() {
    return world.fleet_states.write(fleet(0)) && coordinator.assignments.write(assignment(0, 1)) &&
           client.waitForTick(0) == node::TickWait::kReady;
  }
};

TEST(TickClientTrust, AFleetAssignmentWithoutTheOwnEntryOrWithATornOneGivesNoAssignment) {
  AgentPastTickZero run;
  ASSERT_TRUE(run.takeTickZero());
  World& world = run.world;
  Coordinator& coordinator = run.coordinator;
  node::TickClient& client = run.client;

  // Tick 1: the first sample has no entry for vessel 1, the second one stamped tick 0
  // inside a sample of tick 1; neither completes tick 1, the third does.
  ASSERT_TRUE(world.fleet_states.write(fleet(1)));
  msg::FleetAssignment others_only = assignment(1, 5);
  others_only.assignments({others_only.assignments().front()});
  ASSERT_TRUE(coordinator.assignments.write(others_only));
  msg::FleetAssignment torn = assignment(1, 6);
  torn.assignments().back().tick(0);
  ASSERT_TRUE(coordinator.assignments.write(torn));
  ASSERT_TRUE(coordinator.assignments.waitForAcknowledgments(kMatchTimeout));
  auto waited = std::async(std::launch::async, [&client] { return client.waitForTick(1); });
  EXPECT_EQ(waited.wait_for(500ms), std::future_status::timeout) << "tick 1 complete without the own assignment";
  ASSERT_TRUE(coordinator.assignments.write(assignment(1, 7)));
  ASSERT_EQ(waited.wait_for(kMatchTimeout), std::future_status::ready);
  ASSERT_EQ(waited.get(), node::TickWait::kReady);
  EXPECT_EQ(client.assignment()->slot(), 7);
  EXPECT_EQ(client.refusedAssignments(), 1u);  // the torn one; the one without an entry is no refusal
}

/// The final status is answered by nobody, even when the coordinator's assignment of that
/// tick is already in: the agent sees the end (no command for the last tick in any run).
TEST(TickClientTrust, AnAgentDoesNotAnswerTheFinalTickEvenWithItsAssignment) {
  AgentPastTickZero run;
  ASSERT_TRUE(run.takeTickZero());
  msg::FleetState last = fleet(1);
  last.status().finished(true);
  ASSERT_TRUE(run.world.fleet_states.write(last));
  ASSERT_TRUE(run.coordinator.assignments.write(assignment(1, 2)));
  ASSERT_TRUE(run.world.fleet_states.waitForAcknowledgments(kMatchTimeout));
  ASSERT_TRUE(run.coordinator.assignments.waitForAcknowledgments(kMatchTimeout));
  EXPECT_EQ(run.client.waitForTick(1), node::TickWait::kFinished);
}

TEST(TickClientTrust, FleetStatesBeyondTheLastTickOrStampedInconsistentlyAreRefused) {
  World world;
  dds::Participant coordinator(localhostOptions(), "coordinator");
  node::TickClientOptions options;
  options.vessel_ids = {1};
  options.last_tick = 1000;
  node::TickClient client(coordinator, options);
  ASSERT_TRUE(world.fleet_states.write(fleet(3)));
  ASSERT_EQ(client.waitForTick(0), node::TickWait::kReady);
  ASSERT_EQ(client.tick(), 3u);
  // One instance, KEEP_LAST 1: each is acknowledged before the next replaces it.
  auto write = [&world](const msg::FleetState& f) {
    return world.fleet_states.write(f) && world.fleet_states.waitForAcknowledgments(kMatchTimeout);
  };
  ASSERT_TRUE(write(fleet(~std::uint64_t{0} - 1)));  // far future
  msg::FleetState torn = fleet(5);
  torn.vessels()[0].tick(4);
  ASSERT_TRUE(write(torn));
  ASSERT_TRUE(write(fleet(2)));  // back in time: not taken
  ASSERT_TRUE(write(fleet(4)));
  ASSERT_EQ(client.waitForTick(4), node::TickWait::kReady);
  EXPECT_EQ(client.tick(), 4u);
  EXPECT_EQ(client.implausibleFleetSamples(), 2u);
}

}  // namespace
}  // namespace usv
