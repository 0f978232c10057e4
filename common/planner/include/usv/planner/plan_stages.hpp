#pragma once
// The stages of Planner::plan (planner.hpp), each a function with its own result: what the
// stage produced, or the PlanStatus the query ends with and why. Planner::plan names them
// in order:
//   checkEndpoints -> searchGridPath -> simplifyGridPath -> smoothPolyline -> validateCurve
//   -> sampleCurve
// and, for the baselines, searchGridPath -> gridPathAsPolyline (kAStar) or bsplineOfGridPath
// (kBSpline). The stages read the map through a PlanningWorld (the Planner's grid, search
// and clearance oracles) and the query through a PlanQuery (request, turning radius, clock).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"
#include "usv/planner/clearance.hpp"
#include "usv/planner/grid.hpp"
#include "usv/planner/grid_search.hpp"
#include "usv/planner/path.hpp"
#include "usv/planner/planner.hpp"
#include "usv/planner/planner_config.hpp"
#include "usv/planner/smoother.hpp"

namespace usv::planner {

/// The clock of one query: its deadline, the stage times (one clock reading per stage end,
/// the previous end being the next start) and the first stage in which the deadline was
/// seen to have passed.
class QueryClock {
 public:
  /// Reads the clock once: the query starts then and ends budget_ms later.
  QueryClock(const std::function<double()>& now_ms, double budget_ms);
  double now() const { return now_ms_(); }
  double startMs() const { return start_ms_; }
  double budgetMs() const { return budget_ms_; }
  double deadlineMs() const { return deadline_ms_; }
  /// Starts the first timed stage.
  void startLap() { lap_end_ms_ = now(); }
  /// Ends a stage: ms since the previous lap.
  double lap();
  /// Whether the last lap ended at or past the deadline (then noted as hit in `stage`).
  bool lapPastDeadline(PlanStage stage);
  /// Reads the clock: whether the deadline has passed (then noted as hit in `stage`).
  bool pastDeadline(PlanStage stage);
  /// Notes the deadline as hit in `stage` unless an earlier stage was noted.
  void noteHit(PlanStage stage);
  bool hit() const { return hit_stage_ != PlanStage::kNone; }
  PlanStage hitStage() const { return hit_stage_; }
  /// For the search and the smoother: true once the deadline has passed (reads the clock).
  std::function<bool()> stopAtDeadline() const;
  /// "<what> (budget B ms, hit in stage S)".
  std::string budgetMessage(const char* what) const;

