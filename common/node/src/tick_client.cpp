#include "usv/node/tick_client.hpp"

#include <algorithm>

#include "usv/dds/vessel_filter.hpp"
#include "usv/node/shutdown.hpp"

namespace usv::node {

dds::DdsOptions forTimeMode(dds::DdsOptions options, scenario::TimeMode mode) {
  if (mode == scenario::TimeMode::kLockStep) {
    options.participant_lease_s = kLockStepParticipantLease_s;
    options.lease_announcement_s = kLockStepLeaseAnnouncement_s;
    options.lossless_writers = true;
  }
  return options;
}

const char* toString(TickWait wait) {
  switch (wait) {
    case TickWait::kReady: return "ready";
    case TickWait::kFinished: return "finished";
    case TickWait::kWorldGone: return "world gone";
    case TickWait::kStopped: return "stopped";
  }
  return "?";
}

TickClient::TickClient(dds::Participant& participant, TickClientOptions options)
    : options_(std::move(options)), wake_(std::make_shared<dds::WakeSignal>()) {
  wakeOnStop(wake_);
  const std::size_t fleet_size =
      options_.vessel_ids.empty() ? std::max<std::size_t>(options_.fleet_size_without_ids, 1) : options_.vessel_ids.size();
  dds::ReaderOptions latest_only;
  latest_only.queue_limit = 0;
  latest_only.wake = wake_;
  // Lock-step: room in the reader for samples that arrive after a lost one, until the lost
  // one is repaired. With KEEP_LAST 1 a later sample fills the history and the repaired
  // one finds no room: measured with 10-30 % UDP loss, runs stalled for 20 s.
  latest_only.keep_every_sample = options_.lock_step;

  dds::ReaderOptions fleet_options = latest_only;
  fleet_options.queue_limit = 16;  // taken at every wake; the newest tick is what counts
  fleet_reader_ = std::make_unique<dds::Subscriber<dds::FleetStateTopic>>(participant, fleet_size, fleet_options);
  if (options_.own_vessel) {
    dds::ReaderOptions own_only = latest_only;
    const std::uint16_t own = *options_.own_vessel;
    own_only.accept_key = [own](dds::InstanceKey key) { return key == own; };
    own_only.content_filter = dds::kVesselFilterExpression;
    own_only.content_filter_parameters = {std::to_string(own)};
    assignment_reader_ = std::make_unique<dds::Subscriber<dds::AssignmentTopic>>(participant, fleet_size, own_only);
    command_writer_ = std::make_unique<dds::Publisher<dds::VesselCommandTopic>>(participant, fleet_size, wake_);
  }
  if (options_.want_map) {
    map_reader_ = std::make_unique<dds::Subscriber<dds::ObstacleMapTopic>>(participant, fleet_size, latest_only);
  }
  next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
}

const msg::VesselState* TickClient::vessel(std::uint16_t id) const {
  for (const msg::VesselState& v : fleet_.vessels()) {
    if (v.vessel_id() == id) return &v;
  }
  return nullptr;
}

bool TickClient::takeFleet() {
  bool changed = false;
  for (auto& received : fleet_reader_->takeAllWithWriters()) {
    // The world's writer is the one that delivered the first fleet state; a second writer
    // of this topic is a stranger and changes nothing.
    if (!world_writer_) world_writer_ = received.writer;
    if (received.writer != *world_writer_) {
      ++foreign_fleet_samples_;
      continue;
    }
    const msg::FleetState& s = received.sample;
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

void TickClient::takeAssignments() {
  if (!assignment_reader_) return;
  auto latest = assignment_reader_->latest(*options_.own_vessel);
  if (latest && (!assignment_ || latest->tick() >= assignment_->tick())) assignment_ = std::move(latest);
}

bool TickClient::complete(std::uint64_t min_tick) const {
  if (!have_fleet_ || fleet_.tick() < min_tick) return false;
  if (!options_.lock_step) return fresh_fleet_;
  // An answer written before the world's command reader matched ours would be lost.
  if (command_writer_ && command_writer_->matchedSubscribers() == 0) return false;
  if (!options_.wait_for_assignment || !assignment_reader_) return true;
  return assignment_ && assignment_->tick() >= fleet_.tick();
}

std::optional<TickWait> TickClient::endOfRun() const {
  if (stopRequested()) return TickWait::kStopped;
  if (have_fleet_ && fleet_.status().finished()) return TickWait::kFinished;
  if (world_seen_ && fleet_reader_->matchedPublishers() == 0) return TickWait::kWorldGone;
  return std::nullopt;
}

void TickClient::keepAlive() {
  if (!command_writer_) return;
  if (last_answer_) command_writer_->write(*last_answer_);
  else command_writer_->assertLiveliness();
}

TickWait TickClient::waitForTick(std::uint64_t min_tick) {
  for (;;) {
    const std::uint64_t seen = wake_->generation();
    takeFleet();
    takeAssignments();
    if (complete(min_tick)) {
      fresh_fleet_ = false;
      return TickWait::kReady;
    }
    if (const auto end = endOfRun()) return *end;
    if (!wake_->waitChange(seen, next_keep_alive_)) {
      keepAlive();
      next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
    }
  }
}

TickWait TickClient::waitForMap() {
  for (;;) {
    const std::uint64_t seen = wake_->generation();
    if (map_reader_) {
      if (auto map = map_reader_->latest()) {
        map_ = std::move(map);
        return TickWait::kReady;
      }
    }
    takeFleet();
    if (const auto end = endOfRun()) return *end;
    if (!wake_->waitChange(seen, next_keep_alive_)) {
      keepAlive();
      next_keep_alive_ = dds::WakeSignal::Clock::now() + options_.keep_alive_period;
    }
  }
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

bool TickClient::waitForAcknowledgments(std::chrono::milliseconds timeout) {
  return command_writer_ && command_writer_->waitForAcknowledgments(timeout);
}

std::uint64_t TickClient::samplesReceived() const {
  std::uint64_t n = fleet_reader_->counters().samples_received;
  if (assignment_reader_) n += assignment_reader_->counters().samples_received;
  if (map_reader_) n += map_reader_->counters().samples_received;
  return n;
}

}  // namespace usv::node
