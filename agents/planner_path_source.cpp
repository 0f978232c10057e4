#include "planner_path_source.hpp"

#include <algorithm>
#include <cmath>

#include "usv/planner/planner.hpp"

namespace usv {
namespace {

guidance::PathStatus toGuidance(planner::PlanStatus status) {
  switch (status) {
    case planner::PlanStatus::kFound: return guidance::PathStatus::kFound;
    case planner::PlanStatus::kStartBlocked: return guidance::PathStatus::kStartBlocked;
    case planner::PlanStatus::kGoalBlocked: return guidance::PathStatus::kGoalBlocked;
    case planner::PlanStatus::kBudgetExhausted: return guidance::PathStatus::kBudgetExhausted;
    case planner::PlanStatus::kUnreachable:
    case planner::PlanStatus::kSmoothingFailed: break;
  }
  return guidance::PathStatus::kUnreachable;
}

// Virtual points move with the target and can fall inside an expanded island, and a
// vessel pushed by the separation law can end up inside one: such ends are moved to the
// nearest free cell centre (searched ring by ring) rather than given up.
std::optional<geom::Vec2> nearestFreePoint(const planner::OccupancyGrid& grid, geom::Vec2 p, double max_distance_m) {
  // A lead point or slot beyond the map edge is planned to from inside it.
  const double half = 0.5 * grid.resolution_m();
  p = {std::clamp(p.x, grid.origin_m().x + half, grid.origin_m().x + grid.width() * grid.resolution_m() - half),
       std::clamp(p.y, grid.origin_m().y + half, grid.origin_m().y + grid.height() * grid.resolution_m() - half)};
  const auto cell = grid.cellOf(p);
  if (cell && grid.isFree(*cell)) return p;
  const int max_ring = static_cast<int>(std::ceil(max_distance_m / grid.resolution_m()));
  const planner::Cell centre =
      cell.value_or(planner::Cell{static_cast<int>(std::floor((p.x - grid.origin_m().x) / grid.resolution_m())),
                                  static_cast<int>(std::floor((p.y - grid.origin_m().y) / grid.resolution_m()))});
  for (int ring = 1; ring <= max_ring; ++ring) {
    std::optional<geom::Vec2> best;
    double best_distance = 0.0;
    for (int dx = -ring; dx <= ring; ++dx) {
      for (int dy = -ring; dy <= ring; ++dy) {
        if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
        const planner::Cell c{centre.x + dx, centre.y + dy};
        if (!grid.isFree(c)) continue;
        const double d = geom::distance(grid.centre(c), p);
        if (!best || d < best_distance) {
          best = grid.centre(c);
          best_distance = d;
        }
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

class PlannerPathSource final : public guidance::PathSource {
 public:
  PlannerPathSource(const scenario::Scenario& scenario, const dds::ObstacleMapData& map)
      : cruise_speed_mps_(scenario.cruise_speed_mps),
        max_shift_m_(4.0 * scenario.planner.turning_radius_m),
        planner_(geom::Aabb{map.bounds_min, map.bounds_max}, map.true_obstacles, map.planning_obstacles,
                 scenario.planner, options(scenario)) {}

  guidance::PlannedPath plan(geom::Vec2 start, double start_heading_rad, geom::Vec2 goal) override {
    guidance::PlannedPath out;
    const auto free_start = nearestFreePoint(planner_.grid(), start, max_shift_m_);
    const auto free_goal = nearestFreePoint(planner_.grid(), goal, max_shift_m_);
    if (!free_start) {
      out.status = guidance::PathStatus::kStartBlocked;
      return out;
    }
    if (!free_goal) {
      out.status = guidance::PathStatus::kGoalBlocked;
      return out;
    }
    planner::PlanRequest request;
    request.start = *free_start;
    // A start moved out of an obstacle has no heading to honour.
    if (*free_start == start) request.start_heading_rad = start_heading_rad;
    request.goal = *free_goal;
    request.speed_mps = cruise_speed_mps_;
    planner_.plan(request, result_);
    out.status = toGuidance(result_.status);
    if (!result_.ok()) return out;
    if (*free_start != start) out.points.push_back(start);
    const auto& points = result_.path.points();
    out.points.insert(out.points.end(), points.begin(), points.end());
    out.length_m = result_.path.length() + (*free_start != start ? geom::distance(start, *free_start) : 0.0);
    return out;
  }

 private:
  static planner::PlannerOptions options(const scenario::Scenario& scenario) {
    planner::PlannerOptions o;
    if (scenario.simulation.mode == scenario::TimeMode::kLockStep) {
      // A wall-clock budget would make the plan depend on the machine's load; in
      // lock-step the search runs to completion so the same seed gives the same run.
      o.now_ms = [] { return 0.0; };
    }
    return o;
  }

  double cruise_speed_mps_;
  double max_shift_m_;
  planner::Planner planner_;
  planner::PlanResult result_;
};

}  // namespace

std::unique_ptr<guidance::PathSource> makePathSource(const scenario::Scenario& scenario,
                                                     const dds::ObstacleMapData& map) {
  return std::make_unique<PlannerPathSource>(scenario, map);
}

}  // namespace usv
