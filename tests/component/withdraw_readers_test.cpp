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

/// Writes a status the reader takes, waits until it is silent, then writes one it cannot
/// acknowledge; returns whether the writer then saw every reader acknowledge within `bound`.
bool acknowledgedAfterTheReaderWentSilent(bool withdraw, std::chrono::milliseconds bound) {
  dds::Participant participant(test::localhostOptions(), "writer");
  dds::Publisher<dds::RunStatusTopic> statuses(participant, 1);
  SilentReader reader(withdraw);
  EXPECT_TRUE(reader.started());
  EXPECT_TRUE(statuses.waitForMatched(1, 30s));
  msg::RunStatus status;
  status.tick(1);
  EXPECT_TRUE(statuses.write(status));
  EXPECT_TRUE(reader.waitUntilSilent()) << "silent_reader ended instead of stopping (see its output)";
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

}  // namespace
}  // namespace usv
