#pragma once
// SIGINT / SIGTERM ask the process to stop: stopRequested() turns true and every listener
// added with onStopRequested is called (from an ordinary thread, not the signal handler),
// so a thread blocked on a condition can be woken and end cleanly.

#include <functional>

namespace usv::cli {

void installStopHandlers();
bool stopRequested();
/// Calls `listener` when a stop is requested (at once if it already was). Listeners are
/// kept for the life of the process: add one per kind of waiter, not one per wait.
void onStopRequested(std::function<void()> listener);

}  // namespace usv::cli
