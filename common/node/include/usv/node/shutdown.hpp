#pragma once
// SIGINT / SIGTERM ask the process to stop; loops poll stopRequested() and end cleanly.

#include <chrono>

namespace usv::node {

void installStopHandlers();
bool stopRequested();

/// Call once a process's work is done and its results are written, before its DDS
/// entities are destroyed: if tearing them down takes longer than `limit` (Fast DDS 2.9.1
/// was seen to hang there once in many runs), the process says so on stderr and exits
/// with `status` instead of hanging until run.sh's wall-clock limit.
void exitIfTeardownHangs(int status, std::chrono::seconds limit = std::chrono::seconds(10));

}  // namespace usv::node
