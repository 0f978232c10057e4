#pragma once
// The smoother of the paper's Algorithm 1 (Sec. 4.1, Eq. 6-12), as a geometric construction.
//
// Input: a polyline through the real turning points (see simplify.hpp). At each turning
// point T the smoother picks where the turn happens, according to where the obstacles
// are (classifyCorner, the paper's three cases):
//   kCutCorner    no obstacle in the square of half-side Rs about T: cut the corner with a
//                 fillet tangent to both legs (the path gets shorter);
//   kTurnLate     obstacles beside the run before T (on the side a turn would swing out
//                 to): stay on that run up to T and turn after it;
//   kTurnEarly    obstacles beside the run after T: turn before T and arrive at T on the
//                 run after it;
//   kAroundCorner obstacles at T only (the path hugs the inside of the corner): turn on a
//                 circle that passes through T, outside the corner.
// Each turn is a circle of radius Ro >= R, and consecutive circles are joined by their
// common tangents (Eq. 11-12), so the result is lines and arcs, G1 continuous, with
// curvature <= 1/R. Every line and arc is checked against the obstacles; a construction
// that collides or cannot be joined is replaced by the next candidate at that corner
// (depth-first, with bounded backtracking), ending with stand-off circles passing farther
// outside T. The smoother never returns a colliding or too-sharp path: if no candidate
// works it fails and says where.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "usv/planner/clearance.hpp"
#include "usv/planner/path.hpp"

namespace usv::planner {

enum class CornerCase { kCutCorner, kTurnLate, kTurnEarly, kAroundCorner };
const char* toString(CornerCase c);

/// How a turn was built: a circle tangent to both legs (fillet), tangent to the run
/// before T at T (late), tangent to the run after T at T (early), through T or `standoff`
/// metres outside it (around), or the start circle honouring the start heading.
enum class Construction { kFillet, kLate, kEarly, kAround, kStartCircle, kNone };
const char* toString(Construction c);

struct SmootherConfig {
  double turning_radius_m = 15.0;   // R: every arc has radius Ro >= R
  double square_half_side_m = 6.0;  // Rs of Algorithm 1
  double clearance_m = 0.0;         // required distance from the obstacles, beyond touching
  /// Try the corner-cutting fillet first at every corner (it is the shortest construction),
  /// so a longer construction is used only where the fillet collides or cannot be joined.
  /// false: follow the paper's case order literally.
  bool prefer_fillet = true;
  /// Stand-off distances (outside T) tried after the constructions above, m.
  std::vector<double> standoff_steps_m{0.5, 1.0, 2.0, 4.0, 8.0};
  /// Corners whose fillets cannot both fit on the leg between them (same turn direction)
  /// are first merged into one turn at the intersection of their outer legs.
  bool merge_tight_corners = true;
  std::size_t max_checks = 3000;  // clearance checks before giving up
};

struct CornerReport {
  std::size_t vertex = 0;  // index in the polyline the smoother was given
  geom::Vec2 turning_point;
  double turn_rad = 0.0;  // signed turn of the polyline at the vertex
  CornerCase corner_case = CornerCase::kCutCorner;
  Construction used = Construction::kNone;
  double radius_m = 0.0;
  double standoff_m = 0.0;
  int attempts = 0;       // candidates tried before the one used
  bool fallback = false;  // neither the case's construction nor the preferred fillet
};

/// How smoothPath ended.
enum class SmoothStatus {
  kNotRun,           // no polyline was smoothed (the default)
  kSmoothed,         // `path` is the smooth path
  kBadInput,         // fewer than two distinct points, or R <= 0
  kNoFeasibleTurn,   // no candidate construction works at some corner (failure says where)
  kCheckLimit,       // max_checks clearance checks were used up
  kBudgetExhausted,  // should_stop returned true
};
const char* toString(SmoothStatus status);

struct SmoothResult {
  SmoothStatus status = SmoothStatus::kNotRun;
  bool ok() const { return status == SmoothStatus::kSmoothed; }
  Path path;
  std::vector<geom::Vec2> polyline;  // the turning points actually smoothed (after merging)
  std::vector<CornerReport> corners;
  std::size_t merged_corners = 0;
  std::size_t checks = 0;
  std::string failure;  // why not, when !ok(), in words
};

/// Classifies the corner prev -> t -> next by the paper's squares (see the file comment).
CornerCase classifyCorner(geom::Vec2 prev, geom::Vec2 t, geom::Vec2 next, const ClearanceOracle& oracle,
                          double square_half_side_m);

/// Smooths `polyline` (at least two points; consecutive points distinct). With a start
/// heading the path leaves polyline[0] along it, turning with radius >= R. `should_stop`
/// (optional) is polled between candidates; when it returns true the smoother fails with
/// status kBudgetExhausted.
SmoothResult smoothPath(const std::vector<geom::Vec2>& polyline, std::optional<double> start_heading_rad,
                        const ClearanceOracle& oracle, const SmootherConfig& config,
                        const std::function<bool()>& should_stop = {});

}  // namespace usv::planner
