#include "world_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/dds/topic_fields.hpp"
#include "usv/node/convert.hpp"
#include "usv/node/json.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/record/row_fields.hpp"

namespace usv::world {
namespace {
using std::chrono::milliseconds;
using Clock = dds::WakeSignal::Clock;

double steadySeconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

Clock::time_point steadyTimePoint(double seconds) {
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
}

std::vector<std::uint16_t> vesselIds(const scenario::Scenario& s) {
  std::vector<std::uint16_t> ids;
  for (const auto& v : s.vessels) ids.push_back(v.id);
  return ids;
}

/// The vessels whose agents answer commands (external vessels move themselves).
std::vector<std::uint16_t> simulatedVesselIds(const scenario::Scenario& s) {
  std::vector<std::uint16_t> ids;
  for (const auto& v : s.vessels) {
    if (v.source == scenario::VesselSource::kSimulated) ids.push_back(v.id);
  }
  return ids;
}

sim::VesselReportData fromMessage(const msg::VesselReport& m) {
  sim::VesselReportData r;
  dds::copyFields(m, r);  // as the field lists pair them (usv/dds/topic_fields.hpp)
  return r;
}

// Log lines per kind of refusal before the world only counts.
constexpr std::uint64_t kMaxLoggedRefusals = 100;

sim::WriterKey keyOf(const dds::WriterId& writer) {
  sim::WriterKey key{};
  std::memcpy(key.data(), writer.value, key.size());
  return key;
}

// Longest a wait lasts without news, so that silence (a wall-clock rule by design) is
// judged about once a second even when nothing arrives.
constexpr double kSilenceCheckPeriod_s = 1.0;
}  // namespace

WorldNode::WorldNode(const scenario::Scenario& scenario, dds::Participant& participant, WorldNodeOptions options)
    : participant_(participant),
      scenario_(scenario),
      options_(std::move(options)),
      lock_step_(scenario.simulation.mode == scenario::TimeMode::kLockStep),
      world_(scenario),
      liveness_(simulatedVesselIds(scenario), lock_step_, scenario.simulation.agent_silence_timeout_s),
      external_reports_(scenario, steadySeconds()),
      wake_(std::make_shared<dds::WakeSignal>()),
      answer_gate_(std::make_shared<dds::AnswerGate>()),
      writer_events_(std::make_shared<WriterEvents>()),
      vessel_states_(participant, scenario.vessels.size()),
      target_states_(participant, scenario.vessels.size()),
      run_statuses_(participant, scenario.vessels.size()),
      fleet_states_(participant, scenario.vessels.size()),
      obstacle_map_(participant, scenario.vessels.size()),
      hunt_statuses_(
          participant, scenario.vessels.size(),
          [&] {
            dds::ReaderOptions o;
            o.queue_limit = 64;
            o.wake = wake_;
            o.keep_every_sample = lock_step_;
            o.on_writer_matched = [binding = coordinator_](const dds::WriterId& writer, bool matched) {
              binding->noteWriterMatched(dds::participantOf(writer), matched);
            };
            return o;
          }(),
          // Lock-step takes the statuses with each step (their tick dates a phase
          // change), so their arrival need not wake the run loop.
          lock_step_ ? [](const msg::HuntStatus&) { return false; } : dds::Subscriber<dds::HuntStatusTopic>::WakeFor{}),
      reports_(participant, scenario.vessels.size(),
               [&] {
                 dds::ReaderOptions o;
                 o.queue_limit = 1024;
                 o.wake = wake_;
                 auto events = writer_events_;
                 std::vector<std::uint16_t> ids = vesselIds(scenario);
                 // Reports for ids outside the scenario never take an instance of the reader.
                 o.accept_key = [ids, events](dds::InstanceKey key) {
                   if (std::find(ids.begin(), ids.end(), key) != ids.end()) return true;
                   const std::lock_guard<std::mutex> lock(events->mutex);
                   events->unknown_report_ids.push_back(key);
                   return false;
                 };
                 return o;
               }()),
      trajectory_(options_.out_dir + "/trajectory.csv"),
      distances_(options_.out_dir + "/distances.csv", 0.5),
      tick_timing_(options_.out_dir + "/tick_timing.csv", std::ios::trunc) {
  if (participant.secure()) {
    for (std::uint16_t id : vesselIds(scenario)) {
      dds::ReaderOptions o = commandReaderOptions(participant);
      o.partition = dds::vesselCommandPartition(id);
      command_sources_.push_back({std::make_unique<dds::Subscriber<dds::VesselCommandTopic>>(
                                      participant, scenario.vessels.size(), o, commandWakeFor()),
                                  id});
    }
  } else {
    command_sources_.push_back(
        {std::make_unique<dds::Subscriber<dds::VesselCommandTopic>>(
             participant, scenario.vessels.size(), commandReaderOptions(participant), commandWakeFor()),
         std::nullopt});
  }
  summary_.security = participant.secure() ? "dds-security" : "none";
  node::wakeOnStop(wake_);
  if (!tick_timing_) throw std::runtime_error("cannot write " + options_.out_dir + "/tick_timing.csv");
  tick_timing_ << "tick,wall_s,tick_wall_s\n";
  summary_.scenario_name = scenario.name;
  summary_.scenario_file = scenario.source_file;
  summary_.seed = scenario.seed;
  summary_.time_mode = scenario::toString(scenario.simulation.mode);
  summary_.external.present = !external_reports_.counts().empty();
}

void WorldNode::requestStop() {
  stop_requested_ = true;
  wake_->notify();
}

dds::Subscriber<dds::VesselCommandTopic>::WakeFor WorldNode::commandWakeFor() const {
  if (!lock_step_) return {};
  return [gate = answer_gate_](const msg::VesselCommand& c) { return gate->shouldWake(c.vessel_id(), c.tick()); };
}

dds::ReaderOptions WorldNode::commandReaderOptions(dds::Participant&) const {
  dds::ReaderOptions o;
  o.queue_limit = 4096;
  o.wake = wake_;
  // Room for commands that arrive after a lost one until it is repaired
  // (KEEP_LAST 1 stalled lock-step runs under UDP loss; topics.md section 3).
  o.keep_every_sample = lock_step_;
  auto events = writer_events_;
  o.on_writer_matched = [events](const dds::WriterId& writer, bool matched) {
    if (matched) return;
    const std::lock_guard<std::mutex> lock(events->mutex);
    events->gone.push_back(writer);
  };
  o.on_liveliness_changed = [events](const dds::LivelinessEvent& event) {
    if (event.alive) return;
    const std::lock_guard<std::mutex> lock(events->mutex);
    events->liveliness_lost.push_back(event.writer);
  };
  std::vector<std::uint16_t> ids = vesselIds(scenario_);
  // Samples for other ids never take a slot of the reader's history (a
  // flood of invented ids would take its instances and lock real vessels
  // out): refused by the filter before they are stored, counted.
  o.content_filter = dds::kVesselSetFilterExpression;
  o.content_filter_parameters = dds::vesselSetParameters(ids);
  // A second guard, naming the id, should a sample pass the filter.
  o.accept_key = [ids, events](dds::InstanceKey key) {
    if (std::find(ids.begin(), ids.end(), key) != ids.end()) return true;
    const std::lock_guard<std::mutex> lock(events->mutex);
    events->unknown_ids.push_back(key);
    return false;
  };
  return o;
}

double WorldNode::wallSeconds() const { return steadySeconds() - start_wall_s_; }

void WorldNode::publishMap() { obstacle_map_.write(dds::toMessage(node::obstacleMapOf(scenario_))); }

void WorldNode::publishTick(bool finished) {
  node::fillFleetState(world_, scenario_.target.behaviour, finished, fleet_message_);
  // The fleet state first: the coordinator and the agents wait for it (the lock-step chain),
  // while the per-vessel topics' readers (the recorder, bridges, tools) are not on it. The
  // run status stays last: the recorder ends on the finished one, once it has the rest.
  fleet_states_.write(fleet_message_);
  for (const msg::VesselState& v : fleet_message_.vessels()) vessel_states_.write(v);
  target_states_.write(fleet_message_.target());
  run_statuses_.write(fleet_message_.status());
}

void WorldNode::takeCommands() {
  const double now = steadySeconds();
  // Commands for ids outside the scenario never reach the queue; they are counted here.
  std::vector<std::uint16_t> unknown_ids;
  {
    const std::lock_guard<std::mutex> lock(writer_events_->mutex);
    unknown_ids.swap(writer_events_->unknown_ids);
  }
  // Refused by the reader's id filter before they were stored: counted, and named like
  // those the accept_key guard catches. The filter's counts are per process and type, so
  // every command reader of this process reports them all: read them from the first.
  dds::Subscriber<dds::VesselCommandTopic>& first_reader = *command_sources_.front().reader;
  for (std::uint16_t id : first_reader.takeVesselSetRefusedIds()) {
    if (summary_.unknown_vessel_commands + 1 <= 100) {
      std::cerr << "world: rejected command at tick " << world_.tick() << ": unknown vessel id " << id << "\n";
    }
    ++summary_.unknown_vessel_commands;
    world_.countRejectedCommand();
    ++filtered_commands_seen_;
  }
  const std::uint64_t filtered = first_reader.vesselSetRefusals();         // read after: it never falls behind the ids
  for (; filtered_commands_seen_ < filtered; ++filtered_commands_seen_) {  // beyond the named ones
    ++summary_.unknown_vessel_commands;
    world_.countRejectedCommand();
  }
  for (std::uint16_t id : unknown_ids) {
    ++summary_.unknown_vessel_commands;
    world_.countRejectedCommand();
    if (summary_.unknown_vessel_commands <= 100) {
      std::cerr << "world: rejected command at tick " << world_.tick() << ": unknown vessel id " << id << "\n";
    }
  }
  std::vector<dds::Received<msg::VesselCommand>> received_commands;
  for (CommandSource& source : command_sources_) {
    for (auto& received : source.reader->takeAllWithWriters()) {
      const std::uint16_t id = received.sample.vessel_id();
      if (source.entitled && id != *source.entitled) {
        // Secure run: a writer entitled to vessel N (its identity may write in N's
        // partition only) sent a command for vessel M. Refused, counted, named.
        world_.countRejectedCommand();
        const std::string writer = dds::describeWriter(received.writer);
        if (unentitled_commands_[{id, *source.entitled, writer}]++ == 0) {
          std::cerr << "world: refused command for vessel " << id << " from writer " << writer
                    << ": it came through vessel " << *source.entitled
                    << "'s partition, whose identity may command that vessel only\n";
        }
        continue;
      }
      received_commands.push_back(std::move(received));
    }
  }
  for (const auto& received : received_commands) {
    const msg::VesselCommand& m = received.sample;
    if (external_reports_.isExternal(m.vessel_id())) {
      // The boat moves itself; its bridge steers it, not the world.
      if (summary_.external.ignored_commands++ == 0) {
        std::cerr << "world: ignoring commands for vessel " << m.vessel_id()
                  << ": it is external (its state comes from usv/vessel_report)\n";
      }
      continue;
    }
    const sim::CommandVerdict verdict =
        liveness_.onCommand(m.vessel_id(), m.tick(), keyOf(received.writer), world_.tick(), now);
    for (std::uint16_t id : liveness_.takeReadmitted()) {
      world_.readmit(id);
      summary_.readmitted.push_back({id, world_.simTime_s()});
      std::cout << "world: vessel " << id << " re-admitted at t=" << world_.simTime_s() << " s" << std::endl;
    }
    switch (verdict) {
      case sim::CommandVerdict::kRepeat: ++summary_.late_commands; continue;
      case sim::CommandVerdict::kUnknownVessel:
        ++summary_.unknown_vessel_commands;
        world_.countRejectedCommand();
        continue;
      case sim::CommandVerdict::kFuture:
        world_.countRejectedCommand();
        std::cerr << "world: refused command for tick " << m.tick() << " from vessel " << m.vessel_id()
                  << ": that tick has not been published\n";
        continue;
      case sim::CommandVerdict::kForeignWriter: {
        world_.countRejectedCommand();
        const std::string writer = dds::describeWriter(received.writer);
        if (foreign_commands_[{m.vessel_id(), writer}]++ == 0) {
          std::cerr << "world: refused command for vessel " << m.vessel_id() << " from writer " << writer
                    << ": the vessel is answered for by another writer\n";
        }
        continue;
      }
      case sim::CommandVerdict::kAnswer: break;
    }
    std::string why;
    const auto command = node::commandFromMessage(m);
    sim::CommandResult result = sim::CommandResult::kInvalid;
    if (!command) {
      why = "vessel " + std::to_string(m.vessel_id()) + ": unknown command mode " +
            std::to_string(static_cast<unsigned>(m.mode()));
      world_.countRejectedCommand();
    } else {
      result = world_.applyCommand(m.vessel_id(), *command, &why);
    }
    // A refused answer is still an answer: the vessel keeps its last valid command.
    if (result == sim::CommandResult::kInvalid) {
      std::cerr << "world: rejected command at tick " << world_.tick() << ": " << why << "\n";
    }
  }
}

void WorldNode::takeReports() {
  const double now = steadySeconds();
  std::vector<std::uint16_t> unknown_ids;
  {
    const std::lock_guard<std::mutex> lock(writer_events_->mutex);
    unknown_ids.swap(writer_events_->unknown_report_ids);
  }
  for (std::uint16_t id : unknown_ids) {
    external_reports_.countRejected(sim::ReportVerdict::kUnknownVessel);
    if (external_reports_.rejectedTotal() <= kMaxLoggedRefusals) {
      std::cerr << "world: rejected vessel report: unknown vessel id " << id << "\n";
    }
  }
  for (const msg::VesselReport& m : reports_.takeAll()) {
    std::string why;
    const sim::ReportVerdict verdict = external_reports_.onReport(fromMessage(m), now, &why);
    if (verdict != sim::ReportVerdict::kAccepted) {
      if (external_reports_.rejectedTotal() <= kMaxLoggedRefusals) {
        std::cerr << "world: rejected vessel report (" << sim::toString(verdict) << ") at t=" << world_.simTime_s()
                  << " s: " << why << "\n";
      }
      continue;
    }
    world_.setMeasuredState(m.vessel_id(), *external_reports_.state(m.vessel_id()));
  }
  external_reports_.update(now);
  for (const sim::ReportEvent& e : external_reports_.takeEvents()) {
    switch (e.kind) {
      case sim::ReportEvent::Kind::kFirstReport:
        std::cout << "world: vessel " << e.vessel_id << " (external) first report at t=" << world_.simTime_s() << " s"
                  << std::endl;
        break;
      case sim::ReportEvent::Kind::kStale:
        std::cout << "world: vessel " << e.vessel_id << " (external) stale: no valid report for "
                  << scenario_.external.stale_after_s << " s at t=" << world_.simTime_s() << " s" << std::endl;
        break;
      case sim::ReportEvent::Kind::kFresh:
        std::cout << "world: vessel " << e.vessel_id << " (external) reports again at t=" << world_.simTime_s() << " s"
                  << std::endl;
        break;
      case sim::ReportEvent::Kind::kLost: markLost(e.vessel_id, e.reason); break;
      case sim::ReportEvent::Kind::kBack: {
        const sim::SimVessel* v = world_.findVessel(e.vessel_id);
        if (v == nullptr || v->status != sim::VesselStatus::kLost) break;
        world_.readmit(e.vessel_id);
        world_.setMeasuredState(e.vessel_id, *external_reports_.state(e.vessel_id));
        summary_.readmitted.push_back({e.vessel_id, world_.simTime_s()});
        std::cout << "world: vessel " << e.vessel_id << " (external) re-admitted at t=" << world_.simTime_s() << " s"
                  << std::endl;
        break;
      }
    }
  }
}

void WorldNode::markLost(std::uint16_t id, const std::string& reason) {
  liveness_.markLost(id);
  // The world keeps one record per vessel (result.json lost_vessels); an already lost or a
  // collided vessel is not lost again.
  if (!world_.markLost(id, reason)) return;
  std::cout << "world: vessel " << id << " lost (" << reason << ") at t=" << world_.simTime_s() << " s" << std::endl;
}

void WorldNode::updateLiveness(bool judge_silence) {
  std::vector<dds::WriterId> gone;
  std::vector<dds::WriterId> dead;
  {
    const std::lock_guard<std::mutex> lock(writer_events_->mutex);
    gone.swap(writer_events_->gone);
    dead.swap(writer_events_->liveliness_lost);
  }
  for (const dds::WriterId& w : gone) liveness_.onWriterGone(keyOf(w));
  for (const dds::WriterId& w : dead) liveness_.onWriterLivelinessLost(keyOf(w));
  // Before the run starts nobody owes an answer yet: only a gone process counts.
  const double now = judge_silence ? steadySeconds() : -1e300;
  for (const sim::LostVessel& lost : liveness_.takeNewlyLost(now, world_.tick())) markLost(lost.id, lost.reason);
}

void WorldNode::noteHuntPhase() {
  for (auto& received : hunt_statuses_.takeAllWithWriters()) held_statuses_.push_back(std::move(received));
  constexpr std::size_t kMaxHeldStatuses = 1024;
  while (held_statuses_.size() > kMaxHeldStatuses) {
    refuseStatus(held_statuses_.front().writer, "held too long: not the coordinator in charge");
    held_statuses_.pop_front();
  }
  std::deque<dds::Received<msg::HuntStatus>> still_held;
  for (auto& received : held_statuses_) {
    const msg::HuntStatus& h = received.sample;
    // A coordinator computes tick k from the world's tick k.
    if (h.tick() > world_.tick() + 1) {
      refuseStatus(received.writer, "tick beyond the world's");
      continue;
    }
    const dds::Succession::Verdict verdict = coordinators_.check(dds::participantOf(received.writer));
    if (verdict == dds::Succession::Verdict::kHold) {
      still_held.push_back(std::move(received));
      continue;
    }
    if (verdict == dds::Succession::Verdict::kRefuse) {
      refuseStatus(received.writer, "not the coordinator in charge");
      continue;
    }
    // A standby taking over repeats the statuses its primary may not have published.
    if (last_status_tick_ && h.tick() <= *last_status_tick_) continue;
    last_status_tick_ = h.tick();
    const std::string phase = hunt::toString(node::phaseFromMessage(h.phase()));
    if (phase != last_phase_) {
      last_phase_ = phase;
      // The coordinator's tick says when the phase began.
      summary_.phase_changes.push_back({static_cast<double>(h.tick()) * scenario_.simulation.step_s, phase});
    }
  }
  held_statuses_.swap(still_held);
}

void WorldNode::refuseStatus(const dds::WriterId& writer, const std::string& reason) {
  const std::string name = dds::describeWriter(writer);
  if (refused_statuses_[{name, reason}]++ == 0) {
    std::cerr << "world: refused usv/hunt_status from writer " << name << ": " << reason << std::endl;
  }
}

void WorldNode::printProgress(bool force) {
  const double wall = wallSeconds();
  if (!force && wall - last_progress_wall_s_ < options_.progress_interval_s) return;
  last_progress_wall_s_ = wall;
  char line[256];
  std::snprintf(line, sizeof line,
                "t=%7.1f s  tick=%6llu  phase=%-9s  outcome=%-8s  active=%zu lost=%zu  nearest USV-target=%6.1f m  "
                "collisions=%zu  speed-up=x%.1f",
                world_.simTime_s(), static_cast<unsigned long long>(world_.tick()),
                last_phase_.empty() ? "-" : last_phase_.c_str(), sim::toString(world_.outcome()),
                world_.countWithStatus(sim::VesselStatus::kActive), world_.countWithStatus(sim::VesselStatus::kLost),
                world_.currentMinTargetDistance_m(), world_.collisions().size(),
                wall > 0 ? world_.simTime_s() / wall : 0.0);
  std::cout << line << std::endl;
}

void WorldNode::expectAnswers() {
  if (lock_step_) answer_gate_->expect(world_.tick(), liveness_.waitingFor(world_.tick()));
}

void WorldNode::stepAndRecord() {
  world_.step();
  trajectory_.append(world_);
  trajectory_.flush();
  distances_.append(world_);
  distances_.flush();
  for (const sim::SimVessel& v : world_.vessels()) {
    if (v.status == sim::VesselStatus::kCollided) liveness_.markRetired(v.id);
  }
  noteHuntPhase();
  if (world_.outcome() == sim::Outcome::kRunning) {
    expectAnswers();
    publishTick(false);
  }
  const double now = steadySeconds();
  liveness_.onTickPublished(now);
  const double tick_wall = now - last_tick_wall_s_;
  last_tick_wall_s_ = now;
  tick_wall_s_.push_back(tick_wall);
  char line[96];
  std::snprintf(line, sizeof line, "%llu,%.6f,%.6f\n", static_cast<unsigned long long>(world_.tick()),
                now - start_wall_s_, tick_wall);
  tick_timing_ << line;
  printProgress(false);
}

bool WorldNode::coordinatorGoneTooLong() {
  // The agents wait for their assignments while no coordinator is there (run.sh restarts
  // one); they keep repeating their answers, so nobody is silent. A coordinator that does
  // not come back within the silence timeout ends the run.
  const double now = steadySeconds();
  if (hunt_statuses_.matchedPublishers() > 0) {
    if (coordinator_gone_since_s_) {
      std::cout << "world: a coordinator is back at tick " << world_.tick() << std::endl;
    }
    coordinator_seen_ = true;
    coordinator_gone_since_s_.reset();
    return false;
  }
  if (!coordinator_seen_) return false;
  if (!coordinator_gone_since_s_) {
    coordinator_gone_since_s_ = now;
    std::cout << "world: the coordinator is gone at tick " << world_.tick() << "; waiting up to "
              << scenario_.simulation.agent_silence_timeout_s << " s for one" << std::endl;
    return false;
  }
  if (now - *coordinator_gone_since_s_ <= scenario_.simulation.agent_silence_timeout_s) return false;
  summary_.failure = "the coordinator was gone at tick " + std::to_string(world_.tick()) +
                     " and none came back within " + "simulation.agent_silence_timeout_s";
  return true;
}

void WorldNode::waitForFleetStateReaders() {
  const std::size_t expected = options_.expected_fleet_state_readers;
  if (expected == 0) return;
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(scenario_.simulation.startup_timeout_s * 1e3));
  if (!fleet_states_.waitForMatched(expected, timeout)) {
    std::cerr << "world: " << fleet_states_.matchedSubscribers() << " of " << expected
              << " usv/fleet_state reader(s) after simulation.startup_timeout_s; starting without the others\n";
  }
}

