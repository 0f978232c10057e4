#include "usv/sim/target_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace usv::sim {
namespace {
constexpr double kLookAheadTime_s = 6.0;            // how far ahead the target checks for obstacles
constexpr double kAvoidanceStep_rad = geom::kPi / 18.0;  // 10 degree heading search
constexpr double kFleeWeight = 3.0;       // evasion against the pull of the boundary
constexpr double kTurnPreference = 0.05;  // among near-equals, keep the last choice
}  // namespace

TargetController::TargetController(const scenario::TargetSpec& spec, const scenario::MapConfig& map)
    : spec_(spec),
      bounds_(map.bounds),
      planning_world_(map.planning_obstacles),
      look_ahead_m_(spec.speed_mps * kLookAheadTime_s) {}

double TargetController::desiredHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                                        bool* evading) {
  const geom::Vec2 p = target.position_m;
  *evading = false;
  if (spec_.behaviour == scenario::TargetBehaviour::kRoute) {
    while (waypoint_ < spec_.route_m.size() && geom::distance(p, spec_.route_m[waypoint_]) <= spec_.waypoint_radius_m) {
      ++waypoint_;
      if (waypoint_ == spec_.route_m.size() && spec_.loop_route) waypoint_ = 0;
    }
    if (waypoint_ >= spec_.route_m.size()) return target.heading_rad;  // route done: hold course
    return geom::headingOf(spec_.route_m[waypoint_] - p);
  }

  // Escape: towards the nearest point of the boundary ...
  const double to_west = p.x - bounds_.min.x, to_east = bounds_.max.x - p.x;
  const double to_south = p.y - bounds_.min.y, to_north = bounds_.max.y - p.y;
  const double nearest = std::min({to_west, to_east, to_south, to_north});
  geom::Vec2 boundary_direction = nearest == to_east    ? geom::Vec2{1, 0}
                                  : nearest == to_west  ? geom::Vec2{-1, 0}
                                  : nearest == to_north ? geom::Vec2{0, 1}
                                                        : geom::Vec2{0, -1};
  // ... and away from every USV it detects, the nearer the stronger: of 72 headings, the
  // one that best trades progress to the boundary against closing on a detected USV.
  std::vector<std::pair<geom::Vec2, double>> threats;  // bearing to the USV, weight
  for (const geom::Vec2& usv : usvs) {
    const double d = geom::distance(p, usv);
    if (d >= spec_.detection_range_m || d < 1e-9) continue;
    *evading = true;
    threats.emplace_back((usv - p) / d, kFleeWeight * (1.0 - d / spec_.detection_range_m));
  }
  if (threats.empty()) {
    last_evasion_heading_.reset();
    return geom::headingOf(boundary_direction);
  }
  // Keeping to the previous choice stops a symmetric threat from flipping it every tick.
  const geom::Vec2 preferred = geom::unitVector(last_evasion_heading_.value_or(target.heading_rad));
  double best_heading = target.heading_rad;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 72; ++k) {
    const double h = geom::wrapAngle(target.heading_rad + k * geom::kPi / 36.0);
    const geom::Vec2 u = geom::unitVector(h);
    double score = geom::dot(u, boundary_direction) + kTurnPreference * geom::dot(u, preferred);
    for (const auto& [bearing, weight] : threats) score -= weight * std::max(0.0, geom::dot(u, bearing));
    if (score > best_score + 1e-12) {
      best_score = score;
      best_heading = h;
    }
  }
  last_evasion_heading_ = best_heading;
  return best_heading;
}

double TargetController::avoidObstacles(geom::Vec2 position, double heading_rad) const {
  auto clear = [&](double h) {
    return planning_world_.distance(geom::Segment{position, position + geom::unitVector(h) * look_ahead_m_}) > 0.0;
  };
  if (planning_world_.size() == 0 || clear(heading_rad)) return heading_rad;
  for (int k = 1; k <= 17; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const double h = geom::wrapAngle(heading_rad + sign * k * kAvoidanceStep_rad);
      if (clear(h)) return h;
    }
  }
  return heading_rad;
}

dynamics::VesselCommand TargetController::decide(const dynamics::VesselState& target,
                                                 const std::vector<geom::Vec2>& usvs, bool* evading) {
  dynamics::VesselCommand command;
  command.mode = dynamics::VesselCommand::Mode::kHeading;
  command.surge_mps = spec_.speed_mps;
  command.heading_rad = avoidObstacles(target.position_m, desiredHeading(target, usvs, evading));
  return command;
}

}  // namespace usv::sim
