#include "usv/planner/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "usv/collision/collision_world.hpp"
#include "usv/planner/grid.hpp"

namespace usv::planner {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

geom::Aabb segmentBox(const geom::Segment& s) {
  return {{std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)}, {std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)}};
}

// Lower bound on the distance between two boxes.
double boxGap(const geom::Aabb& a, const geom::Aabb& b) {
  const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
  const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
  return std::hypot(dx, dy);
}
}  // namespace

ExactClearance::ExactClearance(std::vector<geom::Obstacle> obstacles) : obstacles_(std::move(obstacles)) {
  boxes_.reserve(obstacles_.size());
  for (const geom::Obstacle& o : obstacles_) boxes_.push_back(o.boundingBox());
}

double ExactClearance::distance(geom::Vec2 p) const {
  double best = kInf;
  const geom::Aabb box{p, p};
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (boxGap(boxes_[i], box) >= best) continue;
    best = std::min(best, obstacles_[i].distanceTo(p));
    if (best <= 0.0) return 0.0;
  }
  return best;
}

double ExactClearance::distance(const geom::Segment& s) const {
  double best = kInf;
  const geom::Aabb box = segmentBox(s);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (boxGap(boxes_[i], box) >= best) continue;
    best = std::min(best, obstacles_[i].distanceTo(s));
    if (best <= 0.0) return 0.0;
  }
  return best;
}

bool ExactClearance::segmentClear(const geom::Segment& s, double clearance_m) const {
  const geom::Aabb box = segmentBox(s);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (boxGap(boxes_[i], box) > clearance_m) continue;
    const double d = obstacles_[i].distanceTo(s);
    if (d < clearance_m || d <= 0.0) return false;
  }
  return true;
}

bool ExactClearance::boxFree(const geom::Aabb& box) const {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!boxes_[i].overlaps(box)) continue;
    if (boxTouches(obstacles_[i], box)) return false;
  }
  return true;
}

FclClearance::FclClearance(const std::vector<geom::Obstacle>& obstacles)
    : world_(std::make_unique<collision::CollisionWorld>(obstacles)), exact_(obstacles) {}
FclClearance::~FclClearance() = default;
double FclClearance::distance(geom::Vec2 p) const { return world_->distance(p); }
double FclClearance::distance(const geom::Segment& s) const { return world_->distance(s); }
bool FclClearance::segmentClear(const geom::Segment& s, double clearance_m) const {
  const double d = world_->distance(s);
  return d >= clearance_m && d > 0.0;
}
bool FclClearance::boxFree(const geom::Aabb& box) const { return exact_.boxFree(box); }

geom::Vec2 Arc::pointAt(double fraction) const {
  const double a = start_angle_rad + sweep_rad * fraction;
  return centre + geom::Vec2{std::cos(a), std::sin(a)} * radius_m;
}

double arcDistance(const ClearanceOracle& oracle, const Arc& arc, double max_chord_angle_rad) {
  const double sweep = std::abs(arc.sweep_rad);
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / max_chord_angle_rad)));
  const double sagitta = arc.radius_m * (1.0 - std::cos(0.5 * sweep / n));
  double best = kInf;
  geom::Vec2 prev = arc.pointAt(0.0);
  for (int i = 1; i <= n; ++i) {
    const geom::Vec2 next = arc.pointAt(static_cast<double>(i) / n);
    best = std::min(best, oracle.distance(geom::Segment{prev, next}) - sagitta);
    prev = next;
  }
  return std::max(0.0, best);
}

bool arcClear(const ClearanceOracle& oracle, const Arc& arc, double clearance_m, double max_chord_angle_rad) {
  const double sweep = std::abs(arc.sweep_rad);
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / max_chord_angle_rad)));
  const double sagitta = arc.radius_m * (1.0 - std::cos(0.5 * sweep / n));
  geom::Vec2 prev = arc.pointAt(0.0);
  for (int i = 1; i <= n; ++i) {
    const geom::Vec2 next = arc.pointAt(static_cast<double>(i) / n);
    if (!oracle.segmentClear(geom::Segment{prev, next}, clearance_m + sagitta)) return false;
    prev = next;
  }
  return true;
}

}  // namespace usv::planner
