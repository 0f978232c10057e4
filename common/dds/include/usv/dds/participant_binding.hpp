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
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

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

/// Topics that one participant in charge writes at a time, the next once it has gone (a
/// restarted coordinator, a standby taking over): whether to take a sample, hold it, or
/// refuse it. The binding (rebind_when_gone) follows the writers' matches; one that was in
/// charge may still deliver its last samples after it has gone. Not thread-safe: one
/// thread checks (the binding itself may be fed from any).
class Succession {
 public:
  enum class Verdict {
    kTake,    ///< from the participant in charge, or from one that was
    kHold,    ///< from another one still there: in charge once the current one has gone?
    kRefuse,  ///< from one that has gone and never was in charge
  };

  explicit Succession(std::shared_ptr<ParticipantBinding> binding) : binding_(std::move(binding)) {}

  /// The verdict on a sample from `participant`; with nobody in charge, a participant still
  /// there takes charge.
  Verdict check(const ParticipantPrefix& participant) {
    if (!binding_->owner() && binding_->present(participant) && binding_->bind(participant)) {
      in_charge_so_far_.insert(participant);
    }
    if (binding_->owner() == participant || in_charge_so_far_.count(participant) > 0) return Verdict::kTake;
    return binding_->present(participant) ? Verdict::kHold : Verdict::kRefuse;
  }
  /// How many participants have been in charge.
  std::size_t inChargeSoFar() const { return in_charge_so_far_.size(); }

 private:
  std::shared_ptr<ParticipantBinding> binding_;
  std::set<ParticipantPrefix> in_charge_so_far_;
};

}  // namespace usv::dds
