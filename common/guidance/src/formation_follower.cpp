#include "usv/guidance/formation_follower.hpp"

#include "usv/guidance/current_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "usv/guidance/orca.hpp"

namespace usv::guidance {
namespace {
constexpr double kSameVelocity_mps = 0.5;
constexpr double kStandstill_mps = 0.2;  // below this speed the heading is not the velocity's
}  // namespace

geom::Vec2 avoidVessels(const FollowerConfig& config, const FollowerInput& input, geom::Vec2 preferred,
                        const collision::CollisionWorld& planning_obstacles) {
  if (!config.reciprocal_avoidance) return preferred;
  guidance::OrcaParams params;
  params.combined_radius_m = config.min_separation_m + 2.0 * config.hull_radius_m;
  params.time_horizon_s = config.avoidance_horizon_s;
  params.step_s = config.control_step_s;
  const geom::Vec2 own_position = input.own.position_m;
  const geom::Vec2 own_velocity = input.own.velocity_mps();
  VelocityChoice choice;
  choice.max_speed_mps = config.limits.max_surge_mps;
  for (const Neighbour& n : input.neighbours) {
    if (!n.usv) continue;
    // Only a USV that could come within the combined radius over the horizon matters.
    const double reach =
        params.combined_radius_m + (config.limits.max_surge_mps + geom::norm(n.velocity_mps)) * params.time_horizon_s;
    if (geom::distance(n.position_m, own_position) > reach) continue;
    const OrcaNeighbour other{n.position_m, n.velocity_mps, n.reciprocates};
    choice.soft.push_back(orcaHalfPlane(own_position, own_velocity, other, n.reciprocates ? 0.5 : 1.0, params));
  }
  if (choice.soft.empty()) return preferred;

  choice.hard = headingSector(input.own.heading_rad, config.limits.max_yaw_rate_radps * config.avoidance_turn_s);
  if (planning_obstacles.size() > 0) {
    const double d = planning_obstacles.distance(own_position);
    const double look_ahead_s = std::max(config.obstacle_look_ahead_s, 1e-3);
    if (d < config.limits.max_surge_mps * look_ahead_s + config.obstacle_clearance_m) {
      // Away from the nearest expanded obstacle: the distance field's gradient.
      const double h = 0.5;
      const geom::Vec2 away =
          geom::normalized(geom::Vec2{planning_obstacles.distance(own_position + geom::Vec2{h, 0}) -
                                          planning_obstacles.distance(own_position - geom::Vec2{h, 0}),
                                      planning_obstacles.distance(own_position + geom::Vec2{0, h}) -
                                          planning_obstacles.distance(own_position - geom::Vec2{0, h})});
      if (away != geom::Vec2{}) {
        // Approach speed allowed: what stops short of the clearance within the look-ahead,
        // or the preferred velocity's own (the avoidance never pushes closer than the plan).
        const double allowed = std::max(0.0, d - config.obstacle_clearance_m) / look_ahead_s;
        const double least_outward = std::min(-allowed, geom::dot(preferred, away));
        choice.hard.push_back(HalfPlane{away * least_outward, away});
      }
    }
  }
  return chooseVelocity(choice, preferred);
}

HeadingSpeed headingAndSpeed(const FollowerConfig& config, const dynamics::VesselState& own, geom::Vec2 preferred,
                             geom::Vec2 chosen) {
  HeadingSpeed out;
  out.speed_mps = std::min(geom::norm(chosen), config.limits.max_surge_mps);
  if (out.speed_mps > kStandstill_mps) {
    out.heading_rad = geom::headingOf(chosen);
  } else if (chosen != preferred && geom::norm(preferred) > kStandstill_mps) {
    out.heading_rad = geom::headingOf(preferred);
  } else {
    out.heading_rad = own.heading_rad;
  }
  return out;
}

const char* toString(PathStatus status) {
  switch (status) {
    case PathStatus::kFound: return "found";
    case PathStatus::kDirect: return "direct";
    case PathStatus::kStartBlocked: return "start_blocked";
    case PathStatus::kGoalBlocked: return "goal_blocked";
    case PathStatus::kUnreachable: return "unreachable";
    case PathStatus::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

const char* toString(FollowerMode mode) {
  switch (mode) {
    case FollowerMode::kIdle: return "idle";
    case FollowerMode::kTransit: return "transit";
    case FollowerMode::kStation: return "station";
  }
  return "unknown";
}

FormationFollower::FormationFollower(FollowerConfig config, PathSource& planner,
                                     const collision::CollisionWorld& planning_obstacles)
    : config_(config), planner_(planner), planning_obstacles_(planning_obstacles) {}

FollowerOutput FormationFollower::idle() {
  FollowerOutput out;
  out.mode = FollowerMode::kIdle;
  out.command.mode = dynamics::VesselCommand::Mode::kYawRate;
  return out;
}

std::size_t FormationFollower::progressAlongPath(geom::Vec2 position, double* off_path_m) {
  // Only look a bounded way ahead so a path that doubles back cannot make us skip a loop.
  const std::size_t window_end = std::min(path_.points.size(), path_index_ + 400);
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_index = path_index_;
  for (std::size_t i = path_index_; i < window_end; ++i) {
    const double d = geom::distance(path_.points[i], position);
    if (d < best) {
      best = d;
      best_index = i;
    }
  }
  path_index_ = best_index;
  *off_path_m = best;
  return best_index;
}

geom::Vec2 FormationFollower::leadPoint(const FollowerInput& input) const {
  // Aim where the point will be when we get there, not where it is now (lead pursuit).
  const double time_to_go = geom::distance(input.own.position_m, input.point_m) / config_.cruise_speed_mps;
  return input.point_m + input.point_velocity_mps * std::min(time_to_go, config_.max_lead_s);
}

bool FormationFollower::needsReplan(const FollowerInput& input, double off_path_m) const {
  if (!path_.usable() || !last_plan_time_s_) return true;
  if (geom::distance(planned_goal_, leadPoint(input)) > config_.replan_goal_shift_m) return true;
  if (off_path_m > config_.off_path_limit_m) return true;
  return input.sim_time_s - *last_plan_time_s_ >= config_.replan_period_s;
}

void FormationFollower::replan(const FollowerInput& input) {
  planned_goal_ = leadPoint(input);
  path_ = planner_.plan(input.own.position_m, input.own.heading_rad, planned_goal_);
  path_index_ = 0;
  last_plan_time_s_ = input.sim_time_s;
  ++plans_made_;
}

geom::Vec2 FormationFollower::separationVelocity(const FollowerInput& input) const {
  // Repulsion grows linearly from 2x the separation distance to the separation distance.
  geom::Vec2 push;
  const double reach = 2.0 * config_.min_separation_m;
  for (const Neighbour& n : input.neighbours) {
    const geom::Vec2 away = input.own.position_m - n.position_m;
    const double d = geom::norm(away);
    if (d >= reach || d < 1e-9) continue;
    const double strength = std::clamp((reach - d) / config_.min_separation_m, 0.0, 1.0);
    push += away / d * (strength * config_.limits.max_surge_mps);
  }
  return push;
}

geom::Vec2 FormationFollower::withinSpeedLimit(geom::Vec2 base, geom::Vec2 v) const {
  const double max = config_.limits.max_surge_mps;
  if (geom::norm(base + v) <= max) return v;
  if (geom::norm(base) >= max) return {};
  // Largest s in [0, 1] with |base + s v| = max: a quadratic in s.
  const double a = geom::squaredNorm(v);
  const double b = 2.0 * geom::dot(base, v);
  const double c = geom::squaredNorm(base) - max * max;
  const double s = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
  return v * std::clamp(s, 0.0, 1.0);
}

geom::Vec2 FormationFollower::orbitVelocity(const FollowerInput& input) const {
  const Neighbour& centre = *input.formation_centre;
  const geom::Vec2 rel = input.own.position_m - centre.position_m;
  const geom::Vec2 slot = input.point_m - centre.position_m;
  const double r = std::max(geom::norm(rel), 1e-6);
  const double ring = geom::norm(slot);
  const geom::Vec2 radial = rel / r;
  const geom::Vec2 tangential = geom::perpendicularLeft(radial);
  const double arc_to_slot = ring * geom::angleDifference(geom::headingOf(slot), geom::headingOf(rel));
  const geom::Vec2 relative = radial * (config_.orbit_radial_gain_per_s * (ring - r)) +
                              tangential * (config_.orbit_tangential_gain_per_s * arc_to_slot);
  return centre.velocity_mps + withinSpeedLimit(centre.velocity_mps, relative);
}

bool FormationFollower::courseClear(geom::Vec2 from, geom::Vec2 velocity) const {
  if (planning_obstacles_.size() == 0) return true;
  const geom::Vec2 ahead = from + velocity * config_.obstacle_look_ahead_s;
  return planning_obstacles_.distance(geom::Segment{from, ahead}) > config_.obstacle_clearance_m;
}

dynamics::VesselCommand FormationFollower::steer(const dynamics::VesselState& own, double heading_rad,
                                                 double speed_mps) const {
  dynamics::VesselCommand c;
  c.mode = dynamics::VesselCommand::Mode::kYawRate;
  const double error = geom::angleDifference(heading_rad, own.heading_rad);
  c.yaw_rate_radps = std::clamp(config_.heading_gain_per_s * error, -config_.limits.max_yaw_rate_radps,
                                config_.limits.max_yaw_rate_radps);
  // Slow down while facing the wrong way rather than run off along the wrong heading.
  const double alignment = std::clamp(std::cos(error), 0.25, 1.0);
  c.surge_mps = std::clamp(speed_mps * alignment, 0.0, config_.limits.max_surge_mps);
  return c;
}

FollowerOutput FormationFollower::update(const FollowerInput& input) {
  FollowerOutput out;
  const geom::Vec2 to_point = input.point_m - input.own.position_m;
  const double distance_to_point = geom::norm(to_point);
  const bool line_of_sight =
      planning_obstacles_.size() == 0 ||
      planning_obstacles_.distance(geom::Segment{input.own.position_m, input.point_m}) > config_.obstacle_clearance_m;

  geom::Vec2 desired_velocity;
  bool direct = false;
  // Going round the centre only makes sense for a point that moves with it (a ring slot),
  // not for a point laid still on the water (an ambush slot).
  const bool point_moves_with_centre =
      input.formation_centre &&
      geom::distance(input.point_velocity_mps, input.formation_centre->velocity_mps) < kSameVelocity_mps;
  if (point_moves_with_centre &&
      geom::distance(input.own.position_m, input.formation_centre->position_m) <=
          geom::distance(input.point_m, input.formation_centre->position_m) + config_.station_radius_m) {
    desired_velocity = orbitVelocity(input);
    direct = line_of_sight && courseClear(input.own.position_m, desired_velocity);
  } else if (distance_to_point <= config_.station_radius_m && line_of_sight) {
    const geom::Vec2 closing = withinSpeedLimit(input.point_velocity_mps, to_point * config_.position_gain_per_s);
    desired_velocity = input.point_velocity_mps + closing;
    direct = courseClear(input.own.position_m, desired_velocity);
  }
  if (direct) {
    out.mode = FollowerMode::kStation;
  } else {
    out.mode = FollowerMode::kTransit;
    double off_path_m = 0.0;
    if (path_.usable()) progressAlongPath(input.own.position_m, &off_path_m);
    if (needsReplan(input, off_path_m)) {
      replan(input);
      out.replanned = true;
      if (path_.usable()) progressAlongPath(input.own.position_m, &off_path_m);
    }
    geom::Vec2 aim = leadPoint(input);
    if (path_.usable()) {
      double walked = 0.0;
      std::size_t i = path_index_;
      while (i + 1 < path_.points.size() && walked < config_.look_ahead_m) {
        walked += geom::distance(path_.points[i], path_.points[i + 1]);
        ++i;
      }
      aim = path_.points[i];
    }
    desired_velocity = geom::normalized(aim - input.own.position_m) * config_.cruise_speed_mps;
  }
  desired_velocity += separationVelocity(input);
  // ORCA works over ground (the neighbours' velocities are); the hull sails the chosen
  // velocity through the current.
  const geom::Vec2 chosen = avoidVessels(config_, input, desired_velocity, planning_obstacles_);
  const geom::Vec2 current = config_.current.at(input.own.position_m);
  const double max_surge = config_.limits.max_surge_mps;
  const HeadingSpeed hs = headingAndSpeed(config_, input.own, throughWater(desired_velocity, current, max_surge),
                                          throughWater(chosen, current, max_surge));
  out.command = steer(input.own, hs.heading_rad, hs.speed_mps);
  return out;
}

}  // namespace usv::guidance
