// usv_recorder: subscribes to every topic of the contract and writes the run log (SQLite,
// one table per topic, docs/recording.md) into the run folder. Exits once the world's
// last RunStatus (finished = true) has been recorded, the world has gone, or on
// SIGINT/SIGTERM, after committing everything it has: 0 when nothing was missed, 3 when
// a sample was lost (a reader's counters, or a tick missing in lock-step).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

#include "message_rows.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant_binding.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/dds/vessel_filter.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/record/log.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Who may write a topic (docs/topics.md section 6.9).
enum class Owner {
  kWorld,        // the world's participant only: the first run status's writer
  kCoordinator,  // the coordinator in charge (another one once it has gone)
  kAnyone,       // commands and plans: recorded from anyone (the world judges commands)
};
template <class Topic>
constexpr Owner ownerOf() {
  if constexpr (std::is_same_v<Topic, dds::FleetStateTopic> || std::is_same_v<Topic, dds::ObstacleMapTopic>) {
    return Owner::kWorld;
  } else if constexpr (std::is_same_v<Topic, dds::FleetAssignmentTopic> ||
                       std::is_same_v<Topic, dds::HuntStatusTopic>) {
    return Owner::kCoordinator;
  } else {
    return Owner::kAnyone;
  }
}

// One reader per topic of dds::AllTopics, held in a tuple so that no topic can be missed.
template <class Topic>
struct Channel {
  std::unique_ptr<dds::Subscriber<Topic>> reader;
  // Coordinator topics: samples waiting for the world to reach their tick, or for their
  // writer to be in charge (a restarted coordinator, while the old one is not yet gone).
  std::deque<dds::Received<typename Topic::Type>> pending;
  std::uint64_t refused = 0;
};
template <class Tuple>
struct ChannelsFor;
template <class... Topics>
struct ChannelsFor<std::tuple<Topics...>> {
  using type = std::tuple<Channel<Topics>...>;
};
using Channels = ChannelsFor<dds::RecordedTopics>::type;

struct RecorderOptions {
  std::string log_path;
  std::size_t fleet_size = 64;
  milliseconds commit_interval{100};
  // After the final status: late samples of the other processes. Short, since those
  // processes are leaving then, and Fast DDS 2.9.1 can abort while participants leave.
  milliseconds linger{50};
  // Lock-step: every tick is published, so a missing run status tick is a lost sample.
  bool every_tick_published = false;
  // The scenario's vessels: samples of keyed topics for other ids are refused before they
  // take a reader instance (empty: no scenario, every id is taken).
  std::vector<std::uint16_t> vessel_ids;
};

// Samples held for a coordinator topic at most; beyond it the oldest are refused.
constexpr std::size_t kMaxPendingSamples = 100000;

constexpr int kExitDataLost = 3;

class Recorder {
 public:
  Recorder(dds::Participant& participant, record::LogWriter& log, const RecorderOptions& options)
      : log_(log), options_(options), wake_(std::make_shared<dds::WakeSignal>()) {
    node::wakeOnStop(wake_);
    dds::ReaderOptions reader_options;
    // Every sample stays in the reader until the listener has queued it, and the queue is
    // bounded only by memory: with the world's lossless writers a slow disk slows the run.
    reader_options.keep_every_sample = true;
    reader_options.queue_limit = std::size_t{1} << 24;
    reader_options.wake = wake_;
    std::apply([&](auto&... channel) { (open(channel, participant, reader_options), ...); }, channels_);
  }

