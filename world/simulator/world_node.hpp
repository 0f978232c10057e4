#pragma once
// The world simulator process: the WorldSimulator driven over DDS, in lock-step or real time.

#include <atomic>
#include <deque>
#include <map>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "run_record.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/dds/answer_gate.hpp"
#include "usv/dds/participant_binding.hpp"
#include "usv/dds/wake_signal.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/external_reports.hpp"
#include "usv/sim/vessel_liveness.hpp"
#include "usv/sim/world_simulator.hpp"

namespace usv::world {

struct WorldNodeOptions {
  std::string out_dir = ".";
  double progress_interval_s = 1.0;              // wall seconds between progress lines
  std::size_t expected_fleet_state_readers = 0;  // waited for before the first tick
};

/// Exit codes of usv_world (run.sh reads them; docs/deploy.md lists them).
inline constexpr int kExitRunCompleted = 0;  // captured, escaped or timeout
inline constexpr int kExitRunFailed = 3;     // result.json holds a failure

class WorldNode {
 public:
  WorldNode(const scenario::Scenario& scenario, dds::Participant& participant, WorldNodeOptions options);
  /// Runs to the end of the hunt (or a stop request); writes the run folder. Returns the
  /// process exit code.
  int run();
  /// Asks a running run() to end as a signal would (from another thread; tests).
  void requestStop();

 private:
  // What the DDS listener threads report about command writers.
  struct WriterEvents {
    std::mutex mutex;
    std::vector<dds::WriterId> gone;
    std::vector<dds::WriterId> liveliness_lost;
    std::vector<std::uint16_t> unknown_ids;         // commands dropped for ids outside the scenario
    std::vector<std::uint16_t> unknown_report_ids;  // reports dropped for ids outside the scenario
  };

  void publishMap();
  void publishTick(bool finished);
  /// Judges every command received (owner, tick) and applies the answers.
  void takeCommands();
  /// Judges every vessel report received and takes the valid ones as the external
  /// vessels' states; then marks stale, lost and returning external vessels.
  void takeReports();
  /// Hands writer events to the liveness rule, then marks lost and re-admits vessels.
  void updateLiveness(bool judge_silence);
  void markLost(std::uint16_t id, const std::string& reason);
  bool startUp();
  /// True (and the failure set) when no coordinator has been there for the silence timeout.
  bool coordinatorGoneTooLong();
  void runLockStep();
  void runRealTime();
  /// Lock-step, once the run has started (start-up sees every join): tells the answer gate
  /// whose commands the tick about to be published needs.
  void expectAnswers();
  void stepAndRecord();
  void noteHuntPhase();
  void printProgress(bool force);
  double wallSeconds() const;

  dds::Participant participant_;
  const scenario::Scenario& scenario_;
  WorldNodeOptions options_;
  bool lock_step_;
  sim::WorldSimulator world_;
  sim::VesselLiveness liveness_;
  sim::ExternalReports external_reports_;
  std::shared_ptr<dds::WakeSignal> wake_;
  // Lock-step: the run loop is woken by the command that completes a tick, not by each.
  std::shared_ptr<dds::AnswerGate> answer_gate_;
  std::shared_ptr<WriterEvents> writer_events_;
  dds::Publisher<dds::VesselStateTopic> vessel_states_;
  dds::Publisher<dds::TargetStateTopic> target_states_;
  dds::Publisher<dds::RunStatusTopic> run_statuses_;
  dds::Publisher<dds::FleetStateTopic> fleet_states_;
  dds::Publisher<dds::ObstacleMapTopic> obstacle_map_;
  // usv/hunt_status is taken from the coordinator in charge alone (docs/topics.md section
  // 6.9): the first writer, then the next once it has gone (a restart, a standby).
  std::shared_ptr<dds::ParticipantBinding> coordinator_ = std::make_shared<dds::ParticipantBinding>(true);
  dds::Succession coordinators_{coordinator_};
  dds::Subscriber<dds::HuntStatusTopic> hunt_statuses_;
  // Statuses of a coordinator not (yet) in charge: a standby that took over before this
  // process saw the primary gone.
  std::deque<dds::Received<msg::HuntStatus>> held_statuses_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> refused_statuses_;  // (writer, reason)
  void refuseStatus(const dds::WriterId& writer, const std::string& reason);
  /// Before the first tick: a reader that matched later than the writer's history lasts
  /// (losslessDepth ticks) would miss the first ticks.
  void waitForFleetStateReaders();
  /// One command reader: in the plain profile the only one, in the default partition; in
  /// a secure run one per vessel, in that vessel's partition, where access control lets
  /// only the vessel's own agent/bridge identity write (entitled: the vessel it may command).
  struct CommandSource {
    std::unique_ptr<dds::Subscriber<dds::VesselCommandTopic>> reader;
    std::optional<std::uint16_t> entitled;
  };
  /// Lock-step: a command wakes the run loop only when the answer gate says so.
  dds::Subscriber<dds::VesselCommandTopic>::WakeFor commandWakeFor() const;
  dds::ReaderOptions commandReaderOptions(dds::Participant& participant) const;
  std::vector<CommandSource> command_sources_;
  dds::Subscriber<dds::VesselReportTopic> reports_;
  TrajectoryWriter trajectory_;
  DistanceWriter distances_;
  std::ofstream tick_timing_;
  RunSummary summary_;
  msg::FleetState fleet_message_;
  std::map<std::pair<std::uint16_t, std::string>, std::uint64_t> foreign_commands_;
  /// Secure runs: commands for vessel M that came through vessel N's partition, by
  /// (M, N, writer).
  std::map<std::tuple<std::uint16_t, std::uint16_t, std::string>, std::uint64_t> unentitled_commands_;
  /// Commands refused by the reader's id filter so far, as already counted.
  std::uint64_t filtered_commands_seen_ = 0;
  std::vector<double> tick_wall_s_;
  std::vector<double> tick_lateness_s_;
  std::string last_phase_;
  std::optional<std::uint64_t> last_status_tick_;
  double start_wall_s_ = 0.0;
  double last_tick_wall_s_ = 0.0;
  double last_progress_wall_s_ = -1e9;
  std::atomic<bool> stop_requested_{false};
  bool coordinator_seen_ = false;
  std::optional<double> coordinator_gone_since_s_;
};

}  // namespace usv::world
