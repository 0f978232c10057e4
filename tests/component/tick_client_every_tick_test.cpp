// TickClient for the hot-standby coordinator (docs/topics.md section 6.10), with real DDS
// participants in one process: every_tick returns each fleet state in tick order (the
// standby is not waited for by the world and must still compute every tick), and interrupt
// ends a wait when no tick is coming.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>

#include "component_support.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/node/tick_client.hpp"

namespace usv {
namespace {

using test::localhostOptions;

using namespace std::chrono_literals;

constexpr auto kMatchTimeout = 10s;

msg::FleetState fleet(std::uint64_t tick, bool finished = false) {
  msg::FleetState f;
  f.tick(tick);
  f.status().tick(tick);
  f.status().finished(finished);
  f.target().tick(tick);
  msg::VesselState v;
  v.vessel_id(1);
  v.tick(tick);
  v.status(msg::VESSEL_ACTIVE);
  f.vessels().push_back(v);
  return f;
}

node::TickClientOptions coordinatorOptions(bool every_tick) {
  node::TickClientOptions o;
  o.vessel_ids = {1};
  o.last_tick = 1000;
  o.every_tick = every_tick;
  return o;
}

struct World {
  dds::Participant participant{localhostOptions(), "world"};
  dds::Publisher<dds::FleetStateTopic> fleet_states{participant, 1};
  // One instance, KEEP_LAST 1: each is acknowledged before the next replaces it.
  bool write(const msg::FleetState& f) {
    return fleet_states.write(f) && fleet_states.waitForAcknowledgments(kMatchTimeout);
  }
};

TEST(TickClientEveryTick, ReturnsEveryTickInOrderWhereAPlainClientSkipsToTheNewest) {
  World world;
  dds::Participant standby_participant(localhostOptions(), "standby");
  dds::Participant plain_participant(localhostOptions(), "plain");
  node::TickClient standby(standby_participant, coordinatorOptions(true));
  node::TickClient plain(plain_participant, coordinatorOptions(false));
  ASSERT_TRUE(world.fleet_states.waitForMatched(2, kMatchTimeout));
  // The world runs ahead: five ticks before either client asks.
  for (std::uint64_t k = 0; k <= 4; ++k) ASSERT_TRUE(world.write(fleet(k)));
  ASSERT_TRUE(world.write(fleet(5, true)));

  ASSERT_EQ(plain.waitForTick(0), node::TickWait::kReady);
  EXPECT_EQ(plain.tick(), 5u);

  for (std::uint64_t k = 0; k <= 5; ++k) {
    ASSERT_EQ(standby.waitForTick(k), node::TickWait::kReady) << "tick " << k;
    EXPECT_EQ(standby.tick(), k);
    EXPECT_EQ(standby.behind(), k < 5);
  }
  EXPECT_TRUE(standby.finished());
  EXPECT_EQ(standby.waitForTick(6), node::TickWait::kFinished);
}

TEST(TickClientEveryTick, InterruptEndsAWaitForATickThatDoesNotCome) {
  World world;
  dds::Participant participant(localhostOptions(), "standby");
  std::atomic<bool> primary_gone{false};
  node::TickClientOptions options = coordinatorOptions(true);
  options.interrupt = [&primary_gone] { return primary_gone.load(); };
  node::TickClient client(participant, options);
  ASSERT_TRUE(world.fleet_states.waitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(world.write(fleet(0)));
  ASSERT_EQ(client.waitForTick(0), node::TickWait::kReady);
  auto waited = std::async(std::launch::async, [&client] { return client.waitForTick(1); });
  EXPECT_EQ(waited.wait_for(300ms), std::future_status::timeout) << "returned without a tick or an interrupt";
  primary_gone = true;  // checked at the next wake: the keep-alive timer's at the latest
  ASSERT_EQ(waited.wait_for(kMatchTimeout), std::future_status::ready);
  EXPECT_EQ(waited.get(), node::TickWait::kInterrupted);
  EXPECT_EQ(client.tick(), 0u);
}

}  // namespace
}  // namespace usv
