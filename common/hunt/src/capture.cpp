#include "usv/hunt/capture.hpp"

#include <algorithm>
#include <cmath>

namespace usv::hunt {
namespace {
constexpr double kRayStart_m = 1.0;  // rays start this far out from the target
}  // namespace

bool Encirclement::holds() const {
  if (shore_in_reach) return escape_closed;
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

std::vector<double> shoreClosedHeadings(geom::Vec2 target, const Shore& shore, double horizon_m, int samples) {
  std::vector<const geom::Obstacle*> near;
  double nearest_m = 1e300;
  for (const geom::Obstacle& o : shore.obstacles) {
    // Beyond the horizon it is not near, nor the nearest of any near one.
    if (o.certainlyFartherThan(target, horizon_m + shore.clearance_m)) continue;
    const double d = o.distanceTo(target);
    if (d <= horizon_m + shore.clearance_m) near.push_back(&o);
    nearest_m = std::min(nearest_m, d);
  }
  std::vector<double> closed;
  if (near.empty() || samples < 1 || horizon_m <= kRayStart_m) return closed;
  // A target already nearer the land than its clearance (run aground, or hugging the
  // shore) is shut in only where the ray comes nearer still: the directions that lead
  // away from the land it touches stay open.
  const double land_within_m = std::min(shore.clearance_m, std::max(0.0, nearest_m - kRayStart_m / 2.0));
  for (int k = 0; k < samples; ++k) {
    const double heading = 2.0 * geom::kPi * k / samples;
    const geom::Vec2 direction = geom::unitVector(heading);
    const geom::Segment ray{target + direction * kRayStart_m, target + direction * horizon_m};
    for (const geom::Obstacle* o : near) {
      if (o->certainlyFartherThan(ray, land_within_m)) continue;
      if (o->distanceTo(ray) <= land_within_m) {
        closed.push_back(heading);
        break;
      }
    }
  }
  return closed;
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

Encirclement evaluateEncirclement(geom::Vec2 target, const std::vector<geom::Vec2>& vessels,
                                  const CaptureCriterion& criterion, const Shore& shore) {
  Encirclement e = evaluateEncirclement(target, vessels, criterion);
  const double horizon_m = criterion.capture_radius_m + criterion.tolerance_m;
  const std::vector<double> closed = shoreClosedHeadings(target, shore, horizon_m);
  if (closed.empty()) return e;
  e.shore_in_reach = true;
  e.shore_closed_share = static_cast<double>(closed.size()) / 360.0;
  // Closed directions: every land heading, and the bearing of every USV within the radius.
  std::vector<geom::Vec2> directions;
  for (const double heading : closed) directions.push_back(target + geom::unitVector(heading));
  for (const geom::Vec2& v : vessels) {
    if (geom::distance(v, target) > horizon_m) continue;
    ++e.usvs_within_radius;
    directions.push_back(v);
  }
  e.largest_gap_rad = largestAngularGap(target, directions);
  e.escape_closed = e.usvs_within_radius >= 2 && e.largest_gap_rad <= criterion.max_angular_gap_rad;
  return e;
}

std::optional<double> CaptureMonitor::update(double sim_time_s, geom::Vec2 target,
                                             const std::vector<geom::Vec2>& vessels) {
  if (capture_time_s_) return capture_time_s_;
  last_ = evaluateEncirclement(target, vessels, criterion_, shore_);
  if (!last_.holds()) {
    holding_since_s_.reset();
    return std::nullopt;
  }
  if (!holding_since_s_) holding_since_s_ = sim_time_s;
  if (sim_time_s - *holding_since_s_ >= criterion_.hold_s - 1e-9) capture_time_s_ = sim_time_s;
  return capture_time_s_;
}

}  // namespace usv::hunt
