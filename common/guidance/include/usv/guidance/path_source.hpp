#pragma once
// What the formation follower needs from a path planner: a flyable path from the vessel's
// pose to a goal, as points spaced along its length.

#include <string>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::guidance {

enum class PathStatus { kFound, kDirect, kStartBlocked, kGoalBlocked, kUnreachable, kBudgetExhausted };
const char* toString(PathStatus status);

struct PlannedPath {
  PathStatus status = PathStatus::kUnreachable;
  std::vector<geom::Vec2> points;  // start to goal, spaced along the path
  double length_m = 0.0;
  bool usable() const { return (status == PathStatus::kFound || status == PathStatus::kDirect) && points.size() >= 2; }
};

class PathSource {
 public:
  virtual ~PathSource() = default;
  virtual PlannedPath plan(geom::Vec2 start, double start_heading_rad, geom::Vec2 goal) = 0;
};

}  // namespace usv::guidance
