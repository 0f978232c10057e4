#include "vessel_guidance.hpp"

#include <algorithm>
#include <cmath>

#include "planner_path_source.hpp"
#include "usv/node/convert.hpp"

namespace usv {

guidance::FollowerConfig followerConfig(const scenario::Scenario& s) {
  guidance::FollowerConfig c;
  c.cruise_speed_mps = s.cruise_speed_mps;
  c.limits = s.vessel_limits;
  c.turning_radius_m = s.planner.turning_radius_m;
  c.look_ahead_m = std::max(2.0 * s.planner.resolution_m, 1.2 * s.planner.turning_radius_m);
  c.station_radius_m = 3.0 * s.planner.turning_radius_m;
  c.heading_gain_per_s = s.vessel_limits.heading_gain_per_s;
  c.min_separation_m = s.hunt.min_vessel_separation_m;
  c.hull_radius_m = 0.5 * std::hypot(s.vessel_limits.length_m, s.vessel_limits.beam_m);
  c.control_step_s = s.simulation.step_s;
  c.current = s.environment.current;
  return c;
}

VesselGuidance::VesselGuidance(const scenario::Scenario& scenario, const dds::ObstacleMapData& map)
    : current_(scenario.environment.current),
      planning_world_(std::make_unique<collision::CollisionWorld>(map.planning_obstacles)),
      planner_(makePathSource(scenario, map)),
      follower_(std::make_unique<guidance::FormationFollower>(followerConfig(scenario), *planner_, *planning_world_)) {
  if (scenario.hunt.strategy == hunt::Strategy::kApf) {
    apf_ = std::make_unique<guidance::ApfFollower>(scenario.apf, followerConfig(scenario), *planning_world_);
  }
}

geom::Vec2 VesselGuidance::overGround(const dynamics::VesselState& s) const {
  return current_.none() ? s.velocity_mps() : s.velocity_mps() + current_.at(s.position_m);
}

guidance::FollowerOutput VesselGuidance::steer(std::uint16_t own_id, const dynamics::VesselState& own, double time_s,
                                               const msg::Assignment& assignment, const msg::FleetState& fleet) {
  guidance::FollowerInput input;
  input.sim_time_s = time_s;
  input.own = own;
  input.point_m = {assignment.point().x_m(), assignment.point().y_m()};
  input.point_velocity_mps = {assignment.point_vx_mps(), assignment.point_vy_mps()};
  for (const msg::VesselState& state : fleet.vessels()) {
    if (state.vessel_id() == own_id) continue;
    const dynamics::VesselState s = node::vesselStateFromMessage(state);
    // A lost or collided USV is stopped and steers no more: this one avoids it alone.
    const bool steers = state.status() == msg::VESSEL_ACTIVE || state.status() == msg::VESSEL_WAITING;
    input.neighbours.push_back({s.position_m, overGround(s), true, steers});
  }
  const dynamics::VesselState target = node::targetStateFromMessage(fleet.target());
  input.neighbours.push_back({target.position_m, overGround(target)});
  // Every formation of the approaching method is centred on the target.
  input.formation_centre = guidance::Neighbour{target.position_m, overGround(target)};
  return apf_ ? apf_->update(input) : follower_->update(input);
}

}  // namespace usv
