// usv_coordinator: assigns every active vessel its virtual structure point.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <fstream>
#include <iostream>
#include <functional>
#include <memory>
#include <optional>

#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/hunt/coordinator.hpp"
#include "usv/node/json.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/node/convert.hpp"
#include "usv/cli/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/standby.hpp"
#include "usv/dds/participant_binding.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"
#include "scenario_hunt.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;

/// The readers run.sh starts, which the first assignment waits for (--expect-agents,
/// --expect-recorder): a reader that matched later would find only the writers' last samples.
struct ExpectedReaders {
  std::size_t agents = 0;
  bool recorder = false;
};

/// Fault injection for the take-over tests: a primary that kills itself (SIGKILL) right
/// after it published this tick's usv/fleet_assignment, before the rest of the tick.
constexpr const char* kKillAfterFleetAssignmentEnv = "USV_FAULT_KILL_AFTER_FLEET_ASSIGNMENT";

std::optional<std::uint64_t> killAfterFleetAssignmentTick() {
  const char* text = std::getenv(kKillAfterFleetAssignmentEnv);
  if (text == nullptr || *text == '\0') return std::nullopt;
  const std::string value(text);
  if (value.find_first_not_of("0123456789") != std::string::npos || value.size() > 18) {
    throw std::invalid_argument(std::string("environment variable ") + kKillAfterFleetAssignmentEnv + ": '" + value +
                                "' is not a tick (0..999999999999999999)");
  }
  return std::stoull(value);
}

class CoordinatorNode {
 public:
  CoordinatorNode(const scenario::Scenario& scenario, dds::Participant& participant, const std::string& out_dir,
                  bool standby, ExpectedReaders expected_readers = {})
      : participant_(participant),
        scenario_(scenario),
        out_dir_(out_dir),
        in_charge_(!standby),
        expected_readers_(expected_readers),
        client_(participant, clientOptions(scenario, standby, [this] { return primaryGoneWhileWaiting(); })),
        fleet_assignments_(participant, scenario.vessels.size()),
        assignments_(participant, scenario.vessels.size()),
        hunt_status_(participant, scenario.vessels.size()),
        hunt_(scenario) {
    if (standby) watchPrimary(participant);
    // A standby writes the log only once it is in charge.
    if (in_charge_) openAssignmentLog();
  }

