#pragma once
// Steers one vessel to the moving virtual structure point it is assigned: far from the
// point it follows a planned path (line-of-sight guidance on the path's points), near the
// point it matches the point's velocity and closes the remaining gap; all the while it
// keeps its distance from the other USVs and the target.

#include <cstdint>
#include <optional>
#include <vector>

#include "usv/collision/collision_world.hpp"
#include "usv/dynamics/current_field.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/guidance/path_source.hpp"

namespace usv::guidance {

struct FollowerConfig {
  double cruise_speed_mps = 15.0;
  dynamics::VesselLimits limits;
  double turning_radius_m = 15.0;            // the planner's arc radius, m
  double look_ahead_m = 20.0;                // line-of-sight look-ahead on the path, m
  double station_radius_m = 45.0;            // within this of the point: track it directly, m
  double position_gain_per_s = 0.25;         // station keeping: closing speed per metre of error, 1/s
  double heading_gain_per_s = 2.0;           // yaw rate per radian of heading error, 1/s
  double replan_period_s = 2.0;              // re-plan at least this often while in transit, s
  double replan_goal_shift_m = 15.0;         // re-plan when the point moved this far from the path's end, m
  double max_lead_s = 30.0;                  // transit aims where the point will be, at most this far ahead, s
  double off_path_limit_m = 12.0;            // re-plan when this far off the path, m
  double min_separation_m = 12.0;            // from other hulls (USVs and target), m
  double orbit_radial_gain_per_s = 0.4;      // near the formation: radial speed per metre off the ring, 1/s
  double orbit_tangential_gain_per_s = 0.4;  // tangential speed per metre of arc to the slot, 1/s
  double obstacle_look_ahead_s = 3.0;        // direct tracking must keep this much of its course clear, s
  double obstacle_clearance_m = 0.0;         // direct tracking needs a line clear of planning shapes by this
  // Reciprocal collision avoidance between USVs (ORCA, orca.hpp): the hulls' centres are
  // kept min_separation_m + 2 hull_radius_m apart over the horizon.
  bool reciprocal_avoidance = true;
  double hull_radius_m = 3.25;       // circle round the hull (half its diagonal), m
  double avoidance_horizon_s = 5.0;  // ORCA time horizon, s
  double avoidance_turn_s = 1.0;     // velocities within max_yaw_rate x this of the heading, s
  double control_step_s = 0.05;      // the agent's control step (the world's tick), s
  /// The water's current (scenario environment.current): desired velocities are over
  /// ground, and the hull steers through the water with the crab angle that holds them.
  dynamics::CurrentField current;
};

struct Neighbour {
  geom::Vec2 position_m;
  geom::Vec2 velocity_mps;
  bool usv = false;          // another USV: avoided reciprocally (ORCA); else only repelled
  bool reciprocates = true;  // the USV steers (active); false: it will not move aside
};

struct FollowerInput {
  double sim_time_s = 0.0;
  dynamics::VesselState own;
  geom::Vec2 point_m;  // assigned virtual structure point
  geom::Vec2 point_velocity_mps;
  std::vector<Neighbour> neighbours;  // the other USVs and the target
  /// Centre of the formation the point belongs to (the target), when there is one: near
  /// it the vessel moves round the centre to its slot instead of cutting across.
  std::optional<Neighbour> formation_centre;
};

enum class FollowerMode { kIdle, kTransit, kStation };
const char* toString(FollowerMode mode);

struct FollowerOutput {
  dynamics::VesselCommand command;  // yaw-rate mode, within the limits
  FollowerMode mode = FollowerMode::kIdle;
  bool replanned = false;  // a new path was planned on this update
};

/// `preferred` changed as little as possible so that the vessel keeps its separation from
/// every other USV near enough to matter (ORCA half-planes, each USV taking half of the
/// avoidance, all of it against one that does not steer), within its own velocity set: at
/// most max_surge, no reverse, headings within max_yaw_rate x avoidance_turn_s of its
/// own, and no faster approach to an expanded (planning) obstacle than the preferred
/// velocity's or than stops short of it within obstacle_look_ahead_s. Returns `preferred`
/// unchanged when no USV is near.
geom::Vec2 avoidVessels(const FollowerConfig& config, const FollowerInput& input, geom::Vec2 preferred,
                        const collision::CollisionWorld& planning_obstacles);

/// Heading and speed to command for `chosen` (the avoidance's velocity): its own heading,
/// or while it is (nearly) a standstill the preferred velocity's, so that a vessel stopped
/// by the avoidance still turns towards where it wants to go.
struct HeadingSpeed {
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};
HeadingSpeed headingAndSpeed(const FollowerConfig& config, const dynamics::VesselState& own, geom::Vec2 preferred,
                             geom::Vec2 chosen);

class FormationFollower {
 public:
  /// `planning_obstacles` are the expanded shapes; `planner` must outlive the follower.
  FormationFollower(FollowerConfig config, PathSource& planner, const collision::CollisionWorld& planning_obstacles);

  FollowerOutput update(const FollowerInput& input);
  /// Stop: no point assigned (e.g. the run is over).
  FollowerOutput idle();

  const PlannedPath& path() const { return path_; }
  std::uint32_t plansMade() const { return plans_made_; }

 private:
  bool needsReplan(const FollowerInput& input, double off_path_m) const;
  geom::Vec2 leadPoint(const FollowerInput& input) const;
  void replan(const FollowerInput& input);
  /// Index of the path point nearest the vessel, searched forward from the last one.
  std::size_t progressAlongPath(geom::Vec2 position, double* off_path_m);
  geom::Vec2 separationVelocity(const FollowerInput& input) const;
  /// Velocity that brings the vessel round the formation centre onto its slot.
  geom::Vec2 orbitVelocity(const FollowerInput& input) const;
  /// v scaled down (keeping `base`) so that |base + v| <= max_surge.
  geom::Vec2 withinSpeedLimit(geom::Vec2 base, geom::Vec2 v) const;
  bool courseClear(geom::Vec2 from, geom::Vec2 velocity) const;
  dynamics::VesselCommand steer(const dynamics::VesselState& own, double heading_rad, double speed_mps) const;

  FollowerConfig config_;
  PathSource& planner_;
  const collision::CollisionWorld& planning_obstacles_;
  PlannedPath path_;
  std::size_t path_index_ = 0;
  std::optional<double> last_plan_time_s_;
  geom::Vec2 planned_goal_;
  std::uint32_t plans_made_ = 0;
};

}  // namespace usv::guidance
