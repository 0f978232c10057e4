#include "usv/guidance/apf_follower.hpp"

#include "usv/guidance/current_compensation.hpp"

#include <algorithm>
#include <cmath>

namespace usv::guidance {

ApfFollower::ApfFollower(ApfParams params, FollowerConfig config, const collision::CollisionWorld& planning_obstacles)
    : params_(params), config_(config), planning_obstacles_(planning_obstacles) {}

geom::Vec2 ApfFollower::fieldVelocity(const FollowerInput& input) const {
  const geom::Vec2 p = input.own.position_m;
  geom::Vec2 attraction = (input.point_m - p) * params_.attraction_gain_per_s;
  const double max_attraction = config_.limits.max_surge_mps;
  if (geom::norm(attraction) > max_attraction) attraction = geom::normalized(attraction) * max_attraction;
  geom::Vec2 v = input.point_velocity_mps + attraction;

  if (planning_obstacles_.size() > 0) {
    const double d = planning_obstacles_.distance(p);
    if (d < params_.obstacle_influence_m) {
      // Gradient of the distance field by central differences: points away from the obstacle.
      const double h = 0.5;
      const geom::Vec2 gradient{
          planning_obstacles_.distance(p + geom::Vec2{h, 0}) - planning_obstacles_.distance(p - geom::Vec2{h, 0}),
          planning_obstacles_.distance(p + geom::Vec2{0, h}) - planning_obstacles_.distance(p - geom::Vec2{0, h})};
      const double closeness = 1.0 - d / params_.obstacle_influence_m;
      v += geom::normalized(gradient) * (params_.obstacle_gain_mps * closeness * closeness);
    }
  }
  const double reach = 2.0 * config_.min_separation_m;
  for (const Neighbour& n : input.neighbours) {
    const geom::Vec2 away = p - n.position_m;
    const double d = geom::norm(away);
    if (d >= reach || d < 1e-9) continue;
    v += away / d * (params_.vessel_gain_mps * (1.0 - d / reach));
  }
  return v;
}

FollowerOutput ApfFollower::update(const FollowerInput& input) const {
  FollowerOutput out;
  out.mode = FollowerMode::kStation;
  const geom::Vec2 field = fieldVelocity(input);
  // The field's repulsion keeps no floor between USVs: the same reciprocal avoidance as
  // the formation follower does. Both are velocities over ground; the hull sails them
  // through the current.
  const geom::Vec2 v = avoidVessels(config_, input, field, planning_obstacles_);
  const geom::Vec2 current = config_.current.at(input.own.position_m);
  const double max_surge = config_.limits.max_surge_mps;
  const HeadingSpeed hs =
      headingAndSpeed(config_, input.own, throughWater(field, current, max_surge), throughWater(v, current, max_surge));
  const double speed = hs.speed_mps;
  const double heading = hs.heading_rad;
  out.command.mode = dynamics::VesselCommand::Mode::kYawRate;
  const double error = geom::angleDifference(heading, input.own.heading_rad);
  out.command.yaw_rate_radps = std::clamp(config_.heading_gain_per_s * error, -config_.limits.max_yaw_rate_radps,
                                          config_.limits.max_yaw_rate_radps);
  out.command.surge_mps = std::clamp(speed * std::clamp(std::cos(error), 0.25, 1.0), 0.0, config_.limits.max_surge_mps);
  return out;
}

}  // namespace usv::guidance
