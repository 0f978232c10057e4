#pragma once
// The artificial-potential-field baseline (Sec. 5.3's APF hunt): the vessel is pulled to
// its ring point and pushed away from obstacles and other hulls, with no path planning;
// it inherits the method's known weakness, local minima behind obstacles.

#include "usv/collision/collision_world.hpp"
#include "usv/guidance/formation_follower.hpp"

namespace usv::guidance {

struct ApfParams {
  double attraction_gain_per_s = 0.3;  // speed towards the point per metre of error, 1/s
  double obstacle_influence_m = 40.0;  // obstacles repel within this distance, m
  double obstacle_gain_mps = 15.0;     // repulsion speed at contact, m/s
  double vessel_gain_mps = 10.0;       // repulsion from other hulls at contact, m/s
};

class ApfFollower {
 public:
  ApfFollower(ApfParams params, FollowerConfig config, const collision::CollisionWorld& planning_obstacles);
  FollowerOutput update(const FollowerInput& input) const;

  /// The field's velocity at the input's position (before the speed limit).
  geom::Vec2 fieldVelocity(const FollowerInput& input) const;

 private:
  ApfParams params_;
  FollowerConfig config_;
  const collision::CollisionWorld& planning_obstacles_;
};

}  // namespace usv::guidance
