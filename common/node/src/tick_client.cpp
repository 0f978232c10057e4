#include "usv/node/tick_client.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "usv/node/shutdown.hpp"

namespace usv::node {
namespace {

/// The entry of vessel `own` in a fleet assignment, if it has one.
const msg::Assignment* ownAssignment(const msg::FleetAssignment& fleet, std::uint16_t own) {
  for (const msg::Assignment& a : fleet.assignments()) {
    if (a.vessel_id() == own) return &a;
  }
  return nullptr;
}

}  // namespace

dds::DdsOptions forTimeMode(dds::DdsOptions options, scenario::TimeMode mode) {
  if (mode == scenario::TimeMode::kLockStep) {
    options.participant_lease_s = kLockStepParticipantLease_s;
    options.lease_announcement_s = kLockStepLeaseAnnouncement_s;
    options.lossless_writers = true;
    options.lock_step = true;
  }
  return options;
}

std::uint64_t lastPossibleTick(const scenario::Scenario& scenario) {
  return static_cast<std::uint64_t>(std::llround(scenario.simulation.time_limit_s / scenario.simulation.step_s)) + 1;
}

const char* toString(TickWait wait) {
  switch (wait) {
    case TickWait::kReady: return "ready";
    case TickWait::kFinished: return "finished";
    case TickWait::kWorldGone: return "world gone";
    case TickWait::kStopped: return "stopped";
    case TickWait::kInterrupted: return "interrupted";
  }
  return "?";
}

TickClient::TickClient(dds::Participant& participant, TickClientOptions options)
    : options_(std::move(options)),
      wake_(std::make_shared<dds::WakeSignal>()),
      pair_gate_(std::make_shared<dds::TickPairGate>()) {
  wakeOnStop(wake_);
  const std::size_t fleet_size = options_.vessel_ids.empty() ? std::max<std::size_t>(options_.fleet_size_without_ids, 1)
                                                             : options_.vessel_ids.size();
  dds::ReaderOptions latest_only;
  latest_only.queue_limit = 0;
  latest_only.wake = wake_;
  // Lock-step: room in the reader for samples that arrive after a lost one, until the lost
  // one is repaired. With KEEP_LAST 1 a later sample fills the history and the repaired
  // one finds no room: measured with 10-30 % UDP loss, runs stalled for 20 s.
  latest_only.keep_every_sample = options_.lock_step;

  dds::ReaderOptions fleet_options = latest_only;
  fleet_options.queue_limit = 16;  // taken at every wake; the newest tick is what counts
  // every_tick: each tick is computed in turn, and the world does not wait for this
  // process: room for every tick of the run rather than dropping one.
  if (options_.every_tick) fleet_options.queue_limit = options_.last_tick ? *options_.last_tick + 2 : 65536;
  fleet_options.on_writer_matched = [gone = gone_fleet_writers_, start = dds::WakeSignal::Clock::now()](
                                        const dds::WriterId& writer, bool matched) {
    const std::lock_guard<std::mutex> lock(gone->mutex);
    if (gone->history.size() < 600) {
      const double after_s = std::chrono::duration<double>(dds::WakeSignal::Clock::now() - start).count();
      char event[96];
      std::snprintf(event, sizeof event, "%s%s at %.2f s; ", matched ? "matched " : "unmatched ",
                    dds::describeWriter(writer).c_str(), after_s);
      gone->history += event;
    }
    if (!matched) gone->writers.push_back(writer);
  };
  // Lock-step agents need the fleet state and their assignment of a tick: the second to
  // arrive wakes the wait, not each (a final status always does).
  const bool pair_gated = options_.lock_step && options_.wait_for_assignment && options_.own_vessel;
  dds::Subscriber<dds::FleetStateTopic>::WakeFor fleet_wake_for;
  if (pair_gated) {
    fleet_wake_for = [gate = pair_gate_](const msg::FleetState& s) {
      return gate->firstArrived(s.tick()) || s.status().finished();
    };
  }
  fleet_reader_ = std::make_unique<dds::Subscriber<dds::FleetStateTopic>>(participant, fleet_size, fleet_options,
                                                                          std::move(fleet_wake_for));
  if (options_.own_vessel) {
    // usv/fleet_assignment, not the keyed usv/assignment: a content filter per agent there
    // made the coordinator send every other agent a GAP per vessel, N^2 messages a tick.
    dds::ReaderOptions assignment_options = latest_only;
    const std::uint16_t own = *options_.own_vessel;
    assignment_options.queue_limit = 16;  // with the writer of each: the coordinator in charge is checked
    assignment_options.on_writer_matched = [coordinator = coordinator_](const dds::WriterId& writer, bool matched) {
      coordinator->noteWriterMatched(dds::participantOf(writer), matched);
    };
    dds::Subscriber<dds::FleetAssignmentTopic>::WakeFor assignment_wake_for;
    if (pair_gated) {
      assignment_wake_for = [gate = pair_gate_, own](const msg::FleetAssignment& f) {
        return ownAssignment(f, own) != nullptr && gate->secondArrived(f.tick());
      };
    }
    assignment_reader_ = std::make_unique<dds::Subscriber<dds::FleetAssignmentTopic>>(
        participant, fleet_size, assignment_options, std::move(assignment_wake_for));
    // Secure runs: the writer lives in its vessel's partition, the only one this
    // identity may publish commands in (deploy/pki.sh; the world reads each vessel there).
    const std::string partition =
        participant.secure() ? dds::vesselCommandPartition(options_.command_partition_vessel.value_or(own)) : "";
    command_writer_ =
        std::make_unique<dds::Publisher<dds::VesselCommandTopic>>(participant, fleet_size, wake_, partition);
  }
  if (options_.want_map) {
    dds::ReaderOptions map_options = latest_only;
    map_options.queue_limit = 16;  // with the writer of each: only the world's is taken
    map_reader_ = std::make_unique<dds::Subscriber<dds::ObstacleMapTopic>>(participant, fleet_size, map_options);
  }
  next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
}

const msg::VesselState* TickClient::vessel(std::uint16_t id) const {
  for (const msg::VesselState& v : fleet_.vessels()) {
    if (v.vessel_id() == id) return &v;
  }
  return nullptr;
}

bool TickClient::worldWriterGone() {
  std::vector<dds::WriterId> gone;
  {
    const std::lock_guard<std::mutex> lock(gone_fleet_writers_->mutex);
    gone.swap(gone_fleet_writers_->writers);
  }
  for (const dds::WriterId& w : gone) {
    if (world_writer_ && w == *world_writer_) world_writer_gone_ = true;
  }
  return world_writer_gone_;
}

std::string TickClient::worldGoneReason() const {
  std::string reason = world_writer_gone_ ? "the world's usv/fleet_state writer went away"
                                          : "no usv/fleet_state writer is matched any more";
  reason += " (fleet states taken: " + std::to_string(fleet_reader_->counters().samples_received) + "; ";
  const std::lock_guard<std::mutex> lock(gone_fleet_writers_->mutex);
  return reason + gone_fleet_writers_->history + "since this process joined)";
}

bool TickClient::plausibleFleet(const msg::FleetState& s) const {
  if (options_.last_tick && s.tick() > *options_.last_tick) return false;
  // The world stamps every part of a fleet state with the tick of the whole.
  if (s.status().tick() != s.tick() || s.target().tick() != s.tick()) return false;
  for (const msg::VesselState& v : s.vessels()) {
    if (v.tick() != s.tick()) return false;
  }
  return true;
}

bool TickClient::takeFleet() {
  bool changed = false;
  for (auto& received : fleet_reader_->takeAllWithWriters()) {
    // The world's writer is the one that delivered the first fleet state; a second writer
    // of this topic is a stranger and changes nothing.
    if (!world_writer_) world_writer_ = received.writer;
    if (received.writer != *world_writer_) {
      if (foreign_fleet_samples_++ == 0) {
        std::cerr << "refused usv/fleet_state from writer " << dds::describeWriter(received.writer) << ": the world is "
                  << dds::describeWriter(*world_writer_) << "\n";
      }
      continue;
    }
    const msg::FleetState& s = received.sample;
    if (!plausibleFleet(s)) {
      if (implausible_fleet_samples_++ == 0) {
        std::cerr << "refused usv/fleet_state of tick " << s.tick()
                  << ": beyond the run's last tick or stamped inconsistently\n";
      }
      continue;
    }
    if (options_.every_tick && options_.lock_step) {
      const msg::FleetState* newest = queued_fleet_.empty() ? (have_fleet_ ? &fleet_ : nullptr) : &queued_fleet_.back();
      if (newest == nullptr || s.tick() > newest->tick() || (s.status().finished() && !newest->status().finished())) {
        queued_fleet_.push_back(s);
        changed = true;
      }
      continue;
    }
    // Ticks only go forward; the final status is kept whatever its tick.
    if (!have_fleet_ || s.tick() > fleet_.tick() || (s.status().finished() && !fleet_.status().finished())) {
      fleet_ = s;
      have_fleet_ = true;
      fresh_fleet_ = true;
      changed = true;
    }
  }
  if (fleet_reader_->matchedPublishers() > 0 || have_fleet_) world_seen_ = true;
  return changed;
}

bool TickClient::nextQueued(std::uint64_t min_tick) {
  // One tick at a time: the caller computes each of them before asking for the next.
  if (queued_fleet_.empty() || (have_fleet_ && fleet_.tick() >= min_tick)) return false;
  fleet_ = std::move(queued_fleet_.front());
  queued_fleet_.pop_front();
  have_fleet_ = true;
  fresh_fleet_ = true;
  return true;
}

void TickClient::adoptAssignment(const msg::Assignment& a) {
  if (!assignment_ || a.tick() >= assignment_->tick()) assignment_ = a;
}

void TickClient::takeAssignments() {
  // Ticks are judged against the fleet's: until the first fleet state the samples wait.
  if (!assignment_reader_ || !have_fleet_) return;
  for (auto& received : assignment_reader_->takeAllWithWriters()) {
    const msg::Assignment* own = ownAssignment(received.sample, *options_.own_vessel);
    if (own == nullptr) continue;  // no assignment for this vessel this tick
    const msg::Assignment& a = *own;
    if (a.tick() != received.sample.tick()) {
      if (refused_assignments_++ < 10) {
        std::cerr << "refused usv/fleet_assignment of tick " << received.sample.tick() << " from writer "
                  << dds::describeWriter(received.writer) << ": its entry for vessel " << a.vessel_id()
                  << " is stamped tick " << a.tick() << "\n";
      }
      continue;
    }
    // Lock-step: the coordinator computes tick k+1 only after the world published it,
    // which it did only after this vessel answered tick k, so never beyond our tick + 1.
    const bool beyond_world =
        (options_.last_tick && a.tick() > *options_.last_tick) || (options_.lock_step && a.tick() > fleet_.tick() + 1);
    const dds::ParticipantPrefix from = dds::participantOf(received.writer);
    if (beyond_world) {
      if (refused_assignments_++ < 10) {
        std::cerr << "refused usv/fleet_assignment of tick " << a.tick() << " from writer "
                  << dds::describeWriter(received.writer) << ": the world is at tick " << fleet_.tick() << "\n";
      }
      continue;
    }
    if (coordinator_->check(from) == dds::ParticipantBinding::Verdict::kStranger) {
      auto& held = held_assignments_[from];
      if (held.tick() <= a.tick()) held = a;
      if (refused_assignments_++ < 10) {
        std::cerr << "refused usv/fleet_assignment from writer " << dds::describeWriter(received.writer)
                  << ": another coordinator is in charge\n";
      }
      continue;
    }
    adoptAssignment(a);
  }
  // The coordinator in charge has gone (a restart): the newest assignment held from a
  // participant still there becomes the first of the new one.
  if (!coordinator_->owner() && !held_assignments_.empty()) {
    auto newest = held_assignments_.end();
    for (auto it = held_assignments_.begin(); it != held_assignments_.end(); ++it) {
      if (coordinator_->present(it->first) &&
          (newest == held_assignments_.end() || it->second.tick() > newest->second.tick())) {
        newest = it;
      }
    }
    if (newest != held_assignments_.end() && coordinator_->bind(newest->first)) {
      ++coordinator_changes_;
      std::cerr << "usv/fleet_assignment: coordinator " << dds::describeParticipant(newest->first)
                << " is now in charge\n";
      adoptAssignment(newest->second);
    }
    held_assignments_.clear();
  } else if (!coordinator_->owner()) {
    held_assignments_.clear();
  }
}

void TickClient::takeMaps() {
  for (auto& received : map_reader_->takeAllWithWriters()) {
    held_maps_.emplace_back(dds::participantOf(received.writer), std::move(received.sample));
  }
  // The map is the world's: written by the participant of the fleet states' writer. Until
  // that is known, maps wait.
  if (!world_writer_) return;
  const dds::ParticipantPrefix world = dds::participantOf(*world_writer_);
  for (auto& [from, map] : held_maps_) {
    if (from == world) {
      if (!map_) map_ = std::move(map);
    } else if (foreign_maps_++ < 10) {
      std::cerr << "refused usv/obstacle_map from participant " << dds::describeParticipant(from) << ": the world is "
                << dds::describeParticipant(world) << "\n";
    }
  }
  held_maps_.clear();
}

std::string TickClient::refusalSummary() const {
  if (refusedSamples() == 0 && coordinator_changes_ == 0) return "";
  return "refused_samples=" + std::to_string(refusedSamples()) + " (fleet_state from strangers " +
         std::to_string(foreign_fleet_samples_) + ", implausible fleet_state " +
         std::to_string(implausible_fleet_samples_) + ", obstacle_map " + std::to_string(foreign_maps_) +
         ", assignment " + std::to_string(refused_assignments_) + "), coordinator changes " +
         std::to_string(coordinator_changes_);
}

bool TickClient::complete(std::uint64_t min_tick) {
  if (!have_fleet_ || fleet_.tick() < min_tick) return false;
  if (!options_.lock_step) return fresh_fleet_;
  if (command_writer_) {
    // An answer written before the world's command reader matched ours would be lost.
    const std::size_t readers = command_writer_->matchedSubscribers();
    if (readers == 0) return false;
    // Only the first answer waits for the others: a recorder that dies later must not stop the run.
    if (!first_answer_readers_matched_ && readers < options_.first_answer_readers) return false;
    first_answer_readers_matched_ = true;
  }
  if (!options_.wait_for_assignment || !assignment_reader_) return true;
  // Nobody answers the final status (docs/topics.md section 6, rule 8): whether the
  // coordinator's assignment of that tick came before the end was seen would decide whether
  // the recorder logs a command for it.
  if (fleet_.status().finished()) return false;
  return assignment_ && assignment_->tick() >= fleet_.tick();
}

std::optional<TickWait> TickClient::endOfRun() const {
  if (cli::stopRequested()) return TickWait::kStopped;
  if (have_fleet_ && fleet_.status().finished()) return TickWait::kFinished;
  if (world_seen_ && fleet_reader_->matchedPublishers() == 0) return TickWait::kWorldGone;
  if (world_writer_gone_) return TickWait::kWorldGone;  // a stranger's writer may still be matched
  return std::nullopt;
}

void TickClient::keepAlive() {
  if (!command_writer_) return;
  if (last_answer_)
    command_writer_->write(*last_answer_);
  else
    command_writer_->assertLiveliness();
}

TickWait TickClient::waitForTick(std::uint64_t min_tick) {
  for (;;) {
    const std::uint64_t seen = wake_->generation();
    takeFleet();
    worldWriterGone();
    takeAssignments();
    if (map_reader_) takeMaps();  // a map arriving later is counted, never taken
    nextQueued(min_tick);
    if (complete(min_tick)) {
      fresh_fleet_ = false;
      return TickWait::kReady;
    }
    // Queued ticks first: the final status and the world's exit come after them.
    if (!queued_fleet_.empty()) continue;
    if (const auto end = endOfRun()) return *end;
    if (options_.interrupt && options_.interrupt()) return TickWait::kInterrupted;
    if (!wake_->waitChange(seen, next_keep_alive_)) {
      keepAlive();
      next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
    }
  }
}

TickWait TickClient::waitForMap() {
  for (;;) {
    const std::uint64_t seen = wake_->generation();
    takeFleet();
    worldWriterGone();
    if (map_reader_) {
      takeMaps();
      if (map_) return TickWait::kReady;
    }
    if (const auto end = endOfRun()) return *end;
    if (!wake_->waitChange(seen, next_keep_alive_)) {
      keepAlive();
      next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
    }
  }
}

TickWait TickClient::takeArrived(bool* fresh_fleet) {
  takeFleet();
  worldWriterGone();
  takeAssignments();
  if (map_reader_) takeMaps();
  *fresh_fleet = fresh_fleet_;
  fresh_fleet_ = false;
  if (const auto end = endOfRun()) return *end;
  return TickWait::kReady;
}

bool TickClient::answer(const msg::VesselCommand& command) {
  if (!command_writer_) return false;
  last_answer_ = command;
  next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
  return command_writer_->write(command);
}

bool TickClient::sendOnce(const msg::VesselCommand& command) {
  return command_writer_ && command_writer_->write(command);
}

bool TickClient::waitForAcknowledgmentsUntil(std::chrono::steady_clock::time_point deadline) {
  return command_writer_ && command_writer_->waitForAcknowledgmentsUntil(deadline);
}

std::uint64_t TickClient::samplesReceived() const {
  std::uint64_t n = fleet_reader_->counters().samples_received;
  if (assignment_reader_) n += assignment_reader_->counters().samples_received;
  if (map_reader_) n += map_reader_->counters().samples_received;
  return n;
}

}  // namespace usv::node