bool WorldNode::startUp() {
  // Every agent answers tick 0 once it has the map, the states and its assignment.
  // The time limit runs from the last agent that joined: on a starved machine discovery of
  // a large fleet is slow but goes on, and only a start-up that has stalled is given up.
  double deadline = steadySeconds() + scenario_.simulation.startup_timeout_s;
  double next_report = steadySeconds() + 5.0;
  liveness_.onTickPublished(steadySeconds());
  std::size_t still_waiting = liveness_.waitingFor(0).size();
  while (!liveness_.complete(0)) {
    const std::uint64_t seen = wake_->generation();
    if (cli::stopRequested()) return false;
    takeCommands();
    updateLiveness(false);
    noteHuntPhase();
    if (liveness_.complete(0)) break;
    const double now = steadySeconds();
    const std::size_t waiting = liveness_.waitingFor(0).size();
    if (waiting < still_waiting) {
      still_waiting = waiting;
      deadline = now + scenario_.simulation.startup_timeout_s;
    }
    if (now >= deadline) break;
    if (now >= next_report) {
      std::cout << "world: waiting for " << liveness_.waitingFor(0).size() << " agent(s) to join" << std::endl;
      next_report = now + 5.0;
    }
    wake_->waitChange(seen, steadyTimePoint(std::min(deadline, next_report)));
  }
  for (std::uint16_t id : liveness_.waitingFor(0)) markLost(id, "never joined");
  return liveness_.liveCount() > 0;
}

