#pragma once
// How the target steers (Sec. 5.3 of the paper): along its route without reacting, or
// escaping: heading for the nearest map boundary and turning away from any USV within its
// detection range. Either way it steers round the expanded obstacles it sees ahead.

#include <cstddef>
#include <optional>
#include <vector>

#include "usv/collision/collision_world.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::sim {

class TargetController {
 public:
  TargetController(const scenario::TargetSpec& spec, const scenario::MapConfig& map);

  /// The heading-hold command for this tick; `evading` is set when a USV is in range.
  dynamics::VesselCommand decide(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                                 bool* evading);
  std::size_t currentWaypoint() const { return waypoint_; }

 private:
  double desiredHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                        bool* evading);
  double avoidObstacles(geom::Vec2 position, double heading_rad) const;

  scenario::TargetSpec spec_;
  geom::Aabb bounds_;
  collision::CollisionWorld planning_world_;
  std::size_t waypoint_ = 0;
  std::optional<double> last_evasion_heading_;
  double look_ahead_m_;
};

}  // namespace usv::sim