  /// Blocks until the writers have that many matched readers, or `timeout_s` has passed (then
  /// says so: the readers that match later lose the ticks beyond the writers' history).
  void waitForReaders(std::size_t fleet_assignment_readers, std::size_t hunt_status_readers, double timeout_s) {
    if (!in_charge_) return;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0));
    const auto left = [&deadline] {
      return std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                        deadline - std::chrono::steady_clock::now()));
    };
    const bool matched = fleet_assignments_.waitForMatched(fleet_assignment_readers, left()) &&
                         hunt_status_.waitForMatched(hunt_status_readers, left());
    if (!matched) {
      std::cerr << "coordinator: " << fleet_assignments_.matchedSubscribers() << " of " << fleet_assignment_readers
                << " usv/fleet_assignment and " << hunt_status_.matchedSubscribers() << " of " << hunt_status_readers
                << " usv/hunt_status reader(s) after " << timeout_s << " s; starting without the others\n";
    }
  }

  /// Exit code: 0 when the run finished or a stop was asked for, 3 when the world vanished.
  int run() {
    if (expected_readers_.agents > 0 || expected_readers_.recorder) {
      const std::size_t recorder = expected_readers_.recorder ? 1 : 0;
      // Agents and the recorder read usv/fleet_assignment; the world and the recorder
      // usv/hunt_status.
      waitForReaders(expected_readers_.agents + recorder, 1 + recorder, scenario_.simulation.startup_timeout_s);
    }
    std::uint64_t next_tick = 0;
    std::uint64_t ticks = 0;
    node::TickWait wait;
    // In lock-step each assignment is computed from the states of one tick alone; a
    // coordinator started mid-run picks the hunt up at the newest tick. A standby computes
    // every tick in turn (TickClientOptions::every_tick), as the primary does.
    while ((wait = client_.waitForTick(next_tick)) == node::TickWait::kReady || wait == node::TickWait::kInterrupted) {
      if (wait == node::TickWait::kReady) {
        TickOutput out = compute(client_.tick());
        if (in_charge_) {
          publish(out);
        } else {
          const bool was_in_step = ticks == 0 || standby_.inStep();
          standby_.ownTick(out.status.tick(), out.status, out.assignments);
          if (was_in_step && !standby_.inStep()) {
            std::cerr << "coordinator: standby not in step with the primary (first tick " << *standby_.firstTick()
                      << ", " << standby_.skippedTicks() << " tick(s) skipped): start it with the run; a take-over "
                      << "will pick the hunt up like a restarted coordinator\n";
          }
        }
        last_output_ = std::move(out);
        next_tick = client_.tick() + 1;
        ++ticks;
      }
      if (primary_status_) {
        takePrimarySamples();  // once in charge: the own samples, refused and dropped
        if (!in_charge_ && !client_.behind() && standby_.shouldTakeOver(primaryPresent(), client_.finished())) {
          takeOver();
        }
      }
    }
    // The process leaves without a DDS teardown: a reader still owed the last ticks (a
    // bridge on a lossy link, another vendor's reader) gets them repaired first.
    if (wait == node::TickWait::kFinished) {
      participant_.withdrawReaders();  // nothing more to read
      if (in_charge_) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(2000);
        fleet_assignments_.waitForAcknowledgmentsUntil(deadline);
        assignments_.waitForAcknowledgmentsUntil(deadline);
        hunt_status_.waitForAcknowledgmentsUntil(deadline);
      }
    }
    std::cout << "coordinator: " << node::toString(wait) << " after tick " << (next_tick == 0 ? 0 : next_tick - 1)
              << " (" << ticks << " tick(s) processed), epoch " << last_epoch_ << std::endl;
    std::cout << "usv-stats: samples_received=" << client_.samplesReceived() << std::endl;
    if (const std::string refused = client_.refusalSummary(); !refused.empty()) {
      std::cout << "coordinator: trust: " << refused << std::endl;
    }
    if (primary_status_) reportStandby();
    if (wait == node::TickWait::kWorldGone) {
      std::cerr << "coordinator: the world left without a final status; stopping: " << client_.worldGoneReason()
                << "\n";
      return 3;
    }
    return 0;
  }

 private:
  /// One tick's output: what a coordinator in charge publishes.
  struct TickOutput {
    double sim_time_s = 0.0;
    std::size_t active = 0;
    bool changed = false;  // a new epoch or phase: logged
    hunt::CoordinatorOutput hunt;
    std::vector<msg::Assignment> assignments;
    msg::HuntStatus status;
  };

  // --- hot standby (docs/topics.md section 6.10) ---

  void watchPrimary(dds::Participant& participant) {
    // Every sample the primary publishes, to compare with the own output of that tick;
    // its writers' matches say when it has gone.
    dds::ReaderOptions options;
    options.wake = client_.wake();
    options.keep_every_sample = true;
    options.queue_limit = 1 << 16;
    options.on_writer_matched = [primary = primary_](const dds::WriterId& writer, bool matched) {
      primary->noteWriterMatched(dds::participantOf(writer), matched);
    };
    primary_status_ =
        std::make_unique<dds::Subscriber<dds::HuntStatusTopic>>(participant, scenario_.vessels.size(), options);
    primary_fleet_assignments_ = std::make_unique<dds::Subscriber<dds::FleetAssignmentTopic>>(participant, 1, options);
  }

  /// The primary is the participant of the first hunt status received (a standby writes
  /// nothing before it takes over); it is there while one of its writers is matched.
  bool primaryPresent() const {
    const auto owner = primary_->owner();
    return owner && primary_->present(*owner);
  }

  void takePrimarySamples() {
    const double now = steadySeconds();
    for (auto& received : primary_status_->takeAllWithWriters()) {
      if (primary_->check(dds::participantOf(received.writer)) != dds::ParticipantBinding::Verdict::kOwner) continue;
      standby_.primaryStatus(received.sample, now);
    }
    // The agents' sample, which the primary writes first in a tick: killed before the rest
    // of the tick, it still gave that tick its assignments.
    for (auto& received : primary_fleet_assignments_->takeAllWithWriters()) {
      if (primary_->check(dds::participantOf(received.writer)) != dds::ParticipantBinding::Verdict::kOwner) continue;
      standby_.primaryFleetAssignment(received.sample, now);
    }
  }

  /// TickClientOptions::interrupt: wakes a standby waiting for a tick that, with the
  /// primary gone, no agent can let the world reach.
  bool primaryGoneWhileWaiting() {
    if (in_charge_ || !primary_status_) return false;
    takePrimarySamples();
    return !client_.behind() && standby_.shouldTakeOver(primaryPresent(), client_.finished());
  }

  void takeOver() {
    const double detected = steadySeconds();
    in_charge_ = true;
    const auto primary = primary_->owner();
    std::cout << "coordinator: standby taking over at tick " << (last_output_ ? last_output_->status.tick() : 0)
              << ": the primary " << (primary ? dds::describeParticipant(*primary) : std::string("?"))
              << " has gone (in step: " << (standby_.inStep() ? "yes" : "no") << ", " << standby_.mismatches()
              << " mismatch(es) in " << standby_.comparedTicks() << " compared tick(s))" << std::endl;
    openAssignmentLog();
    // The primary may have died before publishing the current tick, or part of it: the
    // agents wait for it. A repeat of what it did publish is the same data. The statuses
    // of the ticks before, which it may not have published either, come first: their
    // ticks date the phase changes (the world ignores a status older than one it has).
    if (last_output_) {
      for (const msg::HuntStatus& status : standby_.statusesToRepeat(last_output_->status.tick())) {
        hunt_status_.write(status);
      }
      publish(*last_output_);
      const double now = steadySeconds();
      standby_.tookOver(last_output_->status.tick(), last_output_->sim_time_s, now, detected, wallClockSeconds());
      standby_.published(last_output_->status.tick(), now);
    } else {
      standby_.tookOver(0, 0.0, detected, detected, wallClockSeconds());
    }
    writeStandbyReport();
  }

  void reportStandby() {
    takePrimarySamples();
    std::cout << "usv-standby: took_over=" << (standby_.tookOver() ? 1 : 0)
              << " in_step=" << (standby_.inStep() ? 1 : 0) << " compared_ticks=" << standby_.comparedTicks()
              << " compared_assignments=" << standby_.comparedAssignments() << " mismatches=" << standby_.mismatches()
              << " longest_gap_ticks=" << standby_.longestGapTicks()
              << " longest_gap_wall_s=" << standby_.longestGapWall_s() << std::endl;
    writeStandbyReport();
  }

  void writeStandbyReport() {
    if (!out_dir_.empty()) node::writeFileAtomically(out_dir_ + "/standby.json", standby_.toJson());
  }

  static double steadySeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  static double wallClockSeconds() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }

  void openAssignmentLog() {
    if (out_dir_.empty()) return;
    // A coordinator restarted mid-run, or a standby taking over, carries the log on.
    const std::string path = out_dir_ + "/assignments.csv";
    const bool resumed = std::ifstream(path).peek() != std::ifstream::traits_type::eof();
    assignment_log_.open(path, std::ios::app);
    if (!assignment_log_) throw std::runtime_error("cannot write " + path);
    if (!resumed) assignment_log_ << "tick,sim_time_s,epoch,phase,vessel_id,slot,point_x_m,point_y_m\n";
  }

  static node::TickClientOptions clientOptions(const scenario::Scenario& s, bool standby,
                                               std::function<bool()> interrupt) {
    node::TickClientOptions o;
    for (const auto& v : s.vessels) o.vessel_ids.push_back(v.id);
    o.lock_step = s.simulation.mode == scenario::TimeMode::kLockStep;
    o.last_tick = node::lastPossibleTick(s);
    if (standby) {
      o.every_tick = true;
      o.interrupt = std::move(interrupt);
    }
    return o;
  }

  TickOutput compute(std::uint64_t tick) {
    TickOutput result;
    result.sim_time_s = static_cast<double>(client_.fleet().target().sim_time_ns()) * 1e-9;
    result.hunt = hunt_.update(client_.fleet());
    result.active = hunt_.activeVessels();
    const hunt::CoordinatorOutput& out = result.hunt;
    for (const hunt::SlotAssignment& a : out.assignments) {
      result.assignments.push_back(node::toMessage(a, out.phase, out.epoch, tick));
    }
    result.changed = out.epoch != last_epoch_ || out.phase != last_phase_;
    last_epoch_ = out.epoch;
    last_phase_ = out.phase;
    msg::HuntStatus& status = result.status;
    status.tick(tick);
    status.phase(node::toMessage(out.phase));
    status.epoch(out.epoch);
    status.strategy(hunt::toString(scenario_.hunt.strategy));
    status.formation_radius_m(out.formation_radius_m);
    msg::Point2 centre;
    centre.x_m(out.formation_centre_m.x);
    centre.y_m(out.formation_centre_m.y);
    status.formation_centre(centre);
    status.assigned_vessels(static_cast<std::uint16_t>(out.assignments.size()));
    return result;
  }

  void publish(const TickOutput& result) {
    const std::uint64_t tick = result.status.tick();
    // The agents' sample first: they are the tick's critical path; the keyed ones are for
    // the recorder, tools and bridges of another stack.
    fleet_assignment_.tick(tick);
    fleet_assignment_.assignments(result.assignments);
    fleet_assignments_.write(fleet_assignment_);
    if (kill_after_fleet_assignment_tick_ == tick) std::raise(SIGKILL);
    for (const msg::Assignment& a : result.assignments) assignments_.write(a);
    const hunt::CoordinatorOutput& out = result.hunt;
    if (result.changed) {
      std::cout << "coordinator: t=" << result.sim_time_s << " s phase " << hunt::toString(out.phase) << " epoch "
                << out.epoch << " (" << result.active << " vessel(s)):";
      for (const auto& a : out.assignments) std::cout << " " << a.vessel_id << "->slot " << a.slot;
      std::cout << std::endl;
      if (assignment_log_) {
        for (const auto& a : out.assignments) {
          assignment_log_ << tick << "," << result.sim_time_s << "," << out.epoch << "," << hunt::toString(out.phase)
                          << "," << a.vessel_id << "," << a.slot << "," << a.point.position_m.x << ","
                          << a.point.position_m.y << "\n";
        }
        assignment_log_.flush();
      }
    }
    hunt_status_.write(result.status);
    if (standby_.tookOver()) standby_.published(tick, steadySeconds());
  }

  dds::Participant participant_;
  const scenario::Scenario& scenario_;
  const std::string out_dir_;
  bool in_charge_;
  ExpectedReaders expected_readers_;
  // Standby: whose samples are the primary's, and whether it is still there.
  std::shared_ptr<dds::ParticipantBinding> primary_ = std::make_shared<dds::ParticipantBinding>(false);
  std::unique_ptr<dds::Subscriber<dds::HuntStatusTopic>> primary_status_;
  std::unique_ptr<dds::Subscriber<dds::FleetAssignmentTopic>> primary_fleet_assignments_;
  node::StandbyTracker standby_;
  const std::optional<std::uint64_t> kill_after_fleet_assignment_tick_ =
      in_charge_ ? killAfterFleetAssignmentTick() : std::nullopt;
  std::optional<TickOutput> last_output_;
  node::TickClient client_;
  dds::Publisher<dds::FleetAssignmentTopic> fleet_assignments_;
  msg::FleetAssignment fleet_assignment_;  // reused: its sequence keeps its capacity
  dds::Publisher<dds::AssignmentTopic> assignments_;
  dds::Publisher<dds::HuntStatusTopic> hunt_status_;
  ScenarioHunt hunt_;
  std::uint32_t last_epoch_ = 0;
  hunt::Phase last_phase_ = hunt::Phase::kIdle;
  std::ofstream assignment_log_;
};

