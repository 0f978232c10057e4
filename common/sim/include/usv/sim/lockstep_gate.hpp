#pragma once
// Lock-step bookkeeping of the world: tick k+1 is simulated only when every live vessel
// has answered tick k. Time is passed in (seconds on any monotonic clock) so the gate is
// testable without waiting.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace usv::sim {

class LockStepGate {
 public:
  LockStepGate(const std::vector<std::uint16_t>& vessel_ids, double now_s);

  /// Records that the vessel answered `tick`. Unknown ids are ignored (returns false).
  bool recordAnswer(std::uint16_t vessel_id, std::uint64_t tick, double now_s);
  void markLost(std::uint16_t vessel_id);
  bool isLost(std::uint16_t vessel_id) const;

  /// True when every vessel that is not lost has answered `tick` (or a later one).
  bool complete(std::uint64_t tick) const;
  /// Live vessels that have not answered `tick` yet.
  std::vector<std::uint16_t> waitingFor(std::uint64_t tick) const;
  /// A new tick has been published: nobody can be silent about it before now.
  void tickPublished(double now_s) { tick_published_s_ = now_s; }
  /// Live vessels not heard from for longer than timeout_s (counted from the later of their
  /// last answer and the publication of the tick they owe).
  std::vector<std::uint16_t> silentFor(double timeout_s, double now_s) const;
  std::size_t liveCount() const;

 private:
  struct Peer {
    std::optional<std::uint64_t> last_tick;
    double last_heard_s = 0.0;
    bool lost = false;
  };
  std::map<std::uint16_t, Peer> peers_;
  double tick_published_s_ = -1e300;
};

}  // namespace usv::sim
