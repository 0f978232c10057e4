#include "usv/hunt/capture.hpp"

#include <algorithm>
#include <cmath>

namespace usv::hunt {

bool Encirclement::holds() const {
  return all_within_radius && target_inside_hull;
}

double largestAngularGap(geom::Vec2 centre, const std::vector<geom::Vec2>& points) {
  if (points.size() < 2) return 2.0 * geom::kPi;
  std::vector<double> angles;
  angles.reserve(points.size());
  for (const geom::Vec2& p : points) angles.push_back(geom::headingOf(p - centre));
  std::sort(angles.begin(), angles.end());
  double largest = angles.front() + 2.0 * geom::kPi - angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i) largest = std::max(largest, angles[i] - angles[i - 1]);
  return largest;
}

bool insideConvexHull(geom::Vec2 p, const std::vector<geom::Vec2>& points) {
  // p is inside the hull exactly when no half-plane through p holds every point strictly,
  // i.e. when the points leave no angular gap of more than pi around p.
  if (points.size() < 3) return false;
  for (const geom::Vec2& q : points) {
    if (geom::distance(p, q) < 1e-9) return true;
  }
  return largestAngularGap(p, points) <= geom::kPi;
}

Encirclement evaluateEncirclement(geom::Vec2 target, const std::vector<geom::Vec2>& vessels,
                                  const CaptureCriterion& criterion) {
  Encirclement e;
  if (vessels.empty()) return e;
  for (const geom::Vec2& v : vessels) e.farthest_m = std::max(e.farthest_m, geom::distance(v, target));
  e.all_within_radius = e.farthest_m <= criterion.capture_radius_m + criterion.tolerance_m;
  e.largest_gap_rad = largestAngularGap(target, vessels);
  e.target_inside_hull = insideConvexHull(target, vessels) && e.largest_gap_rad <= criterion.max_angular_gap_rad;
  return e;
}

std::optional<double> CaptureMonitor::update(double sim_time_s, geom::Vec2 target,
                                             const std::vector<geom::Vec2>& vessels) {
  if (capture_time_s_) return capture_time_s_;
  last_ = evaluateEncirclement(target, vessels, criterion_);
  if (!last_.holds()) {
    holding_since_s_.reset();
    return std::nullopt;
  }
  if (!holding_since_s_) holding_since_s_ = sim_time_s;
  if (sim_time_s - *holding_since_s_ >= criterion_.hold_s - 1e-9) capture_time_s_ = sim_time_s;
  return capture_time_s_;
}

}  // namespace usv::hunt