int runCoordinator(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_coordinator", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_coordinator",
                             "Assigns each active USV its virtual structure point every tick: the paper's hunt\n"
                             "(U-shaped ambush, encircling and capture circles, blocking fan) or a baseline's\n"
                             "ring; re-solves the assignment (Hungarian) when the fleet or the phase changes.");
        cli.option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
            .option("out", "DIR", "run folder for assignments.csv (none when empty)", "")
            .option("expect-agents", "N",
                    "before the first assignment, wait until N agents' usv/assignment readers (and the\n"
                    "world's usv/hunt_status reader) have matched, up to simulation.startup_timeout_s: a\n"
                    "late match finds only the writers' last 128 samples (run.sh passes it)",
                    "0")
            .flag("expect-recorder", "wait for the recorder's readers of both topics too (run.sh passes it)")
            .flag("standby",
                  "hot standby: compute every tick in the shadow of the coordinator in charge (start it\n"
                  "with the run), compare with what that one publishes, and take over when it has gone;\n"
                  "writes DIR/standby.json (docs/deploy.md, \"Hot-standby coordinator\")")
            .epilogue(
                "reads:   usv/fleet_state\n"
                "writes:  usv/fleet_assignment, usv/assignment, usv/hunt_status\n\n"
                "environment (fault injection for the tests):\n"
                "  USV_FAULT_KILL_AFTER_FLEET_ASSIGNMENT=TICK  the coordinator in charge from the start\n"
                "      kills itself (SIGKILL) right after publishing TICK's usv/fleet_assignment\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
        const bool standby = cli.has("standby");
        dds::Participant participant(
            node::forTimeMode(dds::withDefaultIdentity(dds_options, standby ? "standby-coordinator" : "coordinator"),
                              scenario.simulation.mode),
            "usv_coordinator");
        ExpectedReaders expected;
        expected.agents = static_cast<std::size_t>(cli.integer("expect-agents", 0, 100000));
        expected.recorder = cli.has("expect-recorder");
        node::runNodeThenEnd(
            [&] { return CoordinatorNode(scenario, participant, cli.text("out"), standby, expected); });
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runCoordinator(argc, argv); }
