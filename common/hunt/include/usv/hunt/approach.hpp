#pragma once
// The paper's baseline "approaching method" (ref. [35]): virtual points evenly spaced on a
// circle about the target, the first straight ahead of it, each moving with the target.

#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::hunt {

struct TargetSnapshot {
  geom::Vec2 position_m;
  double heading_rad = 0.0;
  geom::Vec2 velocity_mps;
};

struct VirtualPoint {
  geom::Vec2 position_m;
  geom::Vec2 velocity_mps;
};

/// n points on the circle of radius_m about the target; point 0 straight ahead.
std::vector<VirtualPoint> circlePoints(const TargetSnapshot& target, int n, double radius_m);

}  // namespace usv::hunt
