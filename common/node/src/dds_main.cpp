#include "usv/node/dds_main.hpp"

#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/cli/stop_signal.hpp"

namespace usv::node {

int runDdsProcess(const char* program, int argc, char** argv,
                  const std::function<int(std::vector<std::string>& args, const dds::DdsOptions& dds_options)>& body) {
  cli::installStopHandlers();
  return cli::runProcess(program, [&] {
    std::vector<std::string> args = cli::toArgs(argc, argv);
    const dds::DdsOptions dds_options = dds::takeDdsFlags(args);
    return body(args, dds_options);
  });
}

}  // namespace usv::node
