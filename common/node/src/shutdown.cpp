#include "usv/node/shutdown.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

namespace usv::node {
namespace {
std::mutex g_waiters_mutex;
std::vector<std::weak_ptr<dds::WakeSignal>> g_waiters;

void wakeWaiters() {
  const std::lock_guard<std::mutex> lock(g_waiters_mutex);
  for (const auto& waiter : g_waiters) {
    if (auto signal = waiter.lock()) signal->notify();
  }
}
}  // namespace

void wakeOnStop(const std::shared_ptr<dds::WakeSignal>& signal) {
  static std::once_flag once;
  std::call_once(once, [] { cli::onStopRequested(wakeWaiters); });
  {
    const std::lock_guard<std::mutex> lock(g_waiters_mutex);
    g_waiters.erase(std::remove_if(g_waiters.begin(), g_waiters.end(),
                                   [](const std::weak_ptr<dds::WakeSignal>& w) { return w.expired(); }),
                    g_waiters.end());
    g_waiters.push_back(signal);
  }
  if (cli::stopRequested()) signal->notify();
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
