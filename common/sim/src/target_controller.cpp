#include "usv/sim/target_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace usv::sim {
namespace {
constexpr double kLookAheadTime_s = 6.0;                 // how far ahead the target checks for obstacles
constexpr double kAvoidanceStep_rad = geom::kPi / 18.0;  // 10 degree heading search
constexpr double kTurnPreference = 0.05;                 // among near-equals, keep the last choice

// Open-water evader. Scores are in seconds of time ahead of the USVs.
constexpr int kOpenWaterHeadings = 72;          // 5 degree heading samples
constexpr double kOpenWaterSampleTime_s = 0.5;  // spacing of the points scored along a run
constexpr int kOpenRunBisections = 10;          // obstacle distance along a run to ~horizon / 1000
constexpr double kBoundaryPull = 0.05;          // s of score per s of run still needed to the boundary
constexpr double kOpenWaterKeepChoice_s = 0.5;  // hysteresis: score bonus for the last choice

/// Distance from p along the unit vector u to the boundary of the box (p inside).
double distanceToBoundary(geom::Vec2 p, geom::Vec2 u, const geom::Aabb& box) {
  double t = std::numeric_limits<double>::infinity();
  if (u.x > 1e-12) t = std::min(t, (box.max.x - p.x) / u.x);
  if (u.x < -1e-12) t = std::min(t, (box.min.x - p.x) / u.x);
  if (u.y > 1e-12) t = std::min(t, (box.max.y - p.y) / u.y);
  if (u.y < -1e-12) t = std::min(t, (box.min.y - p.y) / u.y);
  return std::max(0.0, t);
}
}  // namespace

TargetController::TargetController(const scenario::TargetSpec& spec, const scenario::MapConfig& map,
                                   double pursuer_speed_mps)
    : spec_(spec),
      bounds_(map.bounds),
      planning_world_(map.planning_obstacles),
      true_world_(map.true_obstacles),
      pursuer_speed_mps_(pursuer_speed_mps),
      look_ahead_m_(spec.speed_mps * kLookAheadTime_s) {}

double TargetController::openRun(geom::Vec2 p, geom::Vec2 u, double max_m) const {
  // The hull's half length must stay clear of the true shapes along the run.
  const double clearance = 0.5 * spec_.limits.length_m;
  auto clear = [&](double length) { return true_world_.distance(geom::Segment{p, p + u * length}) > clearance; };
  if (true_world_.size() == 0 || clear(max_m)) return max_m;
  double lo = 0.0, hi = max_m;  // clear up to lo, blocked by hi
  for (int i = 0; i < kOpenRunBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (clear(mid) ? lo : hi) = mid;
  }
  return lo;
}

double TargetController::openWaterHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                                          bool* evading) {
  const geom::Vec2 p = target.position_m;
  std::vector<geom::Vec2> threats;
  for (const geom::Vec2& usv : usvs) {
    if (geom::distance(p, usv) < spec_.detection_range_m) threats.push_back(usv);
  }
  *evading = !threats.empty();
  const double speed = spec_.speed_mps;
  const double horizon_s = spec_.open_water_horizon_s;
  const double horizon_m = speed * horizon_s;
  const double sample_m = speed * kOpenWaterSampleTime_s;
  const geom::Vec2 previous = geom::unitVector(last_evasion_heading_.value_or(target.heading_rad));

  double best_heading = target.heading_rad;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < kOpenWaterHeadings; ++k) {
    const double h = geom::wrapAngle(target.heading_rad + k * 2.0 * geom::kPi / kOpenWaterHeadings);
    const geom::Vec2 u = geom::unitVector(h);
    // The turn comes first, at the target's own yaw-rate limit.
    const double turn_s = std::abs(geom::angleDifference(h, target.heading_rad)) / spec_.limits.max_yaw_rate_radps;
    const double to_boundary_m = distanceToBoundary(p, u, bounds_);
    const double run_m = std::min(to_boundary_m, horizon_m);
    const double open_m = openRun(p, u, run_m);
    // Least time lead over the detected USVs along the open run: a USV that can be at a point
    // of the run before the target is there could cut it off.
    double lead_s = horizon_s;
    for (double s = 0.0;; s = std::min(s + sample_m, open_m)) {
      const geom::Vec2 q = p + u * s;
      const double target_s = turn_s + s / speed;
      for (const geom::Vec2& usv : threats)
        lead_s = std::min(lead_s, geom::distance(q, usv) / pursuer_speed_mps_ - target_s);
      if (s >= open_m) break;
    }
    double score = lead_s;
    // Water lost to an obstacle ahead is time the target cannot run.
    score -= (run_m - open_m) / speed;
    // A clear run to the boundary with a lead all the way is an escape: better than any run that is not.
    if (open_m >= to_boundary_m - 1e-6 && lead_s > 0.0) score += horizon_s;
    // Among equals, the nearer boundary, and the heading chosen last.
    score -= kBoundaryPull * to_boundary_m / speed;
    score += kOpenWaterKeepChoice_s * geom::dot(u, previous);
    if (score > best_score + 1e-12) {
      best_score = score;
      best_heading = h;
    }
  }
  last_evasion_heading_ = best_heading;
  return best_heading;
}

double TargetController::desiredHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                                        bool* evading) {
  const geom::Vec2 p = target.position_m;
  *evading = false;
  if (spec_.behaviour == scenario::TargetBehaviour::kOpenWater) return openWaterHeading(target, usvs, evading);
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
    threats.emplace_back((usv - p) / d, spec_.flee_weight * (1.0 - d / spec_.detection_range_m));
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
