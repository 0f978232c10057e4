#include "usv/node/shutdown.hpp"

#include <semaphore.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

namespace usv::node {
namespace {
std::atomic<bool> g_stop{false};
// sem_post is async-signal-safe: the handler posts, a thread notifies the waiters.
sem_t g_stop_posted;
std::mutex g_waiters_mutex;
std::vector<std::weak_ptr<dds::WakeSignal>> g_waiters;

extern "C" void onStopSignal(int) {
  g_stop.store(true);
  sem_post(&g_stop_posted);
}

void wakeWaiters() {
  const std::lock_guard<std::mutex> lock(g_waiters_mutex);
  for (const auto& waiter : g_waiters) {
    if (auto signal = waiter.lock()) signal->notify();
  }
}
}  // namespace

void installStopHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    sem_init(&g_stop_posted, 0, 0);
    std::thread([] {
      for (;;) {
        while (sem_wait(&g_stop_posted) != 0) {
        }
        wakeWaiters();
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

void wakeOnStop(const std::shared_ptr<dds::WakeSignal>& signal) {
  {
    const std::lock_guard<std::mutex> lock(g_waiters_mutex);
    g_waiters.erase(std::remove_if(g_waiters.begin(), g_waiters.end(),
                                   [](const std::weak_ptr<dds::WakeSignal>& w) { return w.expired(); }),
                    g_waiters.end());
    g_waiters.push_back(signal);
  }
  if (stopRequested()) signal->notify();
}

void exitIfTeardownHangs(int status, std::chrono::seconds limit) {
  std::thread([status, limit] {
    std::this_thread::sleep_for(limit);
    std::fprintf(stderr, "DDS teardown did not finish in %lld s; exiting with status %d\n",
                 static_cast<long long>(limit.count()), status);
    std::_Exit(status);
  }).detach();
}

}  // namespace usv::node
