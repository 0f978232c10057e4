#pragma once
// Stopping a DDS process: wake signals notified on SIGINT / SIGTERM (usv/cli/stop_signal.hpp
// holds the flag and the handlers), and a watchdog over the DDS teardown.

#include <chrono>
#include <memory>

#include "usv/cli/stop_signal.hpp"
#include "usv/dds/wake_signal.hpp"

namespace usv::node {

/// Notifies `signal` when a stop is requested (at once if it already was). Kept until
/// the signal is destroyed.
void wakeOnStop(const std::shared_ptr<dds::WakeSignal>& signal);

/// Call once a process's work is done and its results are written, before its DDS
/// entities are destroyed: if tearing them down takes longer than `limit` (Fast DDS 2.9.1
/// was seen to hang there once in many runs), the process says so on stderr and exits
/// with `status` instead of hanging until run.sh's wall-clock limit.
void exitIfTeardownHangs(int status, std::chrono::seconds limit = std::chrono::seconds(10));

}  // namespace usv::node
