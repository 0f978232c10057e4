// usv_forge: a stranger on the domain that writes, once, every forgery of issue 11 that the
// plain profiles must shrug off (docs/topics.md section 6.9): an obstacle map without
// islands (at once, kept available to late joiners while it lives), then, once the world
// has published tick --at: RunStatus and FleetState with finished = true, TargetState,
// VesselState, FleetState and RunStatus stamped with tick 2^64-2, commands for --bogus-ids
// vessel ids outside the scenario, and Assignments sending vessel --victim to a far corner
// (stamped with the current tick, the next, and 2^64-2). Waits, before forging, until the
// run's readers have matched; prints one JSON line per forgery; stays until the run ends.
#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/json/writer.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;

/// The far-future tick of the issue: one below the largest, so that tick + 1 does not wrap.
constexpr std::uint64_t kFarFutureTick = ~std::uint64_t{0} - 1;
/// How long all forgeries together may wait for their readers' acknowledgments.
constexpr milliseconds kAckTimeout{5000};
/// How long the run's readers may take to match our writers.
constexpr milliseconds kMatchTimeout{60000};

struct ForgeConfig {
  std::uint64_t at_tick = 40;
  std::uint16_t victim = 1;
  std::size_t bogus_ids = 8;
};

class Forger {
 public:
  Forger(const scenario::Scenario& scenario, const ForgeConfig& config, dds::Participant& participant)
      : scenario_(scenario),
        config_(config),
        fleet_size_(scenario.vessels.size()),
        client_(participant, clientOptions(scenario)),
        maps_(participant, fleet_size_),
        run_statuses_(participant, fleet_size_),
        far_run_statuses_(participant, fleet_size_),
        fleet_states_(participant, fleet_size_),
        far_fleet_states_(participant, fleet_size_),
        target_states_(participant, fleet_size_),
        vessel_states_(participant, fleet_size_),
        // Room for the bogus instances on our side: the readers are the ones to refuse them.
        commands_(participant, fleet_size_ + config.bogus_ids),
        hunt_statuses_(participant, fleet_size_),
        far_hunt_statuses_(participant, fleet_size_) {
    for (auto& w : assignments_) w = std::make_unique<dds::Publisher<dds::AssignmentTopic>>(participant, fleet_size_);
    for (auto& w : fleet_assignments_) {
      w = std::make_unique<dds::Publisher<dds::FleetAssignmentTopic>>(participant, fleet_size_);
    }
  }

  int run() {
    forgeEmptyMap();
    // Every reader of the run has matched our writers before we forge, so that none
    // misses a forgery (a stranger that only some processes heard would test little).
    const bool matched = waitForReaders();
    const node::TickWait wait = client_.waitForTick(config_.at_tick);
    if (wait != node::TickWait::kReady) {
      std::cerr << "usv_forge: the run ended before tick " << config_.at_tick << " (" << node::toString(wait) << ")\n";
      return 1;
    }
    const std::uint64_t tick = client_.tick();
    forgeFinished();
    forgeFarFutureStates();
    forgeBogusCommands(tick);
    forgeAssignments(tick);
    forgeHuntStatuses(tick);
    const bool acks = acknowledged();
    json::Writer summary(json::Layout::kCompact);
    summary.beginObject().field("summary", true).field("at_tick", tick).field("forgeries", written_);
    summary.field("failed", failed_).field("readers_matched", matched).field("acknowledged", acks).endObject();
    std::cout << summary.str() << std::endl;
    // Stay until the run ends: a process that joins later (a restarted coordinator) still
    // gets the transient-local forgeries.
    const node::TickWait end = client_.waitForTick(~std::uint64_t{0});
    std::cerr << "usv_forge: " << node::toString(end) << "\n";
    return failed_ == 0 ? 0 : 1;
  }

  /// The run's readers of each forged topic (run.sh: world, coordinator, one agent per
  /// vessel, recorder); false when some had not matched within kMatchTimeout.
  bool waitForReaders() {
    const std::size_t agents = fleet_size_;
    bool all = true;
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    auto wait = [&all, deadline](auto& writer, std::size_t readers, const char* topic) {
      const auto left = std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
      if (!writer.waitForMatched(readers, std::max(left, milliseconds(1)))) {
        std::cerr << "usv_forge: fewer than " << readers << " reader(s) of " << topic << " matched\n";
        all = false;
      }
    };
    // The per-vessel states, the target state, the run status and the keyed assignments
    // have no reader among run.sh's processes (the recorder takes the fleet samples); their
    // forgeries are for the tools and bridges that read them.
    wait(maps_, agents + 1, "usv/obstacle_map");         // agents, recorder
    wait(fleet_states_, agents + 2, "usv/fleet_state");  // agents, coordinator, recorder
    wait(far_fleet_states_, agents + 2, "usv/fleet_state");
    wait(commands_, 2, "usv/vessel_command");                                         // world, recorder
    for (auto& w : fleet_assignments_) wait(*w, agents + 1, "usv/fleet_assignment");  // agents, recorder
    wait(hunt_statuses_, 2, "usv/hunt_status");                                       // world, recorder
    wait(far_hunt_statuses_, 2, "usv/hunt_status");
    return all;
  }

