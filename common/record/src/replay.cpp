#include "usv/record/replay.hpp"

#include <algorithm>
#include <cstdlib>

namespace usv::record {
namespace {
// Rows of tick k from different topics reach the recorder in any order; a tick is taken
// as complete once every state topic has gone this many ticks past it.
constexpr std::uint64_t kSettleTicks = 2;
}  // namespace

TimelineBuilder::TimelineBuilder(std::int64_t frame_period_ns)
    : frame_period_ns_(std::max<std::int64_t>(0, frame_period_ns)) {}

void TimelineBuilder::setStep(std::int64_t step_ns) {
  if (step_ns > 0) step_ns_ = step_ns;
}

void TimelineBuilder::learnStep(std::int64_t sim_time_ns, std::uint64_t tick) {
  if (!step_ns_ && tick > 0 && sim_time_ns > 0) step_ns_ = sim_time_ns / static_cast<std::int64_t>(tick);
}

TimelineBuilder::PendingTick& TimelineBuilder::pending(std::uint64_t tick) { return pending_[tick]; }

bool TimelineBuilder::keep(std::uint64_t tick) const {
  if (final_tick_ && tick == *final_tick_) return true;
  if (frame_period_ns_ == 0 || !step_ns_) return true;
  const auto stride = static_cast<std::uint64_t>(std::max<std::int64_t>(1, frame_period_ns_ / *step_ns_));
  return tick % stride == 0;
}

void TimelineBuilder::add(const Logged<VesselStateRow>& r) {
  if (emitted_up_to_ && r.row.tick <= *emitted_up_to_) return;  // too late for its frame
  learnStep(r.row.sim_time_ns, r.row.tick);
  PendingTick& p = pending(r.row.tick);
  p.vessels[r.row.vessel_id] = r.row;
  p.sim_time_ns = r.row.sim_time_ns;
  if (p.recv_wall_ns == 0) p.recv_wall_ns = r.recv_wall_ns;
  newest_vessel_tick_ = std::max(newest_vessel_tick_, r.row.tick);
}

void TimelineBuilder::add(const Logged<TargetStateRow>& r) {
  if (emitted_up_to_ && r.row.tick <= *emitted_up_to_) return;
  learnStep(r.row.sim_time_ns, r.row.tick);
  PendingTick& p = pending(r.row.tick);
  p.target = r.row;
  p.sim_time_ns = r.row.sim_time_ns;
  p.recv_wall_ns = r.recv_wall_ns;
  newest_target_tick_ = std::max(newest_target_tick_, r.row.tick);
}

void TimelineBuilder::add(const Logged<RunStatusRow>& r) {
  if (r.row.finished) final_tick_ = r.row.tick;
  if (emitted_up_to_ && r.row.tick <= *emitted_up_to_) return;
  learnStep(r.row.sim_time_ns, r.row.tick);
  PendingTick& p = pending(r.row.tick);
  // The final status repeats the last tick's number: it wins.
  p.status = r.row;
  p.sim_time_ns = r.row.sim_time_ns;
  p.recv_wall_ns = r.recv_wall_ns;
  newest_status_tick_ = std::max(newest_status_tick_, r.row.tick);
}

void TimelineBuilder::add(const Logged<AssignmentRow>& r) { assignments_.emplace(r.row.tick, r.row); }
void TimelineBuilder::add(const Logged<HuntStatusRow>& r) { hunts_.emplace(r.row.tick, r.row); }

void TimelineBuilder::add(const Logged<PlannedPathRow>& r) {
  std::int64_t t = r.sim_time_ns.value_or(0);
  if (!r.sim_time_ns && step_ns_) t = static_cast<std::int64_t>(r.row.tick) * *step_ns_;
  paths_.push_back({t, r.row});
}

std::vector<Frame> TimelineBuilder::takeFrames(bool all) {
  std::vector<Frame> frames;
  if (pending_.empty()) return frames;
  std::uint64_t frontier = pending_.rbegin()->first;
  if (!all) {
    const std::uint64_t newest = std::min({newest_vessel_tick_, newest_target_tick_, newest_status_tick_});
    const bool final_complete = final_tick_ && newest >= *final_tick_;
    if (!final_complete) {
      if (newest < kSettleTicks) return frames;
      frontier = newest - kSettleTicks;
    }
  }
  while (!pending_.empty() && pending_.begin()->first <= frontier) {
    const std::uint64_t tick = pending_.begin()->first;
    PendingTick p = std::move(pending_.begin()->second);
    pending_.erase(pending_.begin());
    for (auto& [id, v] : p.vessels) last_vessels_[id] = v;
    if (p.target) last_target_ = p.target;
    if (p.status) current_status_ = p.status;
    for (auto a = assignments_.begin(); a != assignments_.end() && a->first <= tick; a = assignments_.erase(a)) {
      current_assignments_[a->second.vessel_id] = a->second;
    }
    for (auto h = hunts_.begin(); h != hunts_.end() && h->first <= tick; h = hunts_.erase(h)) current_hunt_ = h->second;
    emitted_up_to_ = tick;
    if (!keep(tick)) continue;
    Frame f;
    f.tick = tick;
    f.sim_time_ns = p.sim_time_ns;
    f.recv_wall_ns = p.recv_wall_ns;
    f.target = last_target_;
    for (const auto& [id, v] : last_vessels_) f.vessels.push_back(v);
    for (const auto& [id, a] : current_assignments_) f.assignments.push_back(a);
    f.hunt = current_hunt_;
    f.status = current_status_;
    frames.push_back(std::move(f));
  }
  return frames;
}

std::vector<PathChange> TimelineBuilder::takePaths() {
  std::vector<PathChange> taken;
  taken.swap(paths_);
  return taken;
}

std::size_t LogFollower::poll(TimelineBuilder& builder) {
  std::size_t rows = 0;
  log_.snapshot([&](LogReader& log) {
    if (!step_known_) {
      const auto meta = log.meta();
      if (const auto step = meta.find("step_ns"); step != meta.end()) {
        // A malformed value is ignored: the step is then learned from the states.
        char* end = nullptr;
        const long long step_ns = std::strtoll(step->second.c_str(), &end, 10);
        if (end != step->second.c_str() && *end == '\0' && step_ns > 0) builder.setStep(step_ns);
        step_known_ = true;
      }
    }
    auto feed = [&](auto rows_read, std::int64_t& after) {
      for (const auto& r : rows_read) builder.add(r);
      if (!rows_read.empty()) after = rows_read.back().seq;
      rows += rows_read.size();
    };
    feed(log.vesselStates(vessel_seq_), vessel_seq_);
    feed(log.targetStates(target_seq_), target_seq_);
    feed(log.runStatuses(status_seq_), status_seq_);
    feed(log.assignments(assignment_seq_), assignment_seq_);
    feed(log.huntStatuses(hunt_seq_), hunt_seq_);
    feed(log.plannedPaths(path_seq_), path_seq_);
  });
  return rows;
}

Timeline readTimeline(const std::string& log_path, std::int64_t frame_period_ns) {
  LogReader log(log_path);
  Timeline timeline;
  TimelineBuilder builder(frame_period_ns);
  LogFollower follower(log);
  follower.poll(builder);
  log.snapshot([&](LogReader& reader) {
    timeline.meta = reader.meta();
    if (auto map = reader.obstacleMap()) timeline.map = std::move(map->row);
  });
  timeline.frames = builder.takeFrames(true);
  timeline.paths = builder.takePaths();
  return timeline;
}

}  // namespace usv::record
