#pragma once
// Parameters of the path planner, as read from a scenario's `planner:` section, declared
// once: the struct and its field table (the scenario loader reads the section from it,
// usv_scenario prints it, a unit test holds docs/scenario.md to it). Plain data with
// defaults; usv::planner::Planner checks the ranges again at construction (throwing).
// Header-only, so that the scenario loader reads them without linking the planner.

#include <cstddef>

#include "usv/settings/field_table.hpp"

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

/// Coarsest grid cell a scenario may ask for, m.
constexpr double kMaxResolution_m = 50.0;

inline const settings::FieldTable<PlannerConfig>& plannerConfigFields() {
  using settings::Range;
  using P = PlannerConfig;
  const auto field = [](auto... args) { return settings::numberField<P>(args...); };
  const auto choice = settings::choiceField<P>;
  const auto with_note = settings::withNote<P>;
  // One setting per entry, laid out as a table; choices in the order of the enums' values.
  // clang-format off
  static const settings::FieldTable<PlannerConfig> table = {
      choice("method", {"proposed", "bspline", "astar"},
             [](const P& p) { return static_cast<std::size_t>(p.method); },
             [](P& p, std::size_t i) { p.method = static_cast<Method>(i); }, "path planner of the agents"),
      choice("heuristic", {"euclidean", "octile"},
             [](const P& p) { return static_cast<std::size_t>(p.heuristic); },
             [](P& p, std::size_t i) { p.heuristic = static_cast<Heuristic>(i); }, "A* heuristic (Eq. 2)"),
      with_note(field("resolution_m", "m", Range::closed(0.1, kMaxResolution_m),
                      [](P& p) -> double& { return p.resolution_m; }, "grid cell side"),
                "and at most 2^27 cells over the map"),
      with_note(field("turning_radius_m", "m", Range::aboveUpTo(0.0, 1.0e4),
                      [](P& p) -> double& { return p.turning_radius_m; }, "radius Ro of the smoothing arcs"),
                "and at least vessel_model.max_surge_mps / max_yaw_rate_radps"),
      field("smoothing_square_half_side_m", "m", Range::aboveUpTo(0.0, 1.0e3),
            [](P& p) -> double& { return p.smoothing_square_half_side_m; }, "Rs of Algorithm 1"),
      field("budget_ms", "ms", Range::closed(0.0, 60000.0), [](P& p) -> double& { return p.budget_ms; },
            "time budget of one query (real time; lock-step runs plan to completion)"),
      field("sample_spacing_m", "m", Range::closed(0.01, 0.5), [](P& p) -> double& { return p.sample_spacing_m; },
            "spacing of the sampled path"),
  };
  // clang-format on
  return table;
}

}  // namespace usv::planner
