#pragma once
// Static obstacles: a core shape (polygon or circle) optionally inflated by a radius,
// i.e. the Minkowski sum of the core with a disc. True obstacles have no inflation;
// the planning shapes are the Eq. 4 expansion of the core plus a safety margin.

#include <string>
#include <variant>
#include <vector>

#include "usv/geometry/polygon.hpp"

namespace usv::geom {

struct Circle {
  Vec2 centre;
  double radius_m = 0.0;
};

class Obstacle {
 public:
  using Shape = std::variant<Polygon, Circle>;

  /// Throws std::invalid_argument for a non-positive circle radius or negative inflation.
  Obstacle(std::string name, Shape core, double inflation_m = 0.0);

  const std::string& name() const { return name_; }
  const Shape& core() const { return core_; }
  bool isCircle() const { return std::holds_alternative<Circle>(core_); }
  const Polygon* polygon() const { return std::get_if<Polygon>(&core_); }
  const Circle* circle() const { return std::get_if<Circle>(&core_); }
  double inflation_m() const { return inflation_m_; }

  /// Area centroid of a polygon core, centre of a circle.
  Vec2 centre() const;
  /// Bounding box of the inflated shape.
  const Aabb& boundingBox() const { return bounding_box_; }
  /// Distance from p to the inflated shape; 0 inside.
  double distanceTo(Vec2 p) const;
  /// Distance from the segment to the inflated shape; 0 when they touch.
  double distanceTo(const Segment& s) const;
  /// distanceTo(p) <= 0, without measuring the distance of a point outside the bounding box.
  bool contains(Vec2 p) const;
  /// True only when the bounding box alone shows distanceTo(p) > distance_m (false says
  /// nothing): lets a caller skip measuring far obstacles with the same result.
  bool certainlyFartherThan(Vec2 p, double distance_m) const;
  bool certainlyFartherThan(const Segment& s, double distance_m) const;

 private:
  double coreDistance(Vec2 p) const;
  double coreDistance(const Segment& s) const;

  std::string name_;
  Shape core_;
  double inflation_m_ = 0.0;
  Aabb bounding_box_;
  Aabb certainly_outside_beyond_;  // bounding_box_ with room for rounding
};

/// Eq. 4 of the paper: the core scaled about its own centre by (1 + E), then inflated by
/// `safety_margin_m` (vessel half-beam plus safety range). The expansion of an already
/// inflated obstacle scales its inflation too.
Obstacle expandForPlanning(const Obstacle& true_obstacle, double expansion_coefficient, double safety_margin_m);

std::vector<Obstacle> expandForPlanning(const std::vector<Obstacle>& true_obstacles, double expansion_coefficient,
                                        double safety_margin_m);

/// Smallest distance from p to any of the obstacles (infinity when there are none).
double distanceToNearest(const std::vector<Obstacle>& obstacles, Vec2 p);

}  // namespace usv::geom
