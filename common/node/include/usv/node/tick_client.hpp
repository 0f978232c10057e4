#pragma once
// TickClient: the lock-step protocol (docs/topics.md section 6) as seen by everyone but the
// world: the coordinator, the agents and any bridge. "Give me tick k complete", "answer
// tick k", and a keep-alive timer that repeats the last answer while waiting. Every wait
// blocks on the data itself (one WakeSignal that every reader notifies) and wakes exactly
// when what it waits for has arrived, the run finished, the world vanished or a stop was
// requested; nothing is polled.

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "usv/dds/answer_gate.hpp"
#include "usv/dds/participant_binding.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/dds/wake_signal.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::node {

/// Lease of a lock-step process's participant: the time after which a process that
/// vanished without a word (kill -9, a crash) is taken as gone. In lock-step the sim clock
/// stands still meanwhile, so the length changes no result; it only has to outlast any
/// stall a starved machine or a SIGSTOP can cause.
inline constexpr double kLockStepParticipantLease_s = 10.0;
inline constexpr double kLockStepLeaseAnnouncement_s = 1.0;

/// The DDS options a process of this scenario uses: in lock-step the long participant
/// lease above, lossless writers and command readers without lease or deadline; in real
/// time the profile's quick lease.
dds::DdsOptions forTimeMode(dds::DdsOptions options, scenario::TimeMode mode);

/// The latest tick a run of this scenario can publish (its time limit, plus one for
/// rounding): a state or assignment stamped later is forged or corrupt.
std::uint64_t lastPossibleTick(const scenario::Scenario& scenario);

struct TickClientOptions {
  /// Vessels of the scenario, in scenario order (sizes the keyed readers).
  std::vector<std::uint16_t> vessel_ids;
  /// Instances to size keyed readers for when vessel_ids is empty (a bridge without the
  /// scenario).
  std::size_t fleet_size_without_ids = 64;
  bool lock_step = true;
  /// The vessel this process answers for (an agent, a bridge); none for the coordinator.
  std::optional<std::uint16_t> own_vessel;
  /// Secure runs: the vessel whose command partition the command writer uses (its
  /// identity's permissions must allow it); none: own_vessel's. A test sets another to
  /// show that the world refuses a command for own_vessel from that partition.
  std::optional<std::uint16_t> command_partition_vessel;
  /// Lock-step: a tick is complete only once the own vessel's assignment of that tick is
  /// here too (agents); bridges that steer by themselves set false.
  bool wait_for_assignment = false;
  /// Lock-step: readers of the own commands that must have matched before the first answer
  /// (later ones only need the world's): the world's, plus the recorder's when one records
  /// the run (usv_agent --expect-recorder). Commands are volatile, so a reader matched after
  /// the first answers never gets them, and run.db would miss a vessel's first ticks.
  std::size_t first_answer_readers = 1;
  /// Subscribe to the obstacle map (waitForMap).
  bool want_map = false;
  /// Fleet states and assignments stamped later than this are refused (lastPossibleTick);
  /// none: a bridge without the scenario.
  std::optional<std::uint64_t> last_tick;
  /// How often the last answer is repeated while waiting (docs/topics.md section 6.3).
  std::chrono::milliseconds keep_alive_period{250};
  /// Lock-step: return every fleet state in tick order, one per waitForTick, instead of
  /// the newest (a hot-standby coordinator, which is not waited for by the world and must
  /// still compute every tick the primary computes).
  bool every_tick = false;
  /// Checked at every wake of waitForTick: true makes it return kInterrupted (the
  /// standby coordinator waking when the primary has gone, while no tick comes).
  std::function<bool()> interrupt;
};

enum class TickWait {
  kReady,        ///< fleet() holds the requested tick (and assignment(), if waited for)
  kFinished,     ///< the world published its final status
  kWorldGone,    ///< the world's writer went away without a final status
  kStopped,      ///< SIGINT/SIGTERM
  kInterrupted,  ///< TickClientOptions::interrupt said so
};
const char* toString(TickWait wait);

class TickClient {
 public:
  TickClient(dds::Participant& participant, TickClientOptions options);

  /// Blocks until the fleet state of a tick >= min_tick has arrived (in lock-step with
  /// wait_for_assignment: and the own vessel's assignment of that tick). Real time: the
  /// newest fleet state newer than the previous one returned.
  TickWait waitForTick(std::uint64_t min_tick);
  /// Blocks until the world's obstacle map arrives (want_map).
  TickWait waitForMap();
  /// Takes whatever has arrived, without blocking, for a process that waits on wake() in
  /// its own loop (a bridge that also waits for its boat's sensors). kReady while the run
  /// goes on, `*fresh_fleet` telling whether a fleet state newer than the last one taken
  /// came; otherwise how the run ended.
  TickWait takeArrived(bool* fresh_fleet);

  const msg::FleetState& fleet() const { return fleet_; }
  std::uint64_t tick() const { return fleet_.tick(); }
  const msg::VesselState* vessel(std::uint16_t id) const;
  /// The newest assignment of the own vessel, if any.
  const std::optional<msg::Assignment>& assignment() const { return assignment_; }
  const std::optional<msg::ObstacleMap>& map() const { return map_; }
  bool finished() const { return fleet_.status().finished(); }

