#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "usv/node/shutdown.hpp"

namespace usv {
namespace {

TEST(TeardownWatchdog, AHangingTeardownEndsWithTheRunsStatus) {
  // The work is done with status 7, then "teardown" never returns: the process must
  // still end, with 7, and say why.
  EXPECT_EXIT(
      {
        node::exitIfTeardownHangs(7, std::chrono::seconds(1));
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(60));
      },
      ::testing::ExitedWithCode(7), "DDS teardown did not finish in 1 s; exiting with status 7");
}

TEST(TeardownWatchdog, AQuickTeardownKeepsItsOwnExit) {
  EXPECT_EXIT(
      {
        node::exitIfTeardownHangs(7, std::chrono::seconds(30));
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace usv
