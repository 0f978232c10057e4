// usv_recorder: subscribes to every topic of the contract and writes the run log (SQLite,
// one table per topic, docs/recording.md) into the run folder. Exits once the world's
// last RunStatus (finished = true) has been recorded, the world has gone, or on
// SIGINT/SIGTERM, after committing everything it has: 0 when nothing was missed, 3 when
// a sample was lost (a reader's counters, or a tick missing in lock-step).
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

#include "message_rows.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/node/cli.hpp"
#include "usv/node/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/record/log.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// One reader per topic of dds::AllTopics, held in a tuple so that no topic can be missed.
template <class Topic>
struct Channel {
  std::unique_ptr<dds::Subscriber<Topic>> reader;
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
};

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
    auto& status_reader = *std::get<Channel<dds::RunStatusTopic>>(channels_).reader;
    while (!node::stopRequested()) {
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
      if (status_reader.matchedPublishers() > 0) world_seen = true;
      if (world_seen && !finished_ && status_reader.matchedPublishers() == 0) {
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
    const bool complete = writeReaderCounters();
    log_.finish();
    std::cout << "recorder: " << log_.rowsWritten() << " row(s) in " << options_.log_path
              << (finished_ ? "" : world_gone ? " (the world left before the run finished)"
                                              : " (stopped before the run finished)")
              << std::endl;
    std::cout << "usv-stats: samples_received=" << samples_received_ << std::endl;
    return complete ? 0 : kExitDataLost;
  }

 private:
  template <class Topic>
  void open(Channel<Topic>& channel, dds::Participant& participant, const dds::ReaderOptions& reader_options) {
    channel.reader = std::make_unique<dds::Subscriber<Topic>>(participant, options_.fleet_size, reader_options);
  }

  template <class Topic>
  void drain(Channel<Topic>& channel) {
    const auto samples = channel.reader->takeAll();
    if (samples.empty()) return;
    const std::int64_t now = wallNowNs();
    samples_received_ += samples.size();
    for (const auto& sample : samples) {
      log_.add(recorder::toRow(sample), now);
      if constexpr (std::is_same_v<Topic, dds::RunStatusTopic>) {
        noteStatusTick(sample.tick());
        if (sample.finished()) {
          finished_ = true;
          final_tick_ = sample.tick();
        }
      }
    }
  }

  // State topics come first in AllTopics, so the log learns the step before the rows
  // stamped by tick only.
  void drainAll() {
    std::apply([&](auto&... channel) { (drain(channel), ...); }, channels_);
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
    std::apply(
        [&](auto&... channel) {
          ((lost << counterText(channel)), ...);
        },
        channels_);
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
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int runRecorder(int argc, char** argv) {
  node::installStopHandlers();
  return node::runProcess("usv_recorder", [&] {
    std::vector<std::string> args = node::toArgs(argc, argv);
    const dds::DdsOptions dds_options = dds::takeDdsFlags(args);
    node::CommandLine cli("usv_recorder",
                          "Records every topic of the run into an SQLite log (one table per topic, indexed by\n"
                          "sim time; docs/recording.md). Exits after the world's final run status, when the\n"
                          "world has gone, or on SIGINT/SIGTERM, with everything received committed: 0 when\n"
                          "no sample was missed, 3 when one was (reader counters; a missing lock-step tick).");
    cli.option("out", "DIR", "run folder: the log is DIR/run.db", ".")
        .option("db", "FILE", "log file instead of DIR/run.db (must not exist)")
        .option("scenario", "FILE", "scenario YAML: sizes the readers for its fleet; its text is kept in the log")
        .option("max-vessels", "N", "fleet size to prepare for without --scenario", "64")
        .option("commit-interval", "MS", "longest time rows wait before they are committed", "100")
        .epilogue("reads:   every topic: usv/vessel_state, usv/target_state, usv/obstacle_map, usv/run_status,\n"
                  "         usv/vessel_command, usv/planned_path, usv/assignment, usv/hunt_status\n"
                  "writes:  no topic\n"
                  "export:  usv_record_csv --db RUN/run.db --out DIR\n\n" +
                  dds::ddsFlagsHelp());
    if (!cli.parse(args)) return 0;
    RecorderOptions options;
    const std::string out_dir = cli.text("out");
    options.log_path = cli.maybeText("db").value_or((std::filesystem::path(out_dir) / record::kLogFileName).string());
    options.fleet_size = static_cast<std::size_t>(cli.integer("max-vessels", 1, 65535));
    options.commit_interval = milliseconds(cli.integer("commit-interval", 1, 10000));
    std::optional<scenario::Scenario> scenario;
    if (const auto file = cli.maybeText("scenario")) {
      scenario = scenario::loadScenario(*file);
      options.fleet_size = scenario->vessels.size();
      options.every_tick_published = scenario->simulation.mode == scenario::TimeMode::kLockStep;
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

    dds::Participant participant(
        scenario ? node::forTimeMode(dds_options, scenario->simulation.mode) : dds_options, "usv_recorder");
    Recorder recorder(participant, log, options);
    std::cout << "recorder: recording every topic into " << options.log_path << std::endl;
    const int status = recorder.run();
    // Everything is committed and closed. Fast DDS 2.9.1 can abort on an internal assertion
    // (PDP::check_remote_participant_liveliness) while the other participants of a finished
    // run leave at the same moment, as seen once in ~50 runs here: leave now, without
    // tearing the participant down, so the run's last process cannot fail on its way out.
    std::cout.flush();
    std::_Exit(status);
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runRecorder(argc, argv); }