  int run() {
    auto last_commit = Clock::now();
    std::optional<Clock::time_point> finished_at;
    bool world_seen = false;
    bool world_gone = false;
    auto& world_reader = *std::get<Channel<dds::FleetStateTopic>>(channels_).reader;
    while (!cli::stopRequested()) {
      const std::uint64_t seen = wake_->generation();
      drainAll();
      const auto now = Clock::now();
      if (now - last_commit >= options_.commit_interval || log_.pending() >= 20000) {
        log_.commit();
        last_commit = now;
      }
      if (finished_ && !finished_at) {
        finished_at = now;
        std::cout << "recorder: final run status recorded at tick " << final_tick_ << std::endl;
      }
      if (finished_at && now - *finished_at >= options_.linger) break;
      if (world_reader.matchedPublishers() > 0) world_seen = true;
      // A stranger's run status writer may still be matched when the world's has gone.
      const bool world_left = world_reader.matchedPublishers() == 0 || (world_ && !world_binding_->present(*world_));
      if (world_seen && !finished_ && world_left) {
        world_gone = true;
        std::cerr << "recorder: the world left without a final status" << std::endl;
        break;
      }
      auto deadline = now + std::chrono::hours(1);
      if (log_.pending() > 0) deadline = last_commit + options_.commit_interval;
      if (finished_at) deadline = std::min(deadline, *finished_at + options_.linger);
      wake_->waitChange(seen, deadline);
    }
    drainAll();
    writeRefusals();
    const bool complete = writeReaderCounters();
    log_.finish();
    std::cout << "recorder: " << log_.rowsWritten() << " row(s) in " << options_.log_path
              << (finished_    ? ""
                  : world_gone ? " (the world left before the run finished)"
                               : " (stopped before the run finished)")
              << std::endl;
    std::cout << "usv-stats: samples_received=" << samples_received_ << std::endl;
    return complete ? 0 : kExitDataLost;
  }

 private:
  template <class Topic>
  void open(Channel<Topic>& channel, dds::Participant& participant, dds::ReaderOptions reader_options) {
    if (Topic::kKeyed && !options_.vessel_ids.empty()) {
      // Other ids never take a slot of the history (refused before they are stored).
      reader_options.content_filter = dds::kVesselSetFilterExpression;
      reader_options.content_filter_parameters = dds::vesselSetParameters(options_.vessel_ids);
      reader_options.accept_key = [ids = options_.vessel_ids](dds::InstanceKey key) {
        return std::find(ids.begin(), ids.end(), key) != ids.end();
      };
    }
    if constexpr (ownerOf<Topic>() == Owner::kCoordinator) {
      reader_options.on_writer_matched = [binding = coordinator_](const dds::WriterId& writer, bool matched) {
        binding->noteWriterMatched(dds::participantOf(writer), matched);
      };
    } else if constexpr (std::is_same_v<Topic, dds::FleetStateTopic>) {
      reader_options.on_writer_matched = [binding = world_binding_](const dds::WriterId& writer, bool matched) {
        binding->noteWriterMatched(dds::participantOf(writer), matched);
      };
    }
    // Secure runs: each vessel's commands are in its own partition; one reader takes them all.
    if (std::is_same_v<Topic, dds::VesselCommandTopic> && participant.secure()) {
      reader_options.partition = dds::kAllVesselCommandPartitions;
    }
    // Only the fleet state wakes the loop, so one drain a tick takes that tick's samples,
    // where a wake-up per sample made the recorder most of a core's context switches.
    // Matches and liveliness changes still wake it; the queues hold what waits.
    typename dds::Subscriber<Topic>::WakeFor wake_for;
    if constexpr (!std::is_same_v<Topic, dds::FleetStateTopic>)
      wake_for = [](const typename Topic::Type&) { return false; };
    channel.reader =
        std::make_unique<dds::Subscriber<Topic>>(participant, options_.fleet_size, reader_options, std::move(wake_for));
  }

  template <class Sample>
  void record(const Sample& sample, std::int64_t now) {
    log_.add(recorder::toRow(sample), now);
    ++samples_received_;
  }
  // The one-sample-a-tick topics carry what the per-vessel topics carry, value for value:
  // their rows go into those topics' tables (docs/recording.md).
  // Vessels outside the scenario are refused, as the keyed topics' readers refuse their ids.
  void record(const msg::FleetState& fleet, std::int64_t now) {
    recordScenarioVessels(fleet.vessels(), now);
    log_.add(recorder::toRow(fleet.target()), now);
    log_.add(recorder::toRow(fleet.status()), now);
    ++samples_received_;
  }
  void record(const msg::FleetAssignment& fleet, std::int64_t now) {
    recordScenarioVessels(fleet.assignments(), now);
    ++samples_received_;
  }
  template <class PerVessel>
  void recordScenarioVessels(const PerVessel& entries, std::int64_t now) {
    const auto& ids = options_.vessel_ids;
    for (const auto& entry : entries) {
      if (ids.empty() || std::find(ids.begin(), ids.end(), entry.vessel_id()) != ids.end())
        log_.add(recorder::toRow(entry), now);
      else
        ++outside_scenario_;
    }
  }

