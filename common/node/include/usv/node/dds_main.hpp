#pragma once
// The set-up and the end every DDS process's main() shares.

#include <functional>
#include <string>
#include <vector>

#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/node/shutdown.hpp"

namespace usv::node {

/// The start of a DDS process: SIGINT/SIGTERM handlers, the exit-code policy
/// (cli::runProcess: 2 bad input, 1 other errors) and the DDS flags (--dds-profile,
/// --domain, --secure, ...) taken out of the arguments; `body` parses the rest (args[0] is
/// the program) and returns the exit status.
int runDdsProcess(const char* program, int argc, char** argv,
                  const std::function<int(std::vector<std::string>& args, const dds::DdsOptions& dds_options)>& body);

/// The end of a DDS process: builds the node (`make_node` returns it by value), runs it,
/// arms the teardown watchdog before the node's DDS entities are destroyed (Fast DDS 2.9.1
/// was seen to hang there over a lossy link), then ends the process without the
/// participant's teardown (dds::endProcessWithoutTeardown says why).
template <class MakeNode>
[[noreturn]] void runNodeThenEnd(MakeNode&& make_node) {
  int status = 0;
  {
    auto node = make_node();
    status = node.run();
    exitIfTeardownHangs(status);
  }  // the node's files are closed here
  dds::endProcessWithoutTeardown(status);
}

}  // namespace usv::node
