#pragma once
// Parameters of the path planner, as read from a scenario's `planner:` section.
// Plain data with defaults; the scenario loader checks every range once, at load time.

namespace usv::planner {

enum class Method { kProposed, kBSpline, kAStar };
enum class Heuristic { kEuclidean, kOctile };

struct PlannerConfig {
  Method method = Method::kProposed;
  Heuristic heuristic = Heuristic::kEuclidean;  // Eq. 2
  double resolution_m = 1.0;                    // grid cell side, m
  /// Radius Ro of the smoothing arcs, m. The loader raises it to at least
  /// cruise_speed / max_yaw_rate of the slowest-turning vessel (paper-notes: Table 1).
  double turning_radius_m = 15.0;
  double smoothing_square_half_side_m = 6.0;    // Rs of Algorithm 1, m
  double budget_ms = 250.0;                     // wall-clock budget of one query, ms
  double sample_spacing_m = 0.5;                // spacing of the sampled output path, m
};

}  // namespace usv::planner
