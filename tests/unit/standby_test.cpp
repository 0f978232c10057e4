// StandbyTracker: the hot-standby coordinator's bookkeeping, without DDS.
#include <gtest/gtest.h>

#include "usv/node/standby.hpp"

namespace usv::node {
namespace {

msg::HuntStatus statusOf(std::uint64_t tick, std::uint32_t epoch = 1) {
  msg::HuntStatus s;
  s.tick(tick);
  s.epoch(epoch);
  s.phase(msg::PHASE_APPROACH);
  s.strategy("paper");
  s.formation_radius_m(40.0);
  s.assigned_vessels(2);
  return s;
}

msg::Assignment assignmentOf(std::uint64_t tick, std::uint16_t vessel, std::uint16_t slot) {
  msg::Assignment a;
  a.tick(tick);
  a.vessel_id(vessel);
  a.slot(slot);
  a.epoch(1);
  msg::Point2 p;
  p.x_m(10.0 * slot);
  p.y_m(-5.0);
  a.point(p);
  return a;
}

std::vector<msg::Assignment> twoVessels(std::uint64_t tick) {
  return {assignmentOf(tick, 1, 0), assignmentOf(tick, 2, 1)};
}

TEST(StandbyTracker, EqualOutputsCompareWhicheverSideComesFirst) {
  StandbyTracker t;
  // Tick 0: the primary's samples first; tick 1: the standby's own first.
  t.primaryStatus(statusOf(0), 1.0);
  for (const auto& a : twoVessels(0)) t.primaryAssignment(a);
  t.ownTick(0, statusOf(0), twoVessels(0));
  t.ownTick(1, statusOf(1), twoVessels(1));
  t.primaryStatus(statusOf(1), 1.1);
  for (const auto& a : twoVessels(1)) t.primaryAssignment(a);
  EXPECT_EQ(t.comparedTicks(), 2u);
  EXPECT_EQ(t.comparedAssignments(), 4u);
  EXPECT_EQ(t.mismatches(), 0u);
  EXPECT_TRUE(t.inStep());
  EXPECT_FALSE(t.firstMismatchTick().has_value());
}

TEST(StandbyTracker, ADifferentSlotOrEpochIsAMismatchAtItsTick) {
  StandbyTracker t;
  t.ownTick(0, statusOf(0), twoVessels(0));
  t.primaryStatus(statusOf(0), 1.0);
  t.primaryAssignment(assignmentOf(0, 1, 0));
  t.primaryAssignment(assignmentOf(0, 2, 0));  // the primary gave vessel 2 slot 0
  t.ownTick(1, statusOf(1, 1), twoVessels(1));
  t.primaryStatus(statusOf(1, 2), 1.1);  // and began another epoch
  EXPECT_EQ(t.mismatches(), 2u);
  ASSERT_TRUE(t.firstMismatchTick().has_value());
  EXPECT_EQ(*t.firstMismatchTick(), 0u);
}

TEST(StandbyTracker, JoiningLateOrSkippingATickIsNotInStep) {
  StandbyTracker late;
  late.ownTick(5, statusOf(5), {});
  EXPECT_FALSE(late.inStep());
  EXPECT_EQ(*late.firstTick(), 5u);

  StandbyTracker skipping;
  skipping.ownTick(0, statusOf(0), {});
  skipping.ownTick(1, statusOf(1), {});
  skipping.ownTick(4, statusOf(4), {});
  EXPECT_FALSE(skipping.inStep());
  EXPECT_EQ(skipping.skippedTicks(), 2u);
}

TEST(StandbyTracker, TakesOverOnlyFromASeenPrimaryThatHasGoneBeforeTheEnd) {
  StandbyTracker t;
  EXPECT_FALSE(t.shouldTakeOver(false, false));  // no primary seen yet: nobody to replace
  t.primaryStatus(statusOf(0), 1.0);
  EXPECT_FALSE(t.shouldTakeOver(true, false));  // it is there
  EXPECT_FALSE(t.shouldTakeOver(false, true));  // gone after the final status: the run is over
  EXPECT_TRUE(t.shouldTakeOver(false, false));
  t.tookOver(0, 0.0, 2.0, 1.5, 1e9);
  EXPECT_FALSE(t.shouldTakeOver(false, false));  // once
}

TEST(StandbyTracker, LongestGapSpansTheTakeOver) {
  StandbyTracker t;
  for (std::uint64_t k = 0; k <= 10; ++k) {
    t.ownTick(k, statusOf(k), twoVessels(k));
    t.primaryStatus(statusOf(k), 1.0 + 0.05 * static_cast<double>(k));
    for (const auto& a : twoVessels(k)) t.primaryAssignment(a);
  }
  // The primary dies after tick 10; the world waits at tick 10 for the lease (~10 s).
  t.ownTick(11, statusOf(11), twoVessels(11));
  ASSERT_TRUE(t.shouldTakeOver(false, false));
  t.tookOver(11, 0.55, 12.0, 11.9, 1e9);
  t.published(11, 12.0);
  t.ownTick(12, statusOf(12), twoVessels(12));
  t.published(12, 12.05);
  t.published(12, 12.06);  // a repeat of a tick is no step
  EXPECT_TRUE(t.tookOver());
  EXPECT_EQ(t.longestGapTicks(), 1u);  // no tick went without an assignment
  EXPECT_NEAR(t.longestGapWall_s(), 12.0 - 1.5, 1e-9);
  EXPECT_EQ(t.mismatches(), 0u);
  EXPECT_TRUE(t.seamless());
  const std::string json = t.toJson();
  EXPECT_NE(json.find("\"took_over\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"seamless\": true"), std::string::npos) << json;
}

msg::FleetAssignment fleetOf(std::uint64_t tick) {
  msg::FleetAssignment fleet;
  fleet.tick(tick);
  fleet.assignments(twoVessels(tick));
  return fleet;
}

TEST(StandbyTracker, APrimaryKilledBetweenItsFleetAssignmentAndItsStatusLeftNoGap) {
  StandbyTracker t;
  for (std::uint64_t k = 0; k <= 10; ++k) {
    t.ownTick(k, statusOf(k), twoVessels(k));
    t.primaryFleetAssignment(fleetOf(k), 1.0 + 0.05 * static_cast<double>(k));
    t.primaryStatus(statusOf(k), 1.0 + 0.05 * static_cast<double>(k));
  }
  EXPECT_EQ(t.comparedAssignments(), 22u);  // every entry of the fleet samples
  // Tick 11: the agents got their assignments, the world and the standby no hunt status.
  t.ownTick(11, statusOf(11), twoVessels(11));
  t.primaryFleetAssignment(fleetOf(11), 1.55);
  t.ownTick(12, statusOf(12), twoVessels(12));
  t.tookOver(12, 0.6, 12.0, 11.9, 1e9);
  t.published(12, 12.0);
  EXPECT_EQ(t.longestGapTicks(), 1u);
  EXPECT_EQ(t.mismatches(), 0u);
  EXPECT_TRUE(t.seamless());
}

TEST(StandbyTracker, TheTakeOverRepeatsTheStatusesFromThePrimarysLastOn) {
  StandbyTracker t;
  for (std::uint64_t k = 0; k <= 10; ++k) {
    t.ownTick(k, statusOf(k), twoVessels(k));
    t.primaryStatus(statusOf(k), 1.0 + 0.05 * static_cast<double>(k));
  }
  // Tick 11 reached the agents, its status nobody; tick 12 is the take-over's own.
  t.ownTick(11, statusOf(11), twoVessels(11));
  t.primaryFleetAssignment(fleetOf(11), 1.55);
  t.ownTick(12, statusOf(12), twoVessels(12));
  std::vector<std::uint64_t> ticks;
  for (const msg::HuntStatus& s : t.statusesToRepeat(12)) ticks.push_back(s.tick());
  // Tick 10 too: the world may have lost it with the primary.
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{10, 11}));
  EXPECT_EQ(t.statusesToRepeat(12).back(), statusOf(11));
}