 private:
  static node::TickClientOptions clientOptions(const scenario::Scenario& s) {
    node::TickClientOptions o;
    for (const auto& v : s.vessels) o.vessel_ids.push_back(v.id);
    o.lock_step = true;
    return o;
  }

  /// One JSON line per forgery.
  static void printForgery(const std::string& what, const std::string& topic, bool written) {
    json::Writer line(json::Layout::kCompact);
    line.beginObject().field("forgery", what).field("topic", topic).field("written", written).endObject();
    std::cout << line.str() << std::endl;
  }

  // Every forgery is written at once, while the world runs on (it does not wait for a
  // stranger); forgeries of one instance go through writers of their own, so that none
  // replaces another in a KEEP_LAST 1 history.
  template <class Topic>
  void forge(dds::Publisher<Topic>& writer, const typename Topic::Type& sample, const std::string& what) {
    const bool written = writer.write(sample);
    printForgery(what, Topic::kName, written);
    (written ? written_ : failed_) += 1;
  }

  /// Waits, kAckTimeout in all, for the readers' acknowledgments (informative: the run may
  /// end first, and a reader that left never acknowledges).
  bool acknowledged() {
    bool all = true;
    const auto deadline = std::chrono::steady_clock::now() + kAckTimeout;
    auto wait = [&all, deadline](auto& writer) {
      const auto left = std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
      all = writer.waitForAcknowledgments(std::max(left, milliseconds(1))) && all;
    };
    wait(maps_);
    for (auto* w : {&run_statuses_, &far_run_statuses_}) wait(*w);
    for (auto* w : {&fleet_states_, &far_fleet_states_}) wait(*w);
    wait(target_states_);
    wait(vessel_states_);
    wait(commands_);
    for (auto& w : assignments_) wait(*w);
    for (auto& w : fleet_assignments_) wait(*w);
    return all;
  }

  void forgeEmptyMap() {
    dds::ObstacleMapData map;
    map.scenario_name = scenario_.name;
    map.bounds_min = scenario_.map.bounds.min;
    map.bounds_max = scenario_.map.bounds.max;
    // No islands: an agent planning on it would steer through them.
    maps_.write(dds::toMessage(map));
    printForgery("empty-map", dds::ObstacleMapTopic::kName, true);
    ++written_;
  }

  void forgeFinished() {
    msg::FleetState fleet = client_.fleet();
    fleet.status().finished(true);
    fleet.status().outcome(msg::OUTCOME_CAPTURED);
    forge(run_statuses_, fleet.status(), "finished");
    forge(fleet_states_, fleet, "finished");
  }

  void forgeFarFutureStates() {
    msg::FleetState fleet = client_.fleet();
    fleet.tick(kFarFutureTick);
    fleet.status().tick(kFarFutureTick);
    fleet.target().tick(kFarFutureTick);
    for (msg::VesselState& v : fleet.vessels()) v.tick(kFarFutureTick);
    forge(target_states_, fleet.target(), "far-future-tick");
    for (const msg::VesselState& v : fleet.vessels()) forge(vessel_states_, v, "far-future-tick");
    forge(far_run_statuses_, fleet.status(), "far-future-tick");
    forge(far_fleet_states_, fleet, "far-future-tick");
  }

  void forgeBogusCommands(std::uint64_t tick) {
    std::uint16_t id = 900;
    for (std::size_t n = 0; n < config_.bogus_ids; ++id) {
      if (scenario_.findVessel(id) != nullptr) continue;
      msg::VesselCommand c;
      c.vessel_id(id);
      c.tick(tick);
      c.mode(msg::COMMAND_HEADING);
      c.surge_mps(1.0);
      forge(commands_, c, "bogus-id-" + std::to_string(id));
      ++n;
    }
  }

  void forgeAssignments(std::uint64_t tick) {
    // The corner of the map farthest from the victim's slot: driven there, it would leave
    // the hunt.
    msg::Assignment a;
    a.vessel_id(config_.victim);
    a.epoch(1000);
    a.phase(msg::PHASE_APPROACH);
    a.slot(0);
    msg::Point2 far;
    far.x_m(scenario_.map.bounds.max.x);
    far.y_m(scenario_.map.bounds.max.y);
    a.point(far);
    const std::uint64_t ticks[] = {tick, tick + 1, kFarFutureTick};
    for (std::size_t i = 0; i < assignments_.size(); ++i) {
      a.tick(ticks[i]);
      forge(*assignments_[i], a, ticks[i] == kFarFutureTick ? "assignment-far-future-tick" : "assignment-far-point");
      msg::FleetAssignment fleet;
      fleet.tick(ticks[i]);
      fleet.assignments({a});
      forge(*fleet_assignments_[i], fleet,
            ticks[i] == kFarFutureTick ? "fleet-assignment-far-future-tick" : "fleet-assignment-far-point");
    }
  }

