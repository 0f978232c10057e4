#pragma once
// Parameters of the path planner, as read from a scenario's `planner:` section.
// Plain data with defaults; the scenario loader checks every range once, at load time,
// and usv::planner::Planner checks them again at construction (throwing).

#include <cstddef>

namespace usv::planner {

enum class Method { kProposed, kBSpline, kAStar };
enum class Heuristic { kEuclidean, kOctile };
/// Grid search: plain A*, or A* with jump-point pruning (same optimal paths, faster).
enum class SearchAlgorithm { kAStar, kJumpPoint };

struct PlannerConfig {
  Method method = Method::kProposed;
  Heuristic heuristic = Heuristic::kEuclidean;  // Eq. 2
  double resolution_m = 1.0;                    // grid cell side, m
  /// Radius Ro of the smoothing arcs, m. The loader raises it to at least
  /// cruise_speed / max_yaw_rate of the slowest-turning vessel (paper-notes: Table 1).
  double turning_radius_m = 15.0;
  double smoothing_square_half_side_m = 6.0;  // Rs of Algorithm 1, m
  double budget_ms = 250.0;                   // wall-clock budget of one query, ms
  double sample_spacing_m = 0.5;              // spacing of the sampled output path, m

  // Not read from YAML (defaults are the intended values; tools may override them).
  SearchAlgorithm search = SearchAlgorithm::kJumpPoint;
  /// r_max, rad/s: a request with a speed u gets a turning radius >= u / r_max.
  double max_yaw_rate_radps = 1.0;
  /// Distance the final path keeps from the planning shapes beyond not touching them, m.
  double clearance_m = 0.0;
  /// Passes of the any-angle refinement after the line-of-sight simplification (0: off).
  int taut_passes = 4;
  /// Expansion budget of the grid search (in addition to the time budget).
  std::size_t max_expansions = static_cast<std::size_t>(-1);
};

}  // namespace usv::planner