void WorldNode::runLockStep() {
  if (!startUp()) {
    summary_.failure =
        cli::stopRequested() ? "stopped before start" : "no agent joined within simulation.startup_timeout_s";
    return;
  }
  std::cout << "world: " << liveness_.liveCount() << " agent(s) joined; lock-step run starts" << std::endl;
  liveness_.onTickPublished(steadySeconds());  // the wait for stragglers at start-up is not silence
  last_tick_wall_s_ = steadySeconds();
  while (world_.outcome() == sim::Outcome::kRunning && !cli::stopRequested()) {
    const std::uint64_t seen = wake_->generation();
    takeCommands();
    updateLiveness(true);
    if (liveness_.complete(world_.tick())) {
      stepAndRecord();
      continue;
    }
    if (coordinatorGoneTooLong()) break;
    wake_->waitChange(seen, steadyTimePoint(steadySeconds() + kSilenceCheckPeriod_s));
  }
}

void WorldNode::runRealTime() {
  const double step = scenario_.simulation.step_s;
  const double publish_period = 1.0 / scenario_.simulation.state_rate_hz;
  double next_step = steadySeconds();
  double next_publish = next_step;
  last_tick_wall_s_ = next_step;
  while (world_.outcome() == sim::Outcome::kRunning && !cli::stopRequested() && !stop_requested_) {
    const std::uint64_t seen = wake_->generation();
    takeCommands();
    takeReports();
    updateLiveness(true);
    noteHuntPhase();
    const double now = steadySeconds();
    if (now >= next_step) {
      // Every tick is simulated, late or not; lateness is measured and reported.
      const double lateness = now - next_step;
      tick_lateness_s_.push_back(lateness);
      if (lateness > step) ++summary_.late_ticks;
      world_.step();
      trajectory_.append(world_);
      trajectory_.flush();
      distances_.append(world_);
      next_step += step;
      if (now >= next_publish && world_.outcome() == sim::Outcome::kRunning) {
        publishTick(false);
        liveness_.onTickPublished(now);
        next_publish += publish_period;
      }
      tick_wall_s_.push_back(now - last_tick_wall_s_);
      last_tick_wall_s_ = now;
      printProgress(false);
      continue;
    }
    // External vessels' staleness is judged at least every step.
    wake_->waitChange(seen, steadyTimePoint(next_step));
  }
}