  template <class Topic>
  void refuse(Channel<Topic>& channel, const dds::WriterId& writer, const char* why) {
    if (channel.refused++ == 0) {
      std::cerr << "recorder: refused " << Topic::kName << " from writer " << dds::describeWriter(writer) << ": " << why
                << std::endl;
    }
  }

  // The world is the participant of the first fleet state; until it is known, the world's
  // topics wait in their readers.
  void learnWorld() {
    if (world_) return;
    auto& channel = std::get<Channel<dds::FleetStateTopic>>(channels_);
    held_fleet_states_ = channel.reader->takeAllWithWriters();
    if (held_fleet_states_.empty()) return;
    world_ = dds::participantOf(held_fleet_states_.front().writer);
    world_binding_->bind(*world_);
    std::cout << "recorder: the world is participant " << dds::describeParticipant(*world_) << std::endl;
  }

  template <class Topic>
  void drainWorldTopic(Channel<Topic>& channel, std::int64_t now) {
    std::vector<dds::Received<typename Topic::Type>> samples;
    if constexpr (std::is_same_v<Topic, dds::FleetStateTopic>) samples.swap(held_fleet_states_);
    for (auto& r : channel.reader->takeAllWithWriters()) samples.push_back(std::move(r));
    for (const auto& received : samples) {
      if (dds::participantOf(received.writer) != *world_) {
        refuse(channel, received.writer, "not the world's participant");
        continue;
      }
      record(received.sample, now);
      if constexpr (std::is_same_v<Topic, dds::FleetStateTopic>) {
        const msg::RunStatus& status = received.sample.status();
        noteStatusTick(status.tick());
        if (status.finished()) {
          finished_ = true;
          final_tick_ = status.tick();
        }
      }
    }
  }

  // Coordinator topics: taken from the coordinator in charge, and only up to the world's
  // newest tick + 1 (a coordinator computes tick k after the world published it); the
  // rest waits (the world's run status of that tick may still be on its way).
  template <class Topic>
  void drainCoordinatorTopic(Channel<Topic>& channel, std::int64_t now) {
    for (auto& r : channel.reader->takeAllWithWriters()) channel.pending.push_back(std::move(r));
    while (channel.pending.size() > kMaxPendingSamples) {
      refuse(channel, channel.pending.front().writer, "held too long");
      channel.pending.pop_front();
    }
    if (!last_status_tick_) return;
    std::deque<dds::Received<typename Topic::Type>> still_pending;
    for (auto& received : channel.pending) {
      const dds::ParticipantPrefix from = dds::participantOf(received.writer);
      if (received.sample.tick() > *last_status_tick_ + 1) {
        still_pending.push_back(std::move(received));
        continue;
      }
      const std::size_t in_charge_so_far = coordinators_.inChargeSoFar();
      const dds::Succession::Verdict verdict = coordinators_.check(from);
      if (in_charge_so_far > 0 && coordinators_.inChargeSoFar() > in_charge_so_far) {
        std::cout << "recorder: coordinator " << dds::describeParticipant(from) << " is now in charge" << std::endl;
      }
      if (verdict == dds::Succession::Verdict::kTake) {
        record(received.sample, now);
      } else if (verdict == dds::Succession::Verdict::kHold) {
        still_pending.push_back(std::move(received));
      } else {
        refuse(channel, received.writer, "not the coordinator in charge");
      }
    }
    channel.pending.swap(still_pending);
  }

  // At the end: what is still held was never in charge, or beyond the world's last tick.
  template <class Topic>
  void refusePending(Channel<Topic>& channel) {
    for (const auto& received : channel.pending)
      refuse(channel, received.writer, "never in charge, or a tick the world never reached");
    channel.pending.clear();
  }

