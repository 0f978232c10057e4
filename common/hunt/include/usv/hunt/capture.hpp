#pragma once
// The capture criterion (docs/scenario.md, Outcomes): the target is captured when, continuously for
// hold_s seconds, (1) every active USV is within capture_radius + tolerance of the target,
// (2) the target lies inside the convex hull of the USVs, and (3) seen from the target no
// angular gap between consecutive USVs exceeds max_gap. A single USV can never capture.
//
// Capture that knows the shore (docs/paper-mapping.md, "Capture near land"): when land lies
// within capture_radius + tolerance of the target, the headings whose ray from the target
// reaches land within that horizon are closed as well; the target is caught when, among
// the bearings of the USVs within the radius and the closed headings, no gap exceeds
// max_gap, with at least two USVs within the radius. With no land that near this is the
// paper's criterion above, unchanged.

#include <optional>
#include <utility>
#include <vector>

#include "usv/geometry/obstacle.hpp"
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
  /// Land within the horizon closes headings: the shore-aware reading decides.
  bool shore_in_reach = false;
  int usvs_within_radius = 0;
  /// Share of the escape headings closed by land, in [0, 1].
  double shore_closed_share = 0.0;
  /// The shore-aware condition (meaningful when shore_in_reach).
  bool escape_closed = false;
  bool holds() const;  // the instantaneous condition, before the hold time
};

/// Land as the target meets it: the true obstacles, each grown by the target's clearance
/// (its half-beam plus the map's safety margin): a point is land when its distance to an
/// obstacle is at most clearance_m.
struct Shore {
  std::vector<geom::Obstacle> obstacles;
  double clearance_m = 0.0;
};

/// Escape headings sampled every 360 / samples degrees from heading 0 that land closes:
/// the ray from `target` (from 1 m out to horizon_m) reaches land. For a target already
/// nearer an obstacle than clearance_m, land is what lies nearer than its own distance less
/// 0.5 m (so the directions away from the shore it hugs stay open). Empty when no land is
/// that near.
std::vector<double> shoreClosedHeadings(geom::Vec2 target, const Shore& shore, double horizon_m, int samples = 360);

/// Largest angle between angularly consecutive points as seen from `centre`; 2 pi for
/// fewer than two points.
double largestAngularGap(geom::Vec2 centre, const std::vector<geom::Vec2>& points);
/// True when p is inside (or on) the convex hull of the points.
bool insideConvexHull(geom::Vec2 p, const std::vector<geom::Vec2>& points);

Encirclement evaluateEncirclement(geom::Vec2 target, const std::vector<geom::Vec2>& vessels,
                                  const CaptureCriterion& criterion);
/// The shore-aware criterion; with no land within capture_radius + tolerance it is
/// exactly the paper's criterion of the overload above.
Encirclement evaluateEncirclement(geom::Vec2 target, const std::vector<geom::Vec2>& vessels,
                                  const CaptureCriterion& criterion, const Shore& shore);

/// Tracks how long the condition has held, in sim time.
class CaptureMonitor {
 public:
  explicit CaptureMonitor(CaptureCriterion criterion, Shore shore = {})
      : criterion_(criterion), shore_(std::move(shore)) {}
  /// Feeds one sample; returns the capture time once the condition has held for hold_s.
  std::optional<double> update(double sim_time_s, geom::Vec2 target, const std::vector<geom::Vec2>& vessels);
  const Encirclement& last() const { return last_; }
  std::optional<double> captureTime() const { return capture_time_s_; }

 private:
  CaptureCriterion criterion_;
  Shore shore_;
  Encirclement last_;
  std::optional<double> holding_since_s_;
  std::optional<double> capture_time_s_;
};

}  // namespace usv::hunt
