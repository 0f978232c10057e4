#pragma once
// SIGINT / SIGTERM ask the process to stop: stopRequested() turns true and every wake
// signal registered with wakeOnStop is notified, so a thread blocked on one wakes and ends
// cleanly.

#include <chrono>
#include <memory>

#include "usv/dds/wake_signal.hpp"

namespace usv::node {

void installStopHandlers();
bool stopRequested();
/// Notifies `signal` when a stop is requested (at once if it already was). Kept until
/// the signal is destroyed.
void wakeOnStop(const std::shared_ptr<dds::WakeSignal>& signal);

/// Call once a process's work is done and its results are written, before its DDS
/// entities are destroyed: if tearing them down takes longer than `limit` (Fast DDS 2.9.1
/// was seen to hang there once in many runs), the process says so on stderr and exits
/// with `status` instead of hanging until run.sh's wall-clock limit.
void exitIfTeardownHangs(int status, std::chrono::seconds limit = std::chrono::seconds(10));

/// Ends the process with `status` at once, leaving its DDS participant to the operating
/// system: call when the process's work is done and its own files are closed. Why: Fast
/// DDS 2.9.1 aborts (assertion at PDP.cpp:1140) when a peer's lease check fires while that
/// peer's orderly leave is being processed (remove_remote_participant clears the proxy
/// after cancelling its timer, which may already be waiting for the lock). Dozens of
/// participants leaving together at the end of a run, on a loaded machine, hit that race
/// and turn a good run into a crash. A participant that leaves silently triggers no such
/// removal in its peers: they are ending too, or see its lease run out.
[[noreturn]] void endProcessWithoutDdsTeardown(int status);

}  // namespace usv::node
