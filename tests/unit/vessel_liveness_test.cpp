// The lock-step gate and the lost rule (docs/topics.md section 6), without DDS.
#include <gtest/gtest.h>

#include "usv/sim/vessel_liveness.hpp"

namespace usv {
namespace {

using sim::CommandVerdict;
using sim::VesselLiveness;

sim::WriterKey writer(std::uint8_t n) {
  sim::WriterKey key{};
  key[15] = n;
  return key;
}

std::vector<std::uint16_t> ids(const std::vector<sim::LostVessel>& lost) {
  std::vector<std::uint16_t> out;
  for (const auto& l : lost) out.push_back(l.id);
  return out;
}

TEST(VesselLiveness, WaitsForEveryLiveVessel) {
  VesselLiveness gate({1, 2, 3}, true, 20.0);
  EXPECT_FALSE(gate.complete(0));
  EXPECT_EQ(gate.onCommand(1, 0, writer(1), 0, 0.1), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.onCommand(2, 0, writer(2), 0, 0.1), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.waitingFor(0), (std::vector<std::uint16_t>{3}));
  gate.markLost(3);
  EXPECT_TRUE(gate.complete(0));
  EXPECT_FALSE(gate.complete(1));
  EXPECT_EQ(gate.onCommand(7, 0, writer(7), 0, 0.2), CommandVerdict::kUnknownVessel);
  EXPECT_EQ(gate.liveCount(), 2u);
}

TEST(VesselLiveness, TicksAreJudgedAgainstThePublishedOne) {
  VesselLiveness gate({1}, true, 20.0);
  EXPECT_EQ(gate.onCommand(1, 5, writer(1), 4, 0.0), CommandVerdict::kFuture);
  EXPECT_EQ(gate.onCommand(1, 4, writer(1), 4, 0.0), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.onCommand(1, 4, writer(1), 4, 0.1), CommandVerdict::kRepeat);
  EXPECT_EQ(gate.onCommand(1, 3, writer(1), 4, 0.1), CommandVerdict::kRepeat);
}

TEST(VesselLiveness, OnlyTheOwnerAnswersForItsVessel) {
  VesselLiveness gate({2}, true, 20.0);
  EXPECT_EQ(gate.onCommand(2, 0, writer(1), 0, 0.0), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.onCommand(2, 1, writer(9), 1, 0.0), CommandVerdict::kForeignWriter);
  EXPECT_FALSE(gate.complete(1));
  // The stranger leaves: its going changes nothing for vessel 2.
  gate.onWriterGone(writer(9));
  EXPECT_TRUE(gate.takeNewlyLost(1.0, 1).empty());
  EXPECT_EQ(gate.onCommand(2, 1, writer(1), 1, 1.0), CommandVerdict::kAnswer);
  EXPECT_TRUE(gate.complete(1));
}

TEST(VesselLiveness, LockStepIgnoresLivelinessAndLosesAGoneProcess) {
  VesselLiveness gate({1, 2}, true, 20.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  gate.onCommand(2, 0, writer(2), 0, 0.0);
  gate.onWriterLivelinessLost(writer(1));  // a starved writer missed its lease
  EXPECT_TRUE(gate.takeNewlyLost(1.0, 1).empty());
  gate.onWriterGone(writer(2));  // its participant left
  const auto lost = gate.takeNewlyLost(1.0, 1);
  ASSERT_EQ(ids(lost), (std::vector<std::uint16_t>{2}));
  EXPECT_EQ(lost[0].reason, "process gone");
  EXPECT_TRUE(gate.isLost(2));
  EXPECT_EQ(gate.waitingFor(1), (std::vector<std::uint16_t>{1}));
}

TEST(VesselLiveness, RealTimeLosesAVesselWhoseWriterLeaseExpired) {
  VesselLiveness gate({1}, false, 20.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  gate.onWriterLivelinessLost(writer(1));
  const auto lost = gate.takeNewlyLost(0.6, 0);
  ASSERT_EQ(ids(lost), (std::vector<std::uint16_t>{1}));
  EXPECT_EQ(lost[0].reason, "liveliness");
  // It writes again: back in the hunt.
  EXPECT_EQ(gate.onCommand(1, 30, writer(1), 31, 2.0), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.takeReadmitted(), (std::vector<std::uint16_t>{1}));
  EXPECT_FALSE(gate.isLost(1));
}

TEST(VesselLiveness, SilenceCountsFromThePublicationOfTheOwedTick) {
  VesselLiveness gate({1, 2}, true, 20.0);
  gate.onCommand(1, 0, writer(1), 0, 1.0);
  gate.onCommand(2, 0, writer(2), 0, 1.0);
  // A long wait (e.g. for a straggler at start-up) before tick 1 is published is not silence.
  gate.onTickPublished(50.0);
  EXPECT_TRUE(gate.takeNewlyLost(60.0, 1).empty());
  gate.onCommand(1, 1, writer(1), 1, 65.0);
  const auto lost = gate.takeNewlyLost(71.0, 1);
  ASSERT_EQ(ids(lost), (std::vector<std::uint16_t>{2}));
  EXPECT_EQ(lost[0].reason, "silent");
  // Vessel 1 answered tick 1 and waits: waiting is not silence.
  EXPECT_TRUE(gate.takeNewlyLost(200.0, 1).empty());
}

TEST(VesselLiveness, AVesselNobodyAnsweredForIsNotSilent) {
  VesselLiveness gate({1}, true, 1.0);
  EXPECT_TRUE(gate.takeNewlyLost(100.0, 0).empty());
}

TEST(VesselLiveness, ASilentVesselThatAnswersAgainIsReadmitted) {
  VesselLiveness gate({1}, true, 5.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  gate.onTickPublished(0.0);
  EXPECT_EQ(ids(gate.takeNewlyLost(10.0, 1)), (std::vector<std::uint16_t>{1}));
  EXPECT_TRUE(gate.complete(1));  // lost: not waited for
  // SIGCONT: it repeats its old answer. Tick 3 went out with the vessel lost (no point for
  // it), so it is waited for again from tick 4 on.
  EXPECT_EQ(gate.onCommand(1, 0, writer(1), 3, 11.0), CommandVerdict::kRepeat);
  EXPECT_EQ(gate.takeReadmitted(), (std::vector<std::uint16_t>{1}));
  EXPECT_TRUE(gate.complete(3));
  EXPECT_FALSE(gate.complete(4));
  gate.onTickPublished(12.0);
  EXPECT_TRUE(gate.takeNewlyLost(13.0, 4).empty());
  EXPECT_EQ(gate.onCommand(1, 4, writer(1), 4, 13.1), CommandVerdict::kAnswer);
  EXPECT_TRUE(gate.complete(4));
}

TEST(VesselLiveness, AVesselReadmittedWithinTheTickItWasLostInStillOwesThatTick) {
  VesselLiveness gate({1}, true, 5.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  gate.onTickPublished(0.0);
  EXPECT_EQ(ids(gate.takeNewlyLost(10.0, 1)), (std::vector<std::uint16_t>{1}));
  // Tick 1 had gone out with the vessel active (it has a point): its answer is awaited.
  EXPECT_EQ(gate.onCommand(1, 0, writer(1), 1, 11.0), CommandVerdict::kRepeat);
  EXPECT_EQ(gate.takeReadmitted(), (std::vector<std::uint16_t>{1}));
  EXPECT_FALSE(gate.complete(1));
  EXPECT_EQ(gate.onCommand(1, 1, writer(1), 1, 11.1), CommandVerdict::kAnswer);
  EXPECT_TRUE(gate.complete(1));
}

TEST(VesselLiveness, ARestartedAgentTakesOverOnceTheOldOneIsGone) {
  VesselLiveness gate({1}, true, 20.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  // The new process writes before the old one is known to be gone: refused.
  EXPECT_EQ(gate.onCommand(1, 1, writer(5), 1, 0.5), CommandVerdict::kForeignWriter);
  gate.onWriterGone(writer(1));
  EXPECT_EQ(ids(gate.takeNewlyLost(1.0, 1)), (std::vector<std::uint16_t>{1}));
  EXPECT_EQ(gate.onCommand(1, 1, writer(5), 1, 1.5), CommandVerdict::kAnswer);
  EXPECT_EQ(gate.takeReadmitted(), (std::vector<std::uint16_t>{1}));
  EXPECT_EQ(gate.owner(1), writer(5));
  // A late sample of the gone writer changes nothing.
  EXPECT_EQ(gate.onCommand(1, 1, writer(1), 1, 1.6), CommandVerdict::kForeignWriter);
}

TEST(VesselLiveness, ARetiredVesselIsNeitherWaitedForNorLost) {
  VesselLiveness gate({1, 2}, true, 1.0);
  gate.onCommand(1, 0, writer(1), 0, 0.0);
  gate.onCommand(2, 0, writer(2), 0, 0.0);
  gate.markRetired(2);  // collided
  gate.onWriterGone(writer(2));
  EXPECT_TRUE(gate.takeNewlyLost(0.5, 1).empty());
  EXPECT_EQ(gate.waitingFor(1), (std::vector<std::uint16_t>{1}));
}

}  // namespace
}  // namespace usv
