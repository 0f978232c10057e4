// Participant::withdrawReaders: a writer stops waiting for acknowledgments from a reader
// whose process withdrew its readers and then went silent (silent_reader.cpp), while a
// silent reader that did not withdraw is still waited for.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <vector>

#include "component_support.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/topics.hpp"

extern char** environ;

namespace usv {
namespace {

using namespace std::chrono_literals;

/// Runs silent_reader; kills it (SIGKILL) when the test is over.
class SilentReader {
 public:
  explicit SilentReader(bool withdraw) {
    std::vector<std::string> args = {USV_SILENT_READER, test::sourcePath("deploy/profiles/localhost.xml")};
    if (withdraw) args.emplace_back("--withdraw");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~SilentReader() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }
  /// Blocks until the process has stopped itself (true) or ended (false).
  bool waitUntilSilent() {
    int status = 0;
    if (waitpid(pid_, &status, WUNTRACED) != pid_) return false;
    if (WIFSTOPPED(status)) return true;
    pid_ = -1;  // it ended: nothing to kill
    return false;
  }

 private:
  pid_t pid_ = -1;
};

/// Writes tick 1, the status the reader waits for, and waits until the reader has stopped.
testing::AssertionResult firstStatusThenSilence(dds::Publisher<dds::RunStatusTopic>& statuses, SilentReader& reader) {
  if (!reader.started()) return testing::AssertionFailure() << "silent_reader did not start";
  if (!statuses.waitForMatched(1, 30s)) return testing::AssertionFailure() << "silent_reader did not match in 30 s";
  msg::RunStatus status;
  status.tick(1);
  if (!statuses.write(status)) return testing::AssertionFailure() << "tick 1 was not written";
  if (!reader.waitUntilSilent()) {
    return testing::AssertionFailure() << "silent_reader ended instead of stopping (see its output)";
  }
  return testing::AssertionSuccess();
}

/// Writes a status the reader takes, waits until it is silent, then writes one it cannot
/// acknowledge; returns whether the writer then saw every reader acknowledge within `bound`.
bool acknowledgedAfterTheReaderWentSilent(bool withdraw, std::chrono::milliseconds bound) {
  dds::Participant participant(test::localhostOptions(), "writer");
  dds::Publisher<dds::RunStatusTopic> statuses(participant, 1);
  SilentReader reader(withdraw);
  EXPECT_TRUE(firstStatusThenSilence(statuses, reader));
  msg::RunStatus status;
  status.tick(2);
  EXPECT_TRUE(statuses.write(status));
  return statuses.waitForAcknowledgments(bound);
}

TEST(WithdrawReaders, AWriterStopsWaitingForAReaderThatWithdrewBeforeGoingSilent) {
  EXPECT_TRUE(acknowledgedAfterTheReaderWentSilent(true, 20s));
}

TEST(WithdrawReaders, AReaderThatWentSilentWithoutWithdrawingIsStillWaitedFor) {
  // The control: the writer cannot tell a silent reader from a slow one (lease 30 s).
  EXPECT_FALSE(acknowledgedAfterTheReaderWentSilent(false, 2s));
}

// A lock-step writer keeps every sample until every reader has it. A reader that went
// silent holds its writes up: the write says so on stderr, naming the topic, and gives up
// at its limit (shortened here from 120 s and 10 s).
TEST(LosslessWrites, AWriteHeldUpByASilentReaderSaysSoAndGivesUpAtItsLimit) {
  dds::DdsOptions options = test::localhostOptions();
  options.lossless_writers = true;
  dds::Participant participant(options, "writer");
  dds::Publisher<dds::RunStatusTopic> statuses(participant, 1);
  statuses.setLosslessWaitLimits({3000ms, 1000ms});
  SilentReader reader(false);
  ASSERT_TRUE(firstStatusThenSilence(statuses, reader));
  msg::RunStatus status;
  // The history holds losslessDepth samples the silent reader has not acknowledged (tick 1
  // among them if its acknowledgment was not sent before it stopped): the next write waits.
  const int depth = dds::losslessDepth(1);
  testing::internal::CaptureStderr();
  int tick = 2;
  bool written = true;
  auto waited = std::chrono::steady_clock::duration::zero();
  for (; tick <= depth + 2 && written; ++tick) {
    status.tick(static_cast<std::uint64_t>(tick));
    const auto started = std::chrono::steady_clock::now();
    written = statuses.write(status);
    waited = std::chrono::steady_clock::now() - started;
  }
  const std::string said = testing::internal::GetCapturedStderr();
  const int held_up_tick = tick - 1;
  EXPECT_TRUE(held_up_tick == depth + 1 || held_up_tick == depth + 2) << "held up at tick " << held_up_tick;
  EXPECT_FALSE(written);
  EXPECT_GE(waited, 3000ms);
  EXPECT_EQ(statuses.counters().writes_delayed, 1u);
  EXPECT_EQ(statuses.counters().writes_failed, 1u);
  EXPECT_NE(said.find("usv/run_status: a write has waited"), std::string::npos) << said;
  EXPECT_NE(said.find("usv/run_status: gave up a write after"), std::string::npos) << said;
}

}  // namespace
}  // namespace usv
