#pragma once
// Replay of a run log: the rows of a log (finished, or still growing while the recorder
// writes it) turned into frames, one per shown tick, each with every vessel's and the
// target's state of that tick and the newest assignment, hunt status and run status at or
// before it; plus the planned paths as they changed. The viewer and usv_plot draw these.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "usv/record/log.hpp"

namespace usv::record {

struct Frame {
  std::uint64_t tick = 0;
  std::int64_t sim_time_ns = 0;
  std::int64_t recv_wall_ns = 0;  ///< when the recorder received this tick's run status (or target)
  std::optional<TargetStateRow> target;
  std::vector<VesselStateRow> vessels;     ///< by vessel id; a vessel missing at this tick keeps its last state
  std::vector<AssignmentRow> assignments;  ///< newest per vessel with tick <= this tick
  std::optional<HuntStatusRow> hunt;       ///< newest with tick <= this tick
  std::optional<RunStatusRow> status;      ///< newest with tick <= this tick
};

struct PathChange {
  std::int64_t sim_time_ns = 0;
  PlannedPathRow path;
};

class TimelineBuilder {
 public:
  /// Frames are kept every `frame_period_ns` of sim time (at least every tick), plus the
  /// final tick. 0 keeps every tick.
  explicit TimelineBuilder(std::int64_t frame_period_ns = 0);

  void add(const Logged<VesselStateRow>& row);
  void add(const Logged<TargetStateRow>& row);
  void add(const Logged<RunStatusRow>& row);
  void add(const Logged<AssignmentRow>& row);
  void add(const Logged<HuntStatusRow>& row);
  void add(const Logged<PlannedPathRow>& row);
  /// The step, when the log's meta gives it (otherwise learned from the rows).
  void setStep(std::int64_t step_ns);

  /// Frames whose every piece must have arrived: all ticks up to a couple of ticks behind
  /// the newest state, or every tick when `all` (no more rows will come).
  std::vector<Frame> takeFrames(bool all);
  std::vector<PathChange> takePaths();

  bool finished() const { return final_tick_.has_value(); }

 private:
  struct PendingTick {
    std::optional<TargetStateRow> target;
    std::map<std::uint16_t, VesselStateRow> vessels;
    std::optional<RunStatusRow> status;
    std::int64_t recv_wall_ns = 0;
    std::int64_t sim_time_ns = 0;
  };
  PendingTick& pending(std::uint64_t tick);
  bool keep(std::uint64_t tick) const;
  void learnStep(std::int64_t sim_time_ns, std::uint64_t tick);

  std::int64_t frame_period_ns_;
  std::optional<std::int64_t> step_ns_;
  std::map<std::uint64_t, PendingTick> pending_;
  std::multimap<std::uint64_t, AssignmentRow> assignments_;
  std::multimap<std::uint64_t, HuntStatusRow> hunts_;
  std::vector<PathChange> paths_;
  // What frames carry forward.
  std::map<std::uint16_t, VesselStateRow> last_vessels_;
  std::optional<TargetStateRow> last_target_;
  std::map<std::uint16_t, AssignmentRow> current_assignments_;
  std::optional<HuntStatusRow> current_hunt_;
  std::optional<RunStatusRow> current_status_;
  std::optional<std::uint64_t> emitted_up_to_;
  std::optional<std::uint64_t> final_tick_;
  std::uint64_t newest_vessel_tick_ = 0;
  std::uint64_t newest_target_tick_ = 0;
  std::uint64_t newest_status_tick_ = 0;
};

/// Reads a log into a TimelineBuilder: everything at once, or, for a growing log, what has
/// been committed since the previous poll.
class LogFollower {
 public:
  explicit LogFollower(LogReader& log) : log_(log) {}
  /// Reads every row committed since the last poll (one consistent snapshot) into the
  /// builder. Returns the number of rows read.
  std::size_t poll(TimelineBuilder& builder);

 private:
  LogReader& log_;
  std::int64_t vessel_seq_ = 0, target_seq_ = 0, status_seq_ = 0, assignment_seq_ = 0, hunt_seq_ = 0, path_seq_ = 0;
  bool step_known_ = false;
};

/// The whole timeline of a finished (or interrupted) log.
struct Timeline {
  std::optional<ObstacleMapRow> map;
  std::map<std::string, std::string> meta;
  std::vector<Frame> frames;
  std::vector<PathChange> paths;
};
Timeline readTimeline(const std::string& log_path, std::int64_t frame_period_ns = 0);

}  // namespace usv::record
