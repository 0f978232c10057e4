#include "usv/node/standby.hpp"

#include "usv/node/json.hpp"

namespace usv::node {

namespace {
// Outputs of one side kept this many ticks behind the other side's newest: the other's
// sample of an older tick is not coming any more (it joined later, or it went away).
constexpr std::uint64_t kCompareWindowTicks = 64;
}  // namespace

void StandbyTracker::ownTick(std::uint64_t tick, const msg::HuntStatus& status,
                             const std::vector<msg::Assignment>& assignments) {
  if (!first_tick_) first_tick_ = tick;
  if (last_own_tick_ && tick > *last_own_tick_ + 1) skipped_ticks_ += tick - *last_own_tick_ - 1;
  last_own_tick_ = tick;
  ++ticks_computed_;
  if (took_over_) return;  // the primary's samples stopped: nothing left to compare with
  own_recent_statuses_[tick] = status;
  forgetRecentStatusesBefore(primary_last_tick_.value_or(0));
  if (tick > kCompareWindowTicks) forgetRecentStatusesBefore(tick - kCompareWindowTicks);
  if (auto it = primary_status_.find(tick); it != primary_status_.end()) {
    compare(it->second == status, tick);
    ++compared_ticks_;
    primary_status_.erase(it);
  } else {
    own_status_[tick] = status;
  }
  for (const msg::Assignment& a : assignments) {
    const auto key = std::make_pair(tick, a.vessel_id());
    if (auto it = primary_assignments_.find(key); it != primary_assignments_.end()) {
      compare(it->second == a, tick);
      ++compared_assignments_;
      primary_assignments_.erase(it);
    } else {
      own_assignments_[key] = a;
    }
  }
  if (tick > kCompareWindowTicks) forgetOlderThan(tick - kCompareWindowTicks);
}

void StandbyTracker::primaryStatus(const msg::HuntStatus& status, double wall_s) {
  primary_seen_ = true;
  last_primary_wall_s_ = wall_s;
  if (!primary_last_tick_ || status.tick() > *primary_last_tick_) {
    primary_last_tick_ = status.tick();
    forgetRecentStatusesBefore(status.tick());
  }
  noteCoordinatorTick(status.tick(), wall_s);
  if (auto it = own_status_.find(status.tick()); it != own_status_.end()) {
    compare(it->second == status, status.tick());
    ++compared_ticks_;
    own_status_.erase(it);
  } else if (!last_own_tick_ || status.tick() > *last_own_tick_) {
    primary_status_[status.tick()] = status;  // the standby has not computed it yet
  }
}

void StandbyTracker::primaryAssignment(const msg::Assignment& a) {
  primary_seen_ = true;
  const auto key = std::make_pair(a.tick(), a.vessel_id());
  if (auto it = own_assignments_.find(key); it != own_assignments_.end()) {
    compare(it->second == a, a.tick());
    ++compared_assignments_;
    own_assignments_.erase(it);
  } else if (!last_own_tick_ || a.tick() > *last_own_tick_) {
    primary_assignments_[key] = a;
  }
}

void StandbyTracker::primaryFleetAssignment(const msg::FleetAssignment& fleet, double wall_s) {
  primary_seen_ = true;
  last_primary_wall_s_ = wall_s;
  noteCoordinatorTick(fleet.tick(), wall_s);
  for (const msg::Assignment& a : fleet.assignments()) primaryAssignment(a);
}

void StandbyTracker::compare(bool equal, std::uint64_t tick) {
  if (equal) return;
  ++mismatches_;
  if (!first_mismatch_tick_ || tick < *first_mismatch_tick_) first_mismatch_tick_ = tick;
}

void StandbyTracker::forgetOlderThan(std::uint64_t tick) {
  own_status_.erase(own_status_.begin(), own_status_.lower_bound(tick));
  primary_status_.erase(primary_status_.begin(), primary_status_.lower_bound(tick));
  const auto key = std::make_pair(tick, std::uint16_t{0});
  own_assignments_.erase(own_assignments_.begin(), own_assignments_.lower_bound(key));
  primary_assignments_.erase(primary_assignments_.begin(), primary_assignments_.lower_bound(key));
}

void StandbyTracker::forgetRecentStatusesBefore(std::uint64_t tick) {
  own_recent_statuses_.erase(own_recent_statuses_.begin(), own_recent_statuses_.lower_bound(tick));
}

std::vector<msg::HuntStatus> StandbyTracker::statusesToRepeat(std::uint64_t tick) const {
  std::vector<msg::HuntStatus> statuses;
  for (auto it = own_recent_statuses_.begin(); it != own_recent_statuses_.lower_bound(tick); ++it) {
    statuses.push_back(it->second);
  }
  return statuses;
}

void StandbyTracker::noteCoordinatorTick(std::uint64_t tick, double wall_s) {
  if (last_coordinator_tick_ && tick <= last_coordinator_tick_->first) return;  // a repeat
  // From tick 1 on: tick 0 waits until every process of the run has joined.
  if (last_coordinator_tick_ && last_coordinator_tick_->first >= 1) {
    const std::uint64_t gap = tick - last_coordinator_tick_->first;
    const double wall_gap = wall_s - last_coordinator_tick_->second;
    if (gap > longest_gap_ticks_) longest_gap_ticks_ = gap;
    if (wall_gap > longest_gap_wall_s_) longest_gap_wall_s_ = wall_gap;
  }
  last_coordinator_tick_ = std::make_pair(tick, wall_s);
}

void StandbyTracker::tookOver(std::uint64_t tick, double sim_time_s, double wall_s, double detected_wall_s,
                              double wall_clock_s) {
  took_over_ = true;
  takeover_tick_ = tick;
  takeover_sim_time_s_ = sim_time_s;
  takeover_wall_clock_s_ = wall_clock_s;
  detection_s_ = detected_wall_s - last_primary_wall_s_;
  takeover_gap_wall_s_ = wall_s - last_primary_wall_s_;
  own_recent_statuses_.clear();
  own_status_.clear();
  own_assignments_.clear();
  primary_status_.clear();
  primary_assignments_.clear();
}

void StandbyTracker::published(std::uint64_t tick, double wall_s) { noteCoordinatorTick(tick, wall_s); }

std::string StandbyTracker::toJson() const {
  JsonWriter j;
  j.beginObject();
  j.field("role", std::string(took_over_ ? "in charge" : "standby"));
  j.key("first_tick");
  if (first_tick_)
    j.value(static_cast<unsigned long long>(*first_tick_));
  else
    j.null();
  j.field("ticks_computed", static_cast<unsigned long long>(ticks_computed_));
  j.field("skipped_ticks", static_cast<unsigned long long>(skipped_ticks_));
  j.field("in_step", inStep());
  j.field("primary_seen", primary_seen_);
  j.key("primary_last_tick");
  if (primary_last_tick_)
    j.value(static_cast<unsigned long long>(*primary_last_tick_));
  else
    j.null();
  j.field("compared_ticks", static_cast<unsigned long long>(compared_ticks_));
  j.field("compared_assignments", static_cast<unsigned long long>(compared_assignments_));
  j.field("mismatches", static_cast<unsigned long long>(mismatches_));
  j.key("first_mismatch_tick");
  if (first_mismatch_tick_)
    j.value(static_cast<unsigned long long>(*first_mismatch_tick_));
  else
    j.null();
  j.field("took_over", took_over_);
  if (took_over_) {
    j.key("takeover").beginObject();
    j.field("tick", static_cast<unsigned long long>(takeover_tick_));
    j.field("sim_time_s", takeover_sim_time_s_);
    j.field("wall_clock_s", takeover_wall_clock_s_);
    j.field("primary_gone_seen_after_s", detection_s_);
    j.field("first_publication_after_s", takeover_gap_wall_s_);
    j.endObject();
  }
  j.key("longest_assignment_gap").beginObject();
  j.field("ticks", static_cast<unsigned long long>(longest_gap_ticks_));
  j.field("wall_s", longest_gap_wall_s_);
  j.endObject();
  j.field("seamless", seamless());
  j.endObject();
  return j.str();
}

}  // namespace usv::node
