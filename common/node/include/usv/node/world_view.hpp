#pragma once
// What a participant knows of the world: the newest vessel states, target state and run
// status received over DDS, and a wait for "every piece of tick k has arrived" that the
// lock-step agents and the coordinator use.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"

namespace usv::node {

class WorldView {
 public:
  WorldView(dds::Participant& participant, std::size_t fleet_size);

  /// Takes whatever has arrived. Older ticks never replace newer ones.
  void poll();
  /// True when the target and every listed vessel have a state of `tick` or later.
  bool completeFor(std::uint64_t tick, const std::vector<std::uint16_t>& vessel_ids) const;
  /// Polls until completeFor(tick, ids), the run finishes, a stop is requested or the
  /// timeout passes; calls keep_alive about every 100 ms while waiting. True when complete.
  bool waitForTick(std::uint64_t tick, const std::vector<std::uint16_t>& vessel_ids,
                   std::chrono::milliseconds timeout, const std::function<void()>& keep_alive);
  /// Waits for any new target state (real-time mode); false on timeout.
  bool waitForNews(std::chrono::milliseconds timeout);

  const std::map<std::uint16_t, msg::VesselState>& vessels() const { return vessels_; }
  const msg::VesselState* vessel(std::uint16_t id) const;
  const std::optional<msg::TargetState>& target() const { return target_; }
  const std::optional<msg::RunStatus>& runStatus() const { return run_status_; }
  bool finished() const { return run_status_ && run_status_->finished(); }

 private:
  dds::Subscriber<dds::VesselStateTopic> vessel_states_;
  dds::Subscriber<dds::TargetStateTopic> target_states_;
  dds::Subscriber<dds::RunStatusTopic> run_statuses_;
  std::map<std::uint16_t, msg::VesselState> vessels_;
  std::optional<msg::TargetState> target_;
  std::optional<msg::RunStatus> run_status_;
};

}  // namespace usv::node