  template <class Topic>
  void drain(Channel<Topic>& channel) {
    const std::int64_t now = wallNowNs();
    if constexpr (ownerOf<Topic>() == Owner::kWorld) {
      if (world_) drainWorldTopic(channel, now);
    } else if constexpr (ownerOf<Topic>() == Owner::kCoordinator) {
      if (world_) drainCoordinatorTopic(channel, now);
    } else if constexpr (std::is_same_v<Topic, dds::VesselReportTopic>) {
      // A report has no tick: it is stamped with the world's newest one at receipt.
      for (const auto& sample : channel.reader->takeAll()) {
        log_.add(recorder::toRow(sample, last_status_tick_.value_or(0)), now);
        ++samples_received_;
      }
    } else {
      for (const auto& sample : channel.reader->takeAll()) record(sample, now);
    }
  }

  // State topics come first in AllTopics, so the log learns the step before the rows
  // stamped by tick only.
  void drainAll() {
    learnWorld();
    std::apply([&](auto&... channel) { (drain(channel), ...); }, channels_);
  }

  // What was refused, per topic ("" when nothing), for the log's meta and stderr.
  template <class Topic>
  static std::string refusalText(const Channel<Topic>& channel, std::uint64_t& total) {
    std::uint64_t n = channel.refused + channel.reader->foreignKeySamples();
    if (Topic::kKeyed) n += channel.reader->vesselSetRefusals();
    total += n;
    return n == 0 ? "" : std::string(Topic::kName) + ": " + std::to_string(n) + "; ";
  }

  void writeRefusals() {
    std::apply([&](auto&... channel) { (refusePending(channel), ...); }, channels_);
    std::uint64_t total = 0;
    std::string detail;
    std::apply([&](auto&... channel) { ((detail += refusalText(channel, total)), ...); }, channels_);
    if (outside_scenario_ > 0) {
      total += outside_scenario_;
      detail += "vessels outside the scenario in fleet samples: " + std::to_string(outside_scenario_) + "; ";
    }
    log_.setMeta("refused_samples", std::to_string(total));
    log_.setMeta("refused_by_topic", detail.empty() ? "none" : detail);
    if (total > 0) {
      std::cerr << "recorder: refused " << total << " sample(s) from writers not owning their topic, with ids outside "
                << "the scenario, or ticks the world never reached: " << detail << std::endl;
    }
  }

  void noteStatusTick(std::uint64_t tick) {
    if (last_status_tick_ && options_.every_tick_published && tick > *last_status_tick_ + 1) {
      missing_ticks_ += tick - *last_status_tick_ - 1;
    }
    if (!last_status_tick_ || tick > *last_status_tick_) last_status_tick_ = tick;
  }

  // What the readers missed, if anything, so that a short log says why. True when nothing.
  bool writeReaderCounters() {
    std::ostringstream lost;
    std::apply([&](auto&... channel) { ((lost << counterText(channel)), ...); }, channels_);
    if (missing_ticks_ > 0) lost << "usv/run_status: " << missing_ticks_ << " tick(s) missing; ";
    log_.setMeta("reader_losses", lost.str().empty() ? "none" : lost.str());
    if (!lost.str().empty()) std::cerr << "recorder: samples missed: " << lost.str() << std::endl;
    return lost.str().empty();
  }

  template <class Topic>
  static std::string counterText(const Channel<Topic>& channel) {
    const dds::ReaderCounters c = channel.reader->counters();
    if (c.samples_lost == 0 && c.samples_rejected == 0 && c.queue_overflow == 0) return "";
    return std::string(Topic::kName) + ": lost " + std::to_string(c.samples_lost) + ", rejected " +
           std::to_string(c.samples_rejected) + ", overflow " + std::to_string(c.queue_overflow) + "; ";
  }

