#pragma once
// Gates that spare a waiting thread the wake-ups after which it would find its tick still
// incomplete.
//
// AnswerGate: a waiter that needs a whole set of answers (the lock-step world: every live
// vessel's command of tick k) is woken once, by the sample that completes the set, instead
// of once per sample. Readers ask the gate for each sample; only an awaited answer that
// leaves others still missing is let through without a wake. Anything else (another tick,
// an id not awaited, a second sample for an id, a completing answer) wakes the waiter, so
// a suppressed wake is always one after which the waiter would have found its set
// incomplete anyway.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "usv/dds/topics.hpp"

namespace usv::dds {

class AnswerGate {
 public:
  /// From now on the waiter waits for the answers of `tick` from `keys` (replacing what it
  /// waited for before).
  void expect(std::uint64_t tick, std::vector<InstanceKey> keys) {
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    const std::lock_guard<std::mutex> lock(mutex_);
    tick_ = tick;
    missing_ = std::move(keys);
    armed_ = true;
  }

  /// For a reader's sample of `key` answering `tick`: false when it is an awaited answer
  /// and others are still missing (the waiter need not wake); true otherwise.
  bool shouldWake(InstanceKey key, std::uint64_t tick) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!armed_ || tick != tick_) return true;
    const auto found = std::lower_bound(missing_.begin(), missing_.end(), key);
    if (found == missing_.end() || *found != key) return true;
    missing_.erase(found);
    return missing_.empty();
  }

  /// Ids still awaited for the expected tick (for tests and diagnostics).
  std::vector<InstanceKey> missing() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return missing_;
  }

 private:
  mutable std::mutex mutex_;
  bool armed_ = false;
  std::uint64_t tick_ = 0;
  std::vector<InstanceKey> missing_;
};

/// TickPairGate: a waiter that needs two samples of one tick from two readers (an agent: the
/// fleet state and its own assignment of tick k) is woken once, by whichever arrives second.
/// Each reader reports its sample's tick; the newest tick of each side only grows, so a
/// sample stamped too far ahead (a stranger's) can only cause wakes, never suppress one.
/// Both sides store, then load (sequentially consistent): of two samples arriving at once on
/// two threads, at least one sees the other and wakes.
class TickPairGate {
 public:
  /// The first half (the fleet state) of `tick` arrived: true when the second is already in.
  bool firstArrived(std::uint64_t tick) { return arrived(first_, second_, tick); }
  /// The second half (the assignment) of `tick` arrived: true when the first is already in.
  bool secondArrived(std::uint64_t tick) { return arrived(second_, first_, tick); }

 private:
  // Ticks are stored plus one, so that 0 means "nothing yet" and tick 0 can complete.
  static bool arrived(std::atomic<std::uint64_t>& own, const std::atomic<std::uint64_t>& other, std::uint64_t tick) {
    std::uint64_t newest = own.load();
    while (newest < tick + 1 && !own.compare_exchange_weak(newest, tick + 1)) {}
    return other.load() >= tick + 1;
  }
  std::atomic<std::uint64_t> first_{0};
  std::atomic<std::uint64_t> second_{0};
};

}  // namespace usv::dds
