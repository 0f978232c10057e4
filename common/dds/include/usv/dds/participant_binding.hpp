#pragma once
// ParticipantBinding: "trust only the owner" without DDS-Security (docs/topics.md section
// 6.9). A topic is taken from one participant, the first whose sample is seen (or the one
// named by bind()); samples from any other participant are refused while the owner is
// there. With rebind_when_gone, once every matched writer of the owner has gone (a
// coordinator that died and was restarted), the binding is released and the next
// participant that writes becomes the owner.
//
// The participant of a writer is its GUID prefix, the first 12 bytes of the GUID: every
// writer of one process shares it.

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include <fastdds/dds/common/InstanceHandle.hpp>

namespace usv::dds {

using ParticipantPrefix = std::array<std::uint8_t, 12>;

/// The participant (GUID prefix) of a writer's instance handle.
inline ParticipantPrefix participantOf(const eprosima::fastdds::dds::InstanceHandle_t& writer) {
  ParticipantPrefix prefix{};
  std::memcpy(prefix.data(), writer.value, prefix.size());
  return prefix;
}

/// The prefix as hex, as in describeWriter.
inline std::string describeParticipant(const ParticipantPrefix& prefix) {
  static const char* const kHex = "0123456789abcdef";
  std::string text;
  for (std::uint8_t b : prefix) {
    text += kHex[b >> 4];
    text += kHex[b & 15];
  }
  return text;
}

class ParticipantBinding {
 public:
  enum class Verdict {
    kOwner,     ///< from the owner (bound now if nothing was bound yet)
    kStranger,  ///< from another participant while the owner is there: refuse it
  };

  explicit ParticipantBinding(bool rebind_when_gone) : rebind_when_gone_(rebind_when_gone) {}

  /// For ReaderOptions::on_writer_matched of every reader of the bound topics (any thread).
  void noteWriterMatched(const ParticipantPrefix& participant, bool matched) {
    const std::lock_guard<std::mutex> lock(mutex_);
    int& count = matched_writers_[participant];
    count += matched ? 1 : -1;
    if (count <= 0) {
      matched_writers_.erase(participant);
      if (rebind_when_gone_ && owner_ && *owner_ == participant) {
        owner_.reset();
        ++releases_;
      }
    }
  }

  /// The verdict on a sample from `participant`; binds it when nothing is bound.
  Verdict check(const ParticipantPrefix& participant) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!owner_) owner_ = participant;
    return *owner_ == participant ? Verdict::kOwner : Verdict::kStranger;
  }

  /// Binds `participant` if nothing is bound; true when it is (now) the owner.
  bool bind(const ParticipantPrefix& participant) { return check(participant) == Verdict::kOwner; }

  std::optional<ParticipantPrefix> owner() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return owner_;
  }
  /// True while at least one writer of `participant` is matched with a reader of the topics.
  bool present(const ParticipantPrefix& participant) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return matched_writers_.count(participant) > 0;
  }
  /// How often the owner went away and the binding was released.
  std::uint64_t releases() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return releases_;
  }

 private:
  const bool rebind_when_gone_;
  mutable std::mutex mutex_;
  std::optional<ParticipantPrefix> owner_;
  std::map<ParticipantPrefix, int> matched_writers_;
  std::uint64_t releases_ = 0;
};

}  // namespace usv::dds