 private:
  const std::function<double()>& now_ms_;
  double start_ms_;
  double budget_ms_;
  double deadline_ms_;
  double lap_end_ms_ = 0.0;
  PlanStage hit_stage_ = PlanStage::kNone;
};

/// What the stages read of the map: the Planner's grid, searcher and clearance oracles.
struct PlanningWorld {
  const geom::Aabb& bounds;
  const OccupancyGrid& grid;
  GridSearch& search;
  SearchResult& search_scratch;      // reused search output buffers
  const ClearanceOracle& planning;   // exact geometry, planning shapes (building)
  const ClearanceOracle& validator;  // FCL when built, else `planning`
  const ClearanceOracle& truth;      // exact geometry, true obstacles
  const std::vector<geom::Obstacle>& true_obstacles;
  const PlannerConfig& config;
};

/// One query as the stages see it.
struct PlanQuery {
  const PlanRequest& request;
  double radius_m;  // R of this request (Planner::turningRadius)
  /// Clearance everything is built with: 1 cm more than is validated, so that FCL and the
  /// exact geometry never disagree about a path that grazes a shape.
  double build_clearance_m;
  QueryClock& clock;
};

/// Why a stage ends the query.
struct StageFailure {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string message;
};

/// What every stage result holds besides its output.
struct StageResult {
  std::optional<StageFailure> failure;  // empty: the stage produced its output
  double ms = 0.0;                      // the stage's time (its lap of the query clock)
  bool ok() const { return !failure.has_value(); }
};

/// checkEndpoints: the free grid cells the search runs between.
struct EndpointCells : StageResult {
  Cell start;
  Cell goal;
};
/// searchGridPath: start, the cell centres of the grid path, goal.
struct GridPath : StageResult {
  std::vector<geom::Vec2> points;
  std::size_t cells = 0;           // grid cells on the path
  std::size_t nodes_expanded = 0;  // also set when the search fails
};
/// simplifyGridPath: the real turning points.
struct SimplifiedPath : StageResult {
  std::vector<geom::Vec2> polyline;
  std::size_t line_of_sight_checks = 0;
};
/// smoothPolyline: lines and arcs of curvature <= 1/R (built, not yet validated).
struct SmoothedPath : StageResult {
  Path curve;                         // empty on failure
  std::vector<CornerReport> corners;  // empty on failure
  /// The turning points smoothed (after merging; a retry's denser polyline, or the start
  /// manoeuvre's); on failure the last polyline the smoother was given.
  std::vector<geom::Vec2> polyline;
  bool used_fallback = false;      // a retry, the start manoeuvre or a corner fallback
  std::string fallback_note;       // which retry or manoeuvre made the path
  std::size_t nodes_expanded = 0;  // by the start manoeuvre's grid searches
};
/// validateCurve: the curve, checked (G1, curvature <= 1/R, clear of the planning shapes).
struct ValidatedPath : StageResult {
  Path curve;  // empty on failure
};
/// sampleCurve, gridPathAsPolyline, bsplineOfGridPath: the final path.
struct SampledOutput : StageResult {
  SampledPath path;
  std::vector<geom::Vec2> polyline;  // baselines: the control points / grid path corners
  double max_curvature = 0.0;        // kBSpline
  double total_turning_deg = 0.0;    // kBSpline
  double validate_ms = 0.0;          // kBSpline: its clearance check
  std::string note;                  // kBSpline: where the spline is infeasible
};

/// Start and goal inside the map, clear of the planning shapes and next to a free cell
/// they see (kStartBlocked / kGoalBlocked otherwise, in that order).
EndpointCells checkEndpoints(const PlanningWorld& world, const PlanQuery& query);
/// Search options of the planner's configuration, stopping at the query's deadline.
SearchOptions plannerSearchOptions(const PlanningWorld& world, const QueryClock& clock);
/// Grid search between the endpoint cells: kBudgetExhausted for a zero budget or a
/// deadline passed during or at the end of the search, kUnreachable when no grid path.
GridPath searchGridPath(const PlanningWorld& world, const PlanQuery& query, const EndpointCells& ends);
/// Divide-and-conquer line-of-sight simplification and any-angle refinement of the grid
/// path; fails only when the deadline has passed at its end (kBudgetExhausted).
SimplifiedPath simplifyGridPath(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path);
/// Algorithm 1 on the simplified polyline; when it fails, retries on denser polylines
/// (legs <= 2R, then <= R/2), then, with a start heading, searches a start manoeuvre.
/// kSmoothingFailed (with a [reproduce: ...] line) or kBudgetExhausted otherwise.
SmoothedPath smoothPolyline(const PlanningWorld& world, const PlanQuery& query, const EndpointCells& ends,
                            const GridPath& grid_path, SimplifiedPath simplified);
/// The whole curve checked with the validator: kSmoothingFailed when it is not G1, too
/// sharp or not clear. A deadline passed here is noted but not a failure (only sampling
/// is left).
ValidatedPath validateCurve(const PlanningWorld& world, const PlanQuery& query, Path curve);
/// Samples every <= sample_spacing_m with arc lengths. Never fails.
SampledOutput sampleCurve(const PlanningWorld& world, const PlanQuery& query, const Path& curve);
/// kAStar: the grid path's corners, sampled. Never fails.
SampledOutput gridPathAsPolyline(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path);
/// kBSpline: a cubic B-spline through the grid path's corners, with a note when it enters
/// the planning shapes or a true obstacle, or is sharper than 1/R. Never fails.
SampledOutput bsplineOfGridPath(const PlanningWorld& world, const PlanQuery& query, const GridPath& grid_path);

/// The free cell a point plans from: its own, else the nearest within three cells whose
/// centre it sees (clear by config.clearance_m); nullopt when none.
std::optional<Cell> snapToFreeCell(const PlanningWorld& world, geom::Vec2 p);

}  // namespace usv::planner
