#pragma once
// The artificial-potential-field baseline (Sec. 5.3's APF hunt): the vessel is pulled to
// its ring point and pushed away from obstacles and other hulls, with no path planning;
// it inherits the method's known weakness, local minima behind obstacles.

#include "usv/collision/collision_world.hpp"
#include "usv/guidance/apf_params.hpp"
#include "usv/guidance/formation_follower.hpp"

namespace usv::guidance {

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
