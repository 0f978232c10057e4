#pragma once
// SIGINT / SIGTERM ask the process to stop; loops poll stopRequested() and end cleanly.

namespace usv::node {

void installStopHandlers();
bool stopRequested();

}  // namespace usv::node
