// AnswerGate (common/dds/include/usv/dds/answer_gate.hpp): the lock-step world's run loop
// is woken by the command that completes a tick; every other sample still wakes it.
#include "usv/dds/answer_gate.hpp"

#include <gtest/gtest.h>

namespace {

using usv::dds::AnswerGate;

TEST(AnswerGate, OnlyTheAnswerThatCompletesTheTickWakes) {
  AnswerGate gate;
  gate.expect(5, {3, 1, 2});
  EXPECT_FALSE(gate.shouldWake(2, 5));
  EXPECT_FALSE(gate.shouldWake(1, 5));
  EXPECT_TRUE(gate.shouldWake(3, 5));
  EXPECT_TRUE(gate.missing().empty());
}

TEST(AnswerGate, WhatTheWaiterMustSeeWakesIt) {
  AnswerGate gate;
  EXPECT_TRUE(gate.shouldWake(1, 0)) << "before anything is expected";
  gate.expect(7, {1, 2, 3});
  EXPECT_TRUE(gate.shouldWake(1, 6)) << "a repeat of an earlier tick";
  EXPECT_TRUE(gate.shouldWake(1, 8)) << "a tick not published yet";
  EXPECT_TRUE(gate.shouldWake(9, 7)) << "a vessel not waited for (lost, coming back)";
  EXPECT_FALSE(gate.shouldWake(2, 7));
  EXPECT_TRUE(gate.shouldWake(2, 7)) << "a second sample for an answered vessel (another writer)";
  EXPECT_EQ(gate.missing(), (std::vector<usv::dds::InstanceKey>{1, 3}));
}

TEST(AnswerGate, ANewTickReplacesWhatWasAwaited) {
  AnswerGate gate;
  gate.expect(1, {1, 2});
  EXPECT_FALSE(gate.shouldWake(1, 1));
  gate.expect(2, {2, 2, 1});  // duplicates count once
  EXPECT_TRUE(gate.shouldWake(2, 1)) << "the old tick's answer";
  EXPECT_FALSE(gate.shouldWake(1, 2));
  EXPECT_TRUE(gate.shouldWake(2, 2));
}

TEST(AnswerGate, ASingleAwaitedAnswerWakesAndNothingAwaitedWakesForEverything) {
  AnswerGate gate;
  gate.expect(3, {4});
  EXPECT_TRUE(gate.shouldWake(4, 3));
  gate.expect(4, {});
  EXPECT_TRUE(gate.shouldWake(4, 4));
}

}  // namespace

namespace {

using usv::dds::TickPairGate;

TEST(TickPairGate, TheSecondHalfOfATickWakesWhicheverItIs) {
  TickPairGate gate;
  EXPECT_FALSE(gate.firstArrived(0));
  EXPECT_TRUE(gate.secondArrived(0)) << "tick 0 completes like any other";
  EXPECT_FALSE(gate.secondArrived(1)) << "the assignment before the fleet state";
  EXPECT_TRUE(gate.firstArrived(1));
  EXPECT_FALSE(gate.firstArrived(2));
  EXPECT_TRUE(gate.secondArrived(2));
}

TEST(TickPairGate, ASampleFarAheadCanOnlyAddWakes) {
  TickPairGate gate;
  EXPECT_FALSE(gate.firstArrived(1'000'000)) << "a stranger's fleet state";
  EXPECT_TRUE(gate.secondArrived(3)) << "the real assignment still wakes";
  EXPECT_TRUE(gate.secondArrived(4));
  EXPECT_TRUE(gate.firstArrived(2)) << "an older tick lowers nothing (and wakes, harmlessly)";
  EXPECT_TRUE(gate.secondArrived(5));
}

}  // namespace
