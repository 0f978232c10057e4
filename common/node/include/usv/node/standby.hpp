#pragma once
// StandbyTracker: the bookkeeping of a hot-standby coordinator (usv_coordinator --standby,
// docs/topics.md section 6.10), kept free of DDS so that it can be tested alone. The
// standby runs the primary's deterministic strategy on the same fleet states; this class
// says whether it really was in step (it saw every tick from tick 0 on), compares its own
// output of each tick with what the primary published for that tick, decides when to take
// over, and measures the longest gap between consecutive coordinator ticks.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "usv/idl/usv.h"

namespace usv::node {

class StandbyTracker {
 public:
  /// The standby computed tick `tick` itself (in shadow or after a take-over).
  void ownTick(std::uint64_t tick, const msg::HuntStatus& status, const std::vector<msg::Assignment>& assignments);
  /// A sample the primary published, received at wall_s (a steady clock, seconds).
  void primaryStatus(const msg::HuntStatus& status, double wall_s);
  void primaryAssignment(const msg::Assignment& assignment);
  /// The primary's usv/fleet_assignment, what the agents act on: each entry is compared as
  /// by primaryAssignment, and its tick counts as a coordinator tick even when the primary
  /// died before its hunt status of that tick.
  void primaryFleetAssignment(const msg::FleetAssignment& fleet, double wall_s);

  bool primarySeen() const { return primary_seen_; }
  /// Take over once the primary that was seen has gone, unless the run is over.
  bool shouldTakeOver(bool primary_present, bool run_finished) const {
    return !took_over_ && primary_seen_ && !primary_present && !run_finished;
  }
  /// The take-over: the standby publishes its output of `tick` now (wall_s), having seen
  /// the primary gone at detected_wall_s; wall_clock_s is the epoch time for the logs.
  void tookOver(std::uint64_t tick, double sim_time_s, double wall_s, double detected_wall_s, double wall_clock_s);
  /// Every tick the standby publishes once in charge (the take-over's tick included).
  void published(std::uint64_t tick, double wall_s);
  /// The own statuses of the ticks before `tick`, from the primary's last status received on:
  /// what the take-over repeats. A primary killed between a tick's fleet assignment and its
  /// status gave the agents that tick but nobody its status, which dates a phase change.
  std::vector<msg::HuntStatus> statusesToRepeat(std::uint64_t tick) const;

  bool tookOver() const { return took_over_; }
  /// Saw tick 0 and every tick after it: its hunt state can equal the primary's.
  bool inStep() const { return first_tick_ && *first_tick_ == 0 && skipped_ticks_ == 0; }
  std::optional<std::uint64_t> firstTick() const { return first_tick_; }
  std::uint64_t skippedTicks() const { return skipped_ticks_; }
  std::uint64_t ticksComputed() const { return ticks_computed_; }
  /// Ticks (and assignments) whose own and primary output were both here and compared.
  std::uint64_t comparedTicks() const { return compared_ticks_; }
  std::uint64_t comparedAssignments() const { return compared_assignments_; }
  /// Compared ticks/assignments that differed; the first tick that did.
  std::uint64_t mismatches() const { return mismatches_; }
  std::optional<std::uint64_t> firstMismatchTick() const { return first_mismatch_tick_; }
  /// Longest step between consecutive coordinator ticks (the primary's hunt statuses and
  /// fleet assignments as received, then the standby's own publications), from tick 1 on
  /// (tick 0 waits for every process to join): in ticks, and in wall seconds.
  std::uint64_t longestGapTicks() const { return longest_gap_ticks_; }
  double longestGapWall_s() const { return longest_gap_wall_s_; }
  /// In step, nothing differed, no coordinator tick was skipped, and it took over.
  bool seamless() const { return took_over_ && inStep() && mismatches_ == 0 && longest_gap_ticks_ <= 1; }

  /// standby.json (docs/deploy.md, "Hot-standby coordinator").
  std::string toJson() const;

 private:
  void noteCoordinatorTick(std::uint64_t tick, double wall_s);
  void compare(bool equal, std::uint64_t tick);
  void forgetOlderThan(std::uint64_t tick);
  void forgetRecentStatusesBefore(std::uint64_t tick);

  std::optional<std::uint64_t> first_tick_;
  std::optional<std::uint64_t> last_own_tick_;
  std::uint64_t skipped_ticks_ = 0;
  std::uint64_t ticks_computed_ = 0;

  // The own statuses from the primary's last status on (at most a compare window).
  std::map<std::uint64_t, msg::HuntStatus> own_recent_statuses_;
  // Outputs waiting for the other side's of the same tick.
  std::map<std::uint64_t, msg::HuntStatus> own_status_, primary_status_;
  std::map<std::pair<std::uint64_t, std::uint16_t>, msg::Assignment> own_assignments_, primary_assignments_;
  std::uint64_t compared_ticks_ = 0;
  std::uint64_t compared_assignments_ = 0;
  std::uint64_t mismatches_ = 0;
  std::optional<std::uint64_t> first_mismatch_tick_;

  bool primary_seen_ = false;
  std::optional<std::uint64_t> primary_last_tick_;
  std::optional<std::pair<std::uint64_t, double>> last_coordinator_tick_;  // tick, wall s
  std::uint64_t longest_gap_ticks_ = 0;
  double longest_gap_wall_s_ = 0.0;

  bool took_over_ = false;
  std::uint64_t takeover_tick_ = 0;
  double takeover_sim_time_s_ = 0.0;
  double takeover_wall_clock_s_ = 0.0;
  double detection_s_ = 0.0;          // last primary sample -> primary seen gone
  double takeover_gap_wall_s_ = 0.0;  // last primary sample -> the standby's first publication
  double last_primary_wall_s_ = 0.0;
};

}  // namespace usv::node