int WorldNode::run() {
  start_wall_s_ = steadySeconds();
  waitForFleetStateReaders();
  publishMap();
  trajectory_.append(world_);
  distances_.append(world_);
  publishTick(false);
  std::cout << "world: scenario '" << scenario_.name << "', " << scenario_.vessels.size() << " vessel(s), "
            << scenario::toString(scenario_.simulation.mode) << " mode, step " << scenario_.simulation.step_s
            << " s, limit " << scenario_.simulation.time_limit_s << " s" << std::endl;

  if (lock_step_)
    runLockStep();
  else
    runRealTime();

  noteHuntPhase();
  if (cli::stopRequested() && world_.outcome() == sim::Outcome::kRunning && summary_.failure.empty()) {
    summary_.failure = "stopped by a signal";
  }
  if (stop_requested_ && world_.outcome() == sim::Outcome::kRunning && summary_.failure.empty()) {
    summary_.failure = "stopped on request";
  }
  if (world_.outcome() == sim::Outcome::kFailed && summary_.failure.empty()) {
    summary_.failure = "every vessel is lost or collided, at least one lost";
  }
  publishTick(true);
  printProgress(true);
  trajectory_.flush();
  distances_.flush();
  tick_timing_.flush();
  summary_.wall_time_s = wallSeconds();
  summary_.external.rejected_reports = external_reports_.rejectedTotal();
  summary_.external.rejected_by_reason = external_reports_.rejectedByReason();
  summary_.external.vessels = external_reports_.counts();
  for (const auto& [key, count] : foreign_commands_)
    summary_.foreign_commands.push_back({key.first, key.second, count});
  for (const auto& [key, count] : unentitled_commands_) {
    summary_.unentitled_commands.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), count});
  }
  for (const auto& held : held_statuses_) refuseStatus(held.writer, "never the coordinator in charge");
  held_statuses_.clear();
  for (const auto& [key, count] : refused_statuses_)
    summary_.refused_hunt_statuses.push_back({key.first, key.second, count});
  summary_.tick_wall = summarise(tick_wall_s_);
  summary_.tick_lateness = summarise(tick_lateness_s_);
  node::writeFileAtomically(options_.out_dir + "/result.json", resultJson(world_, summary_));
  std::cout << "world: outcome " << (summary_.failure.empty() ? sim::toString(world_.outcome()) : "failed");
  if (world_.captureTime_s()) std::cout << " at t=" << *world_.captureTime_s() << " s";
  if (!summary_.failure.empty()) std::cout << " (" << summary_.failure << ")";
  std::cout << "; " << world_.collisions().size() << " collision(s), "
            << sim::countByKind(world_.collisions()).strategy() << " of them the USVs' own; " << summary_.late_commands
            << " repeated command(s); result in " << options_.out_dir << "/result.json" << std::endl;
  std::cout << "usv-stats: samples_received=" << [this] {
    std::uint64_t received = hunt_statuses_.counters().samples_received;
    for (const CommandSource& source : command_sources_) received += source.reader->counters().samples_received;
    return received;
  }() << std::endl;
  // Let every reader get the final status before the participant goes away; the own
  // readers go first, so that the peers' final waits do not wait for them.
  participant_.withdrawReaders();
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(2000);  // one bound for both
  fleet_states_.waitForAcknowledgmentsUntil(deadline);
  run_statuses_.waitForAcknowledgmentsUntil(deadline);
  return summary_.failure.empty() ? kExitRunCompleted : kExitRunFailed;
}

}  // namespace usv::world