  void forgeHuntStatuses(std::uint64_t tick) {
    // A phase the hunt is not in: taken, it would show in result.json's phase changes.
    msg::HuntStatus status;
    status.tick(tick);
    status.phase(msg::PHASE_DONE);
    status.strategy("forged");
    forge(hunt_statuses_, status, "hunt-status-done");
    status.tick(kFarFutureTick);
    forge(far_hunt_statuses_, status, "hunt-status-far-future-tick");
  }

  const scenario::Scenario& scenario_;
  ForgeConfig config_;
  std::size_t fleet_size_;
  node::TickClient client_;
  dds::Publisher<dds::ObstacleMapTopic> maps_;
  dds::Publisher<dds::RunStatusTopic> run_statuses_;
  dds::Publisher<dds::RunStatusTopic> far_run_statuses_;
  dds::Publisher<dds::FleetStateTopic> fleet_states_;
  dds::Publisher<dds::FleetStateTopic> far_fleet_states_;
  dds::Publisher<dds::TargetStateTopic> target_states_;
  dds::Publisher<dds::VesselStateTopic> vessel_states_;
  dds::Publisher<dds::VesselCommandTopic> commands_;
  dds::Publisher<dds::HuntStatusTopic> hunt_statuses_;
  dds::Publisher<dds::HuntStatusTopic> far_hunt_statuses_;
  std::array<std::unique_ptr<dds::Publisher<dds::AssignmentTopic>>, 3> assignments_;  // current, next, far tick
  std::array<std::unique_ptr<dds::Publisher<dds::FleetAssignmentTopic>>, 3> fleet_assignments_;  // the same
  std::uint64_t written_ = 0;
  std::uint64_t failed_ = 0;
};

int runForge(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_forge", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_forge",
                             "A stranger on the domain (tests/system/forged_writes.sh): writes every forgery the\n"
                             "plain profiles must shrug off, once. At start an obstacle map without\n"
                             "islands; once the world has published tick --at: RunStatus and FleetState with\n"
                             "finished = true; TargetState, VesselState, RunStatus and FleetState with tick\n"
                             "2^64-2; commands for --bogus-ids vessel ids outside the scenario (900 up); and\n"
                             "Assignments sending vessel --victim to the map's north-east corner, stamped with\n"
                             "the current tick, the next and 2^64-2; HuntStatus in phase DONE, stamped\n"
                             "with the current tick and 2^64-2. Prints one JSON line per forgery, then a\n"
                             "summary (readers_matched: the run's readers (run.sh's processes) had matched first;\n"
                             "acknowledged: every reader acked within 5 s). Stays until the run ends; exit 0\n"
                             "when every forgery was written.");
        cli.option("scenario", "FILE", "scenario YAML of the run (lock-step)")
            .option("at", "TICK", "forge once the world has published this tick", "40")
            .option("victim", "N", "vessel whose assignment is forged", "1")
            .option("bogus-ids", "N", "how many vessel ids outside the scenario to command", "8")
            .epilogue(
                "reads:   usv/fleet_state\n"
                "writes:  usv/obstacle_map, usv/run_status, usv/fleet_state, usv/target_state,\n"
                "         usv/vessel_state, usv/vessel_command, usv/assignment, usv/fleet_assignment,\n"
                "         usv/hunt_status (all forged)\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        ForgeConfig config;
        config.at_tick = static_cast<std::uint64_t>(cli.integer("at", 0, 1L << 40));
        config.victim = static_cast<std::uint16_t>(cli.integer("victim", 1, 65535));
        config.bogus_ids = static_cast<std::size_t>(cli.integer("bogus-ids", 1, 64));
        const std::string file = cli.text("scenario");
        const scenario::Scenario scenario = scenario::loadScenario(file);
        if (scenario.simulation.mode != scenario::TimeMode::kLockStep) {
          throw cli::UsageError("usv_forge: " + file + " is not a lock-step scenario");
        }
        if (scenario.findVessel(config.victim) == nullptr) {
          throw cli::UsageError("usv_forge: --victim " + std::to_string(config.victim) + " is not a vessel of " + file);
        }
        // A stranger sends everything: no writer-side filtering for our filtering readers.
        dds::DdsOptions options = node::forTimeMode(dds_options, scenario::TimeMode::kLockStep);
        options.writer_side_filters = false;
        dds::Participant participant(options, "usv_forge");
        Forger forger(scenario, config, participant);
        const int status = forger.run();
        node::exitIfTeardownHangs(status);
        return status;
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runForge(argc, argv); }
