// "Trust only the owner" (docs/topics.md section 6.9) without DDS: a topic bound to the
// first participant that writes it, released for another once the owner has gone.
#include <gtest/gtest.h>

#include "usv/dds/participant_binding.hpp"
#include "usv/dds/vessel_filter.hpp"

namespace usv {
namespace {

using dds::ParticipantBinding;
using Verdict = dds::ParticipantBinding::Verdict;

dds::ParticipantPrefix participant(std::uint8_t n) {
  dds::ParticipantPrefix p{};
  p[11] = n;
  return p;
}

TEST(ParticipantBinding, PrefixIsTheFirstTwelveBytesOfTheWriterGuid) {
  eprosima::fastdds::dds::InstanceHandle_t writer;
  for (std::uint8_t i = 0; i < 16; ++i) writer.value[i] = i;
  const dds::ParticipantPrefix p = dds::participantOf(writer);
  for (std::uint8_t i = 0; i < 12; ++i) EXPECT_EQ(p[i], i);
  EXPECT_EQ(dds::describeParticipant(p), "000102030405060708090a0b");
}

TEST(ParticipantBinding, FirstWriterOwnsAndStrangersAreRefused) {
  ParticipantBinding binding(true);
  binding.noteWriterMatched(participant(1), true);
  binding.noteWriterMatched(participant(2), true);
  EXPECT_EQ(binding.check(participant(1)), Verdict::kOwner);
  EXPECT_EQ(binding.check(participant(2)), Verdict::kStranger);
  EXPECT_EQ(binding.check(participant(1)), Verdict::kOwner);
  // The stranger leaving changes nothing.
  binding.noteWriterMatched(participant(2), false);
  EXPECT_EQ(binding.owner(), participant(1));
  EXPECT_EQ(binding.releases(), 0u);
}

TEST(ParticipantBinding, ReleasedOnlyOnceEveryWriterOfTheOwnerHasGone) {
  ParticipantBinding binding(true);
  // A coordinator has two writers (assignment, hunt status) on one participant.
  binding.noteWriterMatched(participant(1), true);
  binding.noteWriterMatched(participant(1), true);
  binding.noteWriterMatched(participant(3), true);
  ASSERT_TRUE(binding.bind(participant(1)));
  binding.noteWriterMatched(participant(1), false);
  EXPECT_EQ(binding.check(participant(3)), Verdict::kStranger);
  EXPECT_TRUE(binding.present(participant(1)));
  binding.noteWriterMatched(participant(1), false);
  EXPECT_FALSE(binding.present(participant(1)));
  EXPECT_FALSE(binding.owner().has_value());
  EXPECT_EQ(binding.releases(), 1u);
  // The restarted coordinator is taken; the old one would now be a stranger.
  EXPECT_EQ(binding.check(participant(3)), Verdict::kOwner);
  EXPECT_EQ(binding.check(participant(1)), Verdict::kStranger);
}

TEST(Succession, TheOneInChargeIsTakenTheNextHeldAndAStrangerGoneRefused) {
  auto binding = std::make_shared<ParticipantBinding>(true);
  dds::Succession succession(binding);
  using V = dds::Succession::Verdict;
  binding->noteWriterMatched(participant(1), true);  // the primary
  binding->noteWriterMatched(participant(2), true);  // a standby
  EXPECT_EQ(succession.check(participant(1)), V::kTake);
  EXPECT_EQ(succession.check(participant(2)), V::kHold) << "there, but another is in charge";
  EXPECT_EQ(succession.inChargeSoFar(), 1u);
  binding->noteWriterMatched(participant(1), false);  // the primary has gone
  EXPECT_EQ(succession.check(participant(2)), V::kTake) << "the next one in charge";
  EXPECT_EQ(succession.inChargeSoFar(), 2u);
  EXPECT_EQ(succession.check(participant(1)), V::kTake) << "its last samples, after it went";
  EXPECT_EQ(succession.check(participant(3)), V::kRefuse) << "never matched, never in charge";
}

TEST(ParticipantBinding, WithoutRebindTheOwnerStaysBoundAfterItHasGone) {
  ParticipantBinding binding(false);  // the world: never replaced during a run
  binding.noteWriterMatched(participant(1), true);
  ASSERT_TRUE(binding.bind(participant(1)));
  binding.noteWriterMatched(participant(1), false);
  EXPECT_EQ(binding.owner(), participant(1));
  EXPECT_FALSE(binding.present(participant(1)));
  EXPECT_EQ(binding.check(participant(2)), Verdict::kStranger);
}

// The id set of the command and recorder readers' filter fits Fast DDS's parameters
// (255 characters each, 100 of them).
TEST(VesselSetFilter, ParametersListEveryIdInChunksFastDdsCarries) {
  EXPECT_EQ(dds::vesselSetParameters({1, 2, 3}), std::vector<std::string>{"1,2,3"});
  std::vector<std::uint16_t> ids;
  for (std::uint16_t id = 60000; id < 60200; ++id) ids.push_back(id);
  const std::vector<std::string> parameters = dds::vesselSetParameters(ids);
  ASSERT_GT(parameters.size(), 1u);
  std::string joined;
  for (const std::string& p : parameters) {
    EXPECT_LE(p.size(), 255u);
    joined += (joined.empty() ? "" : ",") + p;
  }
  std::string expected;
  for (std::uint16_t id : ids) expected += (expected.empty() ? "" : ",") + std::to_string(id);
  EXPECT_EQ(joined, expected);
  std::vector<std::uint16_t> too_many(5000, 65535);
  EXPECT_THROW(dds::vesselSetParameters(too_many), std::invalid_argument);
}

}  // namespace
}  // namespace usv
