#pragma once
// The planner of Sec. 4.1 as one object built once per map: the grid is rasterised and
// the collision worlds are built in the constructor, and plan() can then be called many
// times per second (it reuses its search buffers). Not thread-safe: one Planner per thread.
//
// Pipeline of Method::kProposed, one function a stage (plan_stages.hpp): grid search (A* with jump-point pruning, optimal on the
// 8-connected grid) -> divide-and-conquer line-of-sight simplification (simplify.hpp)
// -> Algorithm 1 smoothing into lines and arcs (smoother.hpp) -> validation of the whole
// path with FCL (clearance from the planning shapes, curvature <= 1/R, G1) -> samples.
// kBSpline: grid search -> cubic B-spline on the A* nodes. kAStar: the grid path itself.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"
#include "usv/planner/clearance.hpp"
#include "usv/planner/grid.hpp"
#include "usv/planner/grid_search.hpp"
#include "usv/planner/path.hpp"
#include "usv/planner/planner_config.hpp"
#include "usv/planner/simplify.hpp"
#include "usv/planner/smoother.hpp"

namespace usv::planner {

enum class PlanStatus {
  kFound,
  kStartBlocked,     // start outside the map or inside a planning shape
  kGoalBlocked,      // goal outside the map or inside a planning shape
  kUnreachable,      // no grid path
  kBudgetExhausted,  // the time or expansion budget ran out
  kSmoothingFailed,  // a grid path exists but no feasible smooth path was built
};
const char* toString(PlanStatus status);
const char* toString(Method method);

/// The stage a query was in when its time budget ran out (PathMetrics::budget_stage).
enum class PlanStage { kNone, kStart, kSearch, kSimplify, kSmooth, kStartManoeuvre, kValidate };
/// "start", "search", "simplify", "smooth", "start manoeuvre", "validate"; kNone: "".
const char* toString(PlanStage stage);

// The stages of plan() and what they share (plan_stages.hpp).
struct PlanningWorld;
class QueryClock;
struct SampledOutput;

struct PlanRequest {
  geom::Vec2 start;                         // world frame, m
  std::optional<double> start_heading_rad;  // the path leaves the start along it when set
  geom::Vec2 goal;
  std::optional<Method> method;     // default: the config's
  std::optional<double> budget_ms;  // default: the config's; 0 = no time at all
  /// Speed the vessel will hold, m/s: the turning radius is at least speed / max_yaw_rate.
  std::optional<double> speed_mps;
};

struct StageTimes {
  double search_ms = 0.0;
  double simplify_ms = 0.0;
  double smooth_ms = 0.0;
  double validate_ms = 0.0;
  double sample_ms = 0.0;
  double total_ms = 0.0;  // the whole plan() call
};

struct PathMetrics {
  double length_m = 0.0;
  double total_turning_deg = 0.0;
  double max_curvature = 0.0;         // 1/m; infinity for a polyline with corners
  double min_clearance_m = 0.0;       // from the planning (expanded) shapes
  double min_clearance_true_m = 0.0;  // from the true obstacles
  bool collision_free = false;        // min_clearance_m > required clearance
  bool curvature_ok = false;          // max_curvature <= 1 / R (+ 1e-9)
  double turning_radius_m = 0.0;      // the R the path was checked against
  std::size_t nodes_expanded = 0;
  std::size_t grid_path_cells = 0;
  std::size_t polyline_vertices = 0;
  std::size_t line_of_sight_checks = 0;
  StageTimes time;
  double budget_ms = 0.0;                     // the query's time budget
  bool budget_hit = false;                    // the deadline passed during the query (it ended there)
  PlanStage budget_stage = PlanStage::kNone;  // where (kNone unless budget_hit)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kUnreachable;
  Method method = Method::kProposed;
  std::string message;                // what went wrong, or which fallbacks were used
  SampledPath path;                   // the final path, samples <= sample_spacing_m apart
  Path curve;                         // lines and arcs (kProposed only)
  std::vector<geom::Vec2> grid_path;  // cell centres of the grid path (start and goal exact)
  std::vector<geom::Vec2> polyline;   // simplified turning points (kProposed)
  std::vector<CornerReport> corners;  // how each turn was built (kProposed)
  bool used_fallback = false;         // a fallback of the smoother or of the pipeline was needed
  PathMetrics metrics;
  bool ok() const { return status == PlanStatus::kFound; }
};

struct PlannerOptions {
  /// Monotonic clock in ms used for budgets and stage times; default steady_clock.
  std::function<double()> now_ms;
  /// Build the FCL world and validate final paths with it (else exact geometry only).
  bool validate_with_fcl = true;
  /// Share the grid with the other planning processes of this host through a memory-mapped
  /// grid file (shared_grid.hpp) when it has at least this many cells (default 4 Mi, e.g.
  /// 2 km x 2 km at 1 m); 0: always; SIZE_MAX: never. Smaller grids cost little to build
  /// and hold (2 bits a cell) and stay private.
  std::size_t share_grid_min_cells = std::size_t{1} << 22;
  /// Directory of the grid files; empty: defaultSharedGridDir().
  std::string shared_grid_dir;
};

class Planner {
 public:
  /// Throws std::invalid_argument for a bad configuration (non-positive resolution,
  /// radius, spacing; negative budget; empty bounds).
  Planner(const geom::Aabb& bounds, std::vector<geom::Obstacle> true_obstacles,
          std::vector<geom::Obstacle> planning_obstacles, const PlannerConfig& config, PlannerOptions options = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  PlanResult plan(const PlanRequest& request);
  /// Same, writing into `result` (reusing its buffers).
  void plan(const PlanRequest& request, PlanResult& result);

  const OccupancyGrid& grid() const { return grid_; }
  const PlannerConfig& config() const { return config_; }
  const geom::Aabb& bounds() const { return bounds_; }
  const std::vector<geom::Obstacle>& trueObstacles() const { return true_obstacles_; }
  const std::vector<geom::Obstacle>& planningObstacles() const { return planning_obstacles_; }
  /// R for a request: max(config.turning_radius_m, speed / config.max_yaw_rate_radps).
  double turningRadius(std::optional<double> speed_mps) const;
  /// Exact-geometry clearance from the planning shapes (what line of sight uses).
  const ClearanceOracle& planningClearance() const { return *planning_exact_; }
  const ClearanceOracle& trueClearance() const { return *true_exact_; }
  double rasteriseMs() const { return rasterise_ms_; }
  /// The grid file this planner maps; empty when its grid is private.
  const std::string& sharedGridFile() const { return shared_grid_file_; }
  /// Why a grid that should have been shared is private (the directory or file could not
  /// be used), or that the file was rebuilt and why; empty otherwise.
  const std::string& sharedGridNote() const { return shared_grid_note_; }
  /// Bytes of grid search state held now (grows with the largest query's touched area).
  std::size_t searchStateBytes() const { return search_->stateBytes(); }

 private:
  double now() const;
  void buildGrid();
  /// What the stages of plan() read: this planner's grid, searcher and oracles.
  PlanningWorld planningWorld();
  void startResult(const PlanRequest& request, double budget_ms, PlanResult& result) const;
  void endWithGridPath(PlanResult& result, const QueryClock& clock, SampledOutput sampled) const;
  void endWithBSpline(PlanResult& result, const QueryClock& clock, SampledOutput sampled) const;
  void computeMetrics(PlanResult& result, double radius) const;

  geom::Aabb bounds_;
  std::vector<geom::Obstacle> true_obstacles_;
  std::vector<geom::Obstacle> planning_obstacles_;
  PlannerConfig config_;
  PlannerOptions options_;
  OccupancyGrid grid_;
  std::unique_ptr<GridSearch> search_;
  std::unique_ptr<ExactClearance> planning_exact_;
  std::unique_ptr<ExactClearance> true_exact_;
  std::unique_ptr<FclClearance> planning_fcl_;
  SearchResult search_result_;
  double rasterise_ms_ = 0.0;
  std::string shared_grid_file_;
  std::string shared_grid_note_;
};

/// Checks a line-and-arc path: continuity (position and heading gaps below 1e-6), every
/// piece's curvature <= 1/min_radius, and clearance > clearance_m from the oracle's shapes.
/// Returns an empty string when valid, else what failed.
std::string validatePath(const Path& path, const ClearanceOracle& oracle, double min_radius_m, double clearance_m);

}  // namespace usv::planner
