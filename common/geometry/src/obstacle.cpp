#include "usv/geometry/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace usv::geom {

Obstacle::Obstacle(std::string name, Shape core, double inflation_m)
    : name_(std::move(name)), core_(std::move(core)), inflation_m_(inflation_m) {
  if (!(inflation_m_ >= 0.0) || !std::isfinite(inflation_m_)) {
    throw std::invalid_argument("obstacle '" + name_ + "': inflation must be finite and >= 0");
  }
  if (const Circle* c = circle()) {
    if (!(c->radius_m > 0.0) || !std::isfinite(c->radius_m) || !isFinite(c->centre)) {
      throw std::invalid_argument("obstacle '" + name_ + "': circle needs a finite centre and radius > 0");
    }
    bounding_box_ = {c->centre - Vec2{c->radius_m, c->radius_m}, c->centre + Vec2{c->radius_m, c->radius_m}};
  } else {
    if (polygon()->size() < 3)
      throw std::invalid_argument("obstacle '" + name_ + "': polygon needs 3 or more vertices");
    bounding_box_ = polygon()->boundingBox();
  }
  bounding_box_ = bounding_box_.inflated(inflation_m_);
  // A point this far outside the box is farther than rounding could bring back: contains()
  // answers as the distance would (a slot, a grid cell) without measuring it.
  constexpr double kRoundingRoom_m = 1e-6;
  certainly_outside_beyond_ = bounding_box_.inflated(kRoundingRoom_m);
}

Vec2 Obstacle::centre() const {
  if (const Circle* c = circle()) return c->centre;
  return polygon()->centroid();
}

bool Obstacle::contains(Vec2 p) const {
  if (!certainly_outside_beyond_.contains(p)) return false;
  return distanceTo(p) <= 0.0;
}

namespace {
// How far apart two boxes are along each axis (0 where they overlap): the distance between
// them is at least the norm of this, and so is the distance between anything inside them.
double boxGap(const Aabb& a, const Aabb& b) {
  const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
  const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

bool Obstacle::certainlyFartherThan(Vec2 p, double distance_m) const {
  return boxGap(certainly_outside_beyond_, Aabb{p, p}) > distance_m;
}

bool Obstacle::certainlyFartherThan(const Segment& s, double distance_m) const {
  const Aabb segment_box{{std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)},
                         {std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)}};
  return boxGap(certainly_outside_beyond_, segment_box) > distance_m;
}

double Obstacle::coreDistance(Vec2 p) const {
  if (const Circle* c = circle()) return std::max(0.0, distance(c->centre, p) - c->radius_m);
  return distance(*polygon(), p);
}

double Obstacle::coreDistance(const Segment& s) const {
  if (const Circle* c = circle()) return std::max(0.0, distance(s, c->centre) - c->radius_m);
  return distance(*polygon(), s);
}

double Obstacle::distanceTo(Vec2 p) const { return std::max(0.0, coreDistance(p) - inflation_m_); }

double Obstacle::distanceTo(const Segment& s) const { return std::max(0.0, coreDistance(s) - inflation_m_); }

Obstacle expandForPlanning(const Obstacle& true_obstacle, double expansion_coefficient, double safety_margin_m) {
  if (!(expansion_coefficient >= 0.0) || !std::isfinite(expansion_coefficient)) {
    throw std::invalid_argument("expansion coefficient E must be finite and >= 0");
  }
  if (!(safety_margin_m >= 0.0) || !std::isfinite(safety_margin_m)) {
    throw std::invalid_argument("safety margin must be finite and >= 0");
  }
  const double factor = 1.0 + expansion_coefficient;
  const double inflation = true_obstacle.inflation_m() * factor + safety_margin_m;
  if (const Circle* c = true_obstacle.circle()) {
    return Obstacle(true_obstacle.name(), Circle{c->centre, c->radius_m * factor}, inflation);
  }
  const Polygon& poly = *true_obstacle.polygon();
  return Obstacle(true_obstacle.name(), poly.scaledAbout(poly.centroid(), factor), inflation);
}

std::vector<Obstacle> expandForPlanning(const std::vector<Obstacle>& true_obstacles, double expansion_coefficient,
                                        double safety_margin_m) {
  std::vector<Obstacle> expanded;
  expanded.reserve(true_obstacles.size());
  for (const Obstacle& o : true_obstacles) {
    expanded.push_back(expandForPlanning(o, expansion_coefficient, safety_margin_m));
  }
  return expanded;
}

double distanceToNearest(const std::vector<Obstacle>& obstacles, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) best = std::min(best, o.distanceTo(p));
  return best;
}

}  // namespace usv::geom
