#pragma once
// Steering in a current (issue 13): the followers decide the velocity they want over
// ground; the hull must sail the water-relative velocity that, plus the current, gives it.
// Pointing the bow up-current of the course this way is the crab angle.

#include "usv/geometry/vec2.hpp"

namespace usv::guidance {

/// The velocity through the water, at most max_speed_mps, whose sum with `current_mps`
/// runs along `over_ground_mps`: exactly over_ground - current when that is within the speed
/// limit; otherwise the fastest ground speed along the same course that the limit allows;
/// and when no speed holds that course (a current stronger than the hull across it), full
/// speed against the current's cross-course part. Zero current returns over_ground unchanged.
geom::Vec2 throughWater(geom::Vec2 over_ground_mps, geom::Vec2 current_mps, double max_speed_mps);

}  // namespace usv::guidance
