#pragma once
// The steering of one USV, shared by every process that steers one: the agent (a simulated
// vessel) and the real-boat bridge (usv_gpsd_bridge). Plans with the project's planner on
// the map received over DDS and follows the assigned virtual structure point with the
// formation follower (or the apf baseline's field), keeping clear of the others.

#include <cstdint>
#include <memory>

#include "usv/collision/collision_world.hpp"
#include "usv/dds/obstacle_convert.hpp"
#include "usv/guidance/apf_follower.hpp"
#include "usv/guidance/formation_follower.hpp"
#include "usv/guidance/path_source.hpp"
#include "usv/idl/usv.h"
#include "usv/scenario/scenario.hpp"

namespace usv {

/// The follower's parameters from the scenario (cruise speed, limits, turning radius, ...).
guidance::FollowerConfig followerConfig(const scenario::Scenario& s);

class VesselGuidance {
 public:
  VesselGuidance(const scenario::Scenario& scenario, const dds::ObstacleMapData& map);

  /// One control update: `own` is the vessel's state (from the fleet state, or measured),
  /// `time_s` a monotonic clock for the re-planning period, `fleet` the others and the
  /// target. May throw (a planning failure): callers hold the vessel still then.
  guidance::FollowerOutput steer(std::uint16_t own_id, const dynamics::VesselState& own, double time_s,
                                 const msg::Assignment& assignment, const msg::FleetState& fleet);
  /// Stop: no point assigned.
  guidance::FollowerOutput idle() { return follower_->idle(); }

  const guidance::PlannedPath& path() const { return follower_->path(); }
  std::uint32_t plansMade() const { return follower_->plansMade(); }

 private:
  /// The states on the bus carry velocities through the water (docs/topics.md); the
  /// follower works over ground: the scenario's current at the hull is added.
  geom::Vec2 overGround(const dynamics::VesselState& s) const;

  dynamics::CurrentField current_;
  std::unique_ptr<collision::CollisionWorld> planning_world_;
  std::unique_ptr<guidance::PathSource> planner_;
  std::unique_ptr<guidance::FormationFollower> follower_;
  std::unique_ptr<guidance::ApfFollower> apf_;  // the apf baseline steers by the field alone
};

}  // namespace usv