  /// Sends the answer of the current tick; the keep-alive timer repeats it while waiting.
  /// False when the write failed.
  bool answer(const msg::VesselCommand& command);
  /// Sends a command once, never repeated (a test bridge's deliberately bad command).
  bool sendOnce(const msg::VesselCommand& command);
  /// Waits until every reader has acknowledged the commands sent so far, or `deadline`.
  bool waitForAcknowledgmentsUntil(std::chrono::steady_clock::time_point deadline);
  bool haveFleet() const { return have_fleet_; }
  /// every_tick: fleet states taken but not yet returned (this process is behind the world).
  bool behind() const { return !queued_fleet_.empty(); }

  /// The signal every reader of this client notifies (a process may hang more readers
  /// or writers on it).
  const std::shared_ptr<dds::WakeSignal>& wake() const { return wake_; }
  /// Valid samples received by the client's readers so far.
  std::uint64_t samplesReceived() const;
  /// Fleet states dropped because they came from another writer than the world's.
  std::uint64_t foreignFleetSamples() const { return foreign_fleet_samples_; }
  /// Fleet states of the world's writer refused as implausible (a tick beyond the run's
  /// last, or parts stamped with another tick than the whole).
  std::uint64_t implausibleFleetSamples() const { return implausible_fleet_samples_; }
  /// Obstacle maps refused: not written by the world's participant.
  std::uint64_t foreignMaps() const { return foreign_maps_; }
  /// Assignments refused: from another participant than the coordinator in charge, or a
  /// tick the world has not reached.
  std::uint64_t refusedAssignments() const { return refused_assignments_; }
  /// Times another coordinator took over after the one in charge had gone.
  std::uint64_t coordinatorChanges() const { return coordinator_changes_; }
  /// One line naming what was refused ("" when nothing), for the process's log.
  std::string refusalSummary() const;
  /// Every sample refused by the rules above ("who is trusted", docs/topics.md 6.9).
  /// Why waitForTick() returned kWorldGone, with the fleet writers' match history: for
  /// the log of a process that ends because of it.
  std::string worldGoneReason() const;
  std::uint64_t refusedSamples() const {
    return foreign_fleet_samples_ + implausible_fleet_samples_ + foreign_maps_ + refused_assignments_;
  }

 private:
  bool takeFleet();
  bool plausibleFleet(const msg::FleetState& s) const;
  void takeAssignments();
  void adoptAssignment(const msg::Assignment& a);
  void takeMaps();
  bool worldWriterGone();
  bool complete(std::uint64_t min_tick);
  void keepAlive();
  std::optional<TickWait> endOfRun() const;

  TickClientOptions options_;
  std::shared_ptr<dds::WakeSignal> wake_;
  std::shared_ptr<dds::TickPairGate> pair_gate_;
  std::unique_ptr<dds::Subscriber<dds::FleetStateTopic>> fleet_reader_;
  std::unique_ptr<dds::Subscriber<dds::FleetAssignmentTopic>> assignment_reader_;
  std::unique_ptr<dds::Subscriber<dds::ObstacleMapTopic>> map_reader_;
  std::unique_ptr<dds::Publisher<dds::VesselCommandTopic>> command_writer_;

  msg::FleetState fleet_;
  bool have_fleet_ = false;
  /// every_tick: fleet states taken but not yet returned, in tick order.
  std::deque<msg::FleetState> queued_fleet_;
  bool nextQueued(std::uint64_t min_tick);
  bool fresh_fleet_ = false;                   // real time: a fleet state not yet returned by waitForTick
  bool first_answer_readers_matched_ = false;  // TickClientOptions::first_answer_readers, once
  std::optional<dds::WriterId> world_writer_;
  bool world_seen_ = false;
  std::uint64_t foreign_fleet_samples_ = 0;
  std::uint64_t implausible_fleet_samples_ = 0;
  /// Writers of usv/fleet_state that went away (filled by a Fast DDS thread).
  struct GoneWriters {
    std::mutex mutex;
    std::vector<dds::WriterId> writers;
    std::string history;  ///< matches and unmatches with their times, for worldGoneReason()
  };
  std::shared_ptr<GoneWriters> gone_fleet_writers_ = std::make_shared<GoneWriters>();
  bool world_writer_gone_ = false;
  /// The coordinator in charge: the participant of the first assignment taken; another
  /// one once it has gone.
  std::shared_ptr<dds::ParticipantBinding> coordinator_ = std::make_shared<dds::ParticipantBinding>(true);
  /// The newest own assignment of each other participant, refused while the coordinator
  /// in charge is there; the one of a restarted coordinator is taken when the old is gone.
  std::map<dds::ParticipantPrefix, msg::Assignment> held_assignments_;
  std::uint64_t refused_assignments_ = 0;
  std::uint64_t coordinator_changes_ = 0;
  /// Maps received until the world's participant is known.
  std::vector<std::pair<dds::ParticipantPrefix, msg::ObstacleMap>> held_maps_;
  std::uint64_t foreign_maps_ = 0;
  std::optional<msg::Assignment> assignment_;
  std::optional<msg::ObstacleMap> map_;
  std::optional<msg::VesselCommand> last_answer_;
  dds::WakeSignal::Clock::time_point next_keep_alive_;
};

}  // namespace usv::node
