#pragma once
// WakeSignal: one condition a thread can block on while several sources (DDS readers,
// writers, the stop handler) announce that something changed. A waiter reads the
// generation, checks what it waits for, and blocks until the generation moves on, so a
// change between the check and the wait is never missed and nothing is polled.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace usv::dds {

class WakeSignal {
 public:
  using Clock = std::chrono::steady_clock;

  /// Something changed: wake every waiter.
  void notify() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    changed_.notify_all();
  }

  std::uint64_t generation() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }

  /// Blocks until the generation differs from `seen` or the deadline passes. True when
  /// something changed.
  bool waitChange(std::uint64_t seen, Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return generation_ != seen; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t generation_ = 0;
};

}  // namespace usv::dds
