#include "usv/node/shutdown.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace usv::node {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }
}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() { return g_stop.load(); }

void exitIfTeardownHangs(int status, std::chrono::seconds limit) {
  std::thread([status, limit] {
    std::this_thread::sleep_for(limit);
    std::fprintf(stderr, "DDS teardown did not finish in %lld s; exiting with status %d\n",
                 static_cast<long long>(limit.count()), status);
    std::_Exit(status);
  }).detach();
}

}  // namespace usv::node
