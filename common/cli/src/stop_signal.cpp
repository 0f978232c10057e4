#include "usv/cli/stop_signal.hpp"

#include <semaphore.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>
#include <vector>

namespace usv::cli {
namespace {
std::atomic<bool> g_stop{false};
// sem_post is async-signal-safe: the handler posts, a thread calls the listeners.
sem_t g_stop_posted;
std::mutex g_listeners_mutex;
std::vector<std::function<void()>> g_listeners;

extern "C" void onStopSignal(int) {
  g_stop.store(true);
  sem_post(&g_stop_posted);
}

void callListeners() {
  const std::lock_guard<std::mutex> lock(g_listeners_mutex);
  for (const auto& listener : g_listeners) listener();
}
}  // namespace

void installStopHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    sem_init(&g_stop_posted, 0, 0);
    std::thread([] {
      for (;;) {
        while (sem_wait(&g_stop_posted) != 0) {}
        callListeners();
      }
    }).detach();
  });
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() { return g_stop.load(); }

void onStopRequested(std::function<void()> listener) {
  {
    const std::lock_guard<std::mutex> lock(g_listeners_mutex);
    g_listeners.push_back(listener);
  }
  if (stopRequested()) listener();
}

}  // namespace usv::cli
