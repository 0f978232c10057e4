#pragma once
// How the target steers (Sec. 5.3 of the paper): along its route without reacting, or
// escaping: heading for the nearest map boundary and turning away from any USV within its
// detection range. Either way it steers round the expanded obstacles it sees ahead.
// The third behaviour, open water (issue 13), is a stronger evader: it scores sampled
// headings by how long a straight run along each keeps it ahead of every detected USV
// (time-to-reach margin), how much open water lies ahead, and whether the run reaches the
// boundary (docs/paper-mapping.md, "The open-water evader").

#include <cstddef>
#include <optional>
#include <vector>

#include "usv/collision/collision_world.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::sim {

class TargetController {
 public:
  /// `pursuer_speed_mps`: the USVs' top speed, which the open-water evader assumes when it
  /// times how soon a USV could reach a point.
  TargetController(const scenario::TargetSpec& spec, const scenario::MapConfig& map, double pursuer_speed_mps);

  /// The heading-hold command for this tick; `evading` is set when a USV is in range.
  dynamics::VesselCommand decide(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs,
                                 bool* evading);
  std::size_t currentWaypoint() const { return waypoint_; }

 private:
  double desiredHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs, bool* evading);
  double avoidObstacles(geom::Vec2 position, double heading_rad) const;
  double openWaterHeading(const dynamics::VesselState& target, const std::vector<geom::Vec2>& usvs, bool* evading);
  /// How far the target can run from p along u, up to max_m, before its hull meets a true obstacle.
  double openRun(geom::Vec2 p, geom::Vec2 u, double max_m) const;

  scenario::TargetSpec spec_;
  geom::Aabb bounds_;
  collision::CollisionWorld planning_world_;
  collision::CollisionWorld true_world_;
  double pursuer_speed_mps_;
  std::size_t waypoint_ = 0;
  std::optional<double> last_evasion_heading_;
  double look_ahead_m_;
};

}  // namespace usv::sim
