// usv_world: the world simulator process.
#include <filesystem>
#include <iostream>

#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"
#include "world_node.hpp"

namespace usv {
namespace {
// Inside namespace usv, `dds::` is ours; Fast DDS declares a global ::dds too.
int runWorld(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_world", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_world",
                             "Simulates every vessel and the target (3-DOF, Eq. 3), applies the agents' commands,\n"
                             "detects collisions on the true obstacle shapes and decides the run's outcome.\n"
                             "Lock-step mode: tick k+1 is simulated once every live agent has answered tick k.");
        cli.option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
            .option("out", "DIR", "run folder: result.json and trajectory.csv are written here", ".")
            .option("progress-interval", "SECONDS", "wall time between progress lines", "1")
            .option("expect-readers", "N",
                    "before the first tick, wait until N usv/fleet_state readers have matched (the agents,\n"
                    "coordinators and recorder run.sh starts), up to simulation.startup_timeout_s: a reader\n"
                    "that matched later finds only the writer's last 128 samples (run.sh passes it)",
                    "0")
            .epilogue(
                "writes:  usv/vessel_state, usv/target_state, usv/run_status, usv/fleet_state, usv/obstacle_map,\n"
                "         tick_timing.csv, trajectory.csv, distances.csv, result.json in --out\n"
                "exit:    0 the run completed (captured, escaped, timeout); 3 it failed (see result.json);\n"
                "         2 bad input; 1 other errors\n"
                "reads:   usv/vessel_command, usv/hunt_status (for progress), usv/vessel_report (external "
                "vessels)\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
        world::WorldNodeOptions options;
        options.out_dir = cli.text("out");
        options.progress_interval_s = cli.number("progress-interval", 0.0, 3600.0);
        options.expected_fleet_state_readers = static_cast<std::size_t>(cli.integer("expect-readers", 0, 100000));
        std::filesystem::create_directories(options.out_dir);

        dds::Participant participant(
            node::forTimeMode(dds::withDefaultIdentity(dds_options, "world"), scenario.simulation.mode), "usv_world");
        node::runNodeThenEnd([&] { return world::WorldNode(scenario, participant, options); });
      });
}
}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runWorld(argc, argv); }
