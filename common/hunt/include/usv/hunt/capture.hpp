#pragma once
// The capture criterion (docs/hunt.md): the target is captured when, continuously for
// hold_s seconds, (1) every active USV is within capture_radius + tolerance of the target,
// (2) the target lies inside the convex hull of the USVs, and (3) seen from the target no
// angular gap between consecutive USVs exceeds max_gap. A single USV can never capture.

#include <optional>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::hunt {

struct CaptureCriterion {
  double capture_radius_m = 35.0;
  double tolerance_m = 15.0;
  double max_angular_gap_rad = 150.0 * geom::kPi / 180.0;
  double hold_s = 3.0;
};

struct Encirclement {
  bool all_within_radius = false;
  bool target_inside_hull = false;
  double largest_gap_rad = 2.0 * geom::kPi;
  double farthest_m = 0.0;
  bool holds() const;  // the instantaneous condition, before the hold time
};

/// Largest angle between angularly consecutive points as seen from `centre`; 2 pi for
/// fewer than two points.
double largestAngularGap(geom::Vec2 centre, const std::vector<geom::Vec2>& points);
/// True when p is inside (or on) the convex hull of the points.
bool insideConvexHull(geom::Vec2 p, const std::vector<geom::Vec2>& points);

Encirclement evaluateEncirclement(geom::Vec2 target, const std::vector<geom::Vec2>& vessels,
                                  const CaptureCriterion& criterion);

/// Tracks how long the condition has held, in sim time.
class CaptureMonitor {
 public:
  explicit CaptureMonitor(CaptureCriterion criterion) : criterion_(criterion) {}
  /// Feeds one sample; returns the capture time once the condition has held for hold_s.
  std::optional<double> update(double sim_time_s, geom::Vec2 target, const std::vector<geom::Vec2>& vessels);
  const Encirclement& last() const { return last_; }
  std::optional<double> captureTime() const { return capture_time_s_; }

 private:
  CaptureCriterion criterion_;
  Encirclement last_;
  std::optional<double> holding_since_s_;
  std::optional<double> capture_time_s_;
};

}  // namespace usv::hunt