  record::LogWriter& log_;
  RecorderOptions options_;
  std::shared_ptr<dds::WakeSignal> wake_;
  Channels channels_;
  bool finished_ = false;
  std::uint64_t final_tick_ = 0;
  std::optional<std::uint64_t> last_status_tick_;
  std::uint64_t missing_ticks_ = 0;
  std::uint64_t samples_received_ = 0;
  std::uint64_t outside_scenario_ = 0;  // entries of fleet states and assignments not recorded
  // The world's participant (first fleet state's writer) and the coordinator in charge.
  std::optional<dds::ParticipantPrefix> world_;
  std::vector<dds::Received<msg::FleetState>> held_fleet_states_;
  std::shared_ptr<dds::ParticipantBinding> world_binding_ = std::make_shared<dds::ParticipantBinding>(false);
  std::shared_ptr<dds::ParticipantBinding> coordinator_ = std::make_shared<dds::ParticipantBinding>(true);
  dds::Succession coordinators_{coordinator_};
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int runRecorder(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_recorder", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_recorder",
                             "Records every topic of the run into an SQLite log (one table per topic, indexed by\n"
                             "sim time; docs/recording.md). Exits after the world's final run status, when the\n"
                             "world has gone, or on SIGINT/SIGTERM, with everything received committed: 0 when\n"
                             "no sample was missed, 3 when one was (reader counters; a missing lock-step tick).");
        cli.option("out", "DIR", "run folder: the log is DIR/run.db", ".")
            .option("db", "FILE", "log file instead of DIR/run.db (must not exist)")
            .option("scenario", "FILE", "scenario YAML: sizes the readers for its fleet; its text is kept in the log")
            .option("max-vessels", "N", "fleet size to prepare for without --scenario", "64")
            .option("commit-interval", "MS", "longest time rows wait before they are committed", "100")
            .epilogue(
                "reads:   usv/fleet_state (into the vessel_state, target_state and run_status tables),\n"
                "         usv/obstacle_map, usv/vessel_command, usv/planned_path, usv/fleet_assignment (into\n"
                "         the assignment table), usv/hunt_status, usv/vessel_report\n"
                "writes:  no topic\n"
                "export:  usv_record_csv --db RUN/run.db --out DIR\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        RecorderOptions options;
        const std::string out_dir = cli.text("out");
        options.log_path =
            cli.maybeText("db").value_or((std::filesystem::path(out_dir) / record::kLogFileName).string());
        options.fleet_size = static_cast<std::size_t>(cli.integer("max-vessels", 1, 65535));
        options.commit_interval = milliseconds(cli.integer("commit-interval", 1, 10000));
        std::optional<scenario::Scenario> scenario;
        if (const auto file = cli.maybeText("scenario")) {
          scenario = scenario::loadScenario(*file);
          options.fleet_size = scenario->vessels.size();
          options.every_tick_published = scenario->simulation.mode == scenario::TimeMode::kLockStep;
          for (const auto& v : scenario->vessels) options.vessel_ids.push_back(v.id);
        }
        if (const auto parent = std::filesystem::path(options.log_path).parent_path(); !parent.empty()) {
          std::filesystem::create_directories(parent);
        }

        record::LogWriter log(options.log_path);
        log.setMeta("recorder", "usv_recorder");
        log.setMeta("dds", dds::describe(dds_options));
        log.setMeta("fleet_size", std::to_string(options.fleet_size));
        if (scenario) {
          log.setMeta("scenario_name", scenario->name);
          log.setMeta("scenario_file", scenario->source_file);
          log.setMeta("scenario_yaml", readFile(scenario->source_file));
        }
        log.commit();

        const dds::DdsOptions recorder_options = dds::withDefaultIdentity(dds_options, "recorder");
        dds::Participant participant(
            scenario ? node::forTimeMode(recorder_options, scenario->simulation.mode) : recorder_options,
            "usv_recorder");
        Recorder recorder(participant, log, options);
        std::cout << "recorder: recording every topic into " << options.log_path << std::endl;
        const int status = recorder.run();
        participant.withdrawReaders();           // announced: no peer's final wait waits for the recorder
        dds::endProcessWithoutTeardown(status);  // the log is committed
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runRecorder(argc, argv); }