TEST(StandbyTracker, TheStatusesToRepeatStayWithinTheCompareWindow) {
  StandbyTracker t;
  // A primary whose statuses never arrived: the standby keeps the newest 64 ticks' alone.
  for (std::uint64_t k = 0; k <= 500; ++k) t.ownTick(k, statusOf(k), {});
  const std::vector<msg::HuntStatus> repeated = t.statusesToRepeat(500);
  ASSERT_FALSE(repeated.empty());
  EXPECT_EQ(repeated.front().tick(), 500u - 64u);
  EXPECT_EQ(repeated.back().tick(), 499u);
}

TEST(StandbyTracker, AFleetAssignmentThatDiffersIsAMismatch) {
  StandbyTracker t;
  t.ownTick(0, statusOf(0), twoVessels(0));
  msg::FleetAssignment fleet = fleetOf(0);
  fleet.assignments()[1] = assignmentOf(0, 2, 0);  // the primary gave vessel 2 slot 0
  t.primaryFleetAssignment(fleet, 1.0);
  EXPECT_EQ(t.mismatches(), 1u);
  EXPECT_EQ(t.firstMismatchTick(), 0u);
}

TEST(StandbyTracker, AGapOfTicksIsNotSeamless) {
  StandbyTracker t;
  t.ownTick(0, statusOf(0), {});
  t.primaryStatus(statusOf(0), 1.0);
  t.ownTick(1, statusOf(1), {});
  t.primaryStatus(statusOf(1), 1.1);
  t.ownTick(2, statusOf(2), {});
  t.ownTick(3, statusOf(3), {});
  t.tookOver(3, 0.15, 3.0, 3.0, 1e9);
  t.published(3, 3.0);  // tick 2 was never published by anyone
  EXPECT_EQ(t.longestGapTicks(), 2u);
  EXPECT_FALSE(t.seamless());
}

}  // namespace
}  // namespace usv::node
