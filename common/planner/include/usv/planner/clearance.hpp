#pragma once
// Clearance queries the planner needs (line of sight, arc clearance, metrics), behind a
// small interface so the same code runs on exact plane geometry or on FCL.

#include <memory>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::collision {
class CollisionWorld;
}

namespace usv::planner {

class ClearanceOracle {
 public:
  virtual ~ClearanceOracle() = default;
  /// Distance from p to the nearest obstacle; 0 inside; infinity with no obstacles.
  virtual double distance(geom::Vec2 p) const = 0;
  /// Distance from the segment to the nearest obstacle; 0 when they touch.
  virtual double distance(const geom::Segment& s) const = 0;
  /// True when every point of the segment is at least clearance_m from every obstacle.
  virtual bool segmentClear(const geom::Segment& s, double clearance_m) const { return distance(s) >= clearance_m; }
  /// True when no obstacle has a point in the closed box.
  virtual bool boxFree(const geom::Aabb& box) const = 0;
};

/// Exact plane geometry (geom::Obstacle::distanceTo), with bounding-box pruning.
class ExactClearance final : public ClearanceOracle {
 public:
  explicit ExactClearance(std::vector<geom::Obstacle> obstacles);
  double distance(geom::Vec2 p) const override;
  double distance(const geom::Segment& s) const override;
  bool segmentClear(const geom::Segment& s, double clearance_m) const override;
  bool boxFree(const geom::Aabb& box) const override;
  const std::vector<geom::Obstacle>& obstacles() const { return obstacles_; }

 private:
  std::vector<geom::Obstacle> obstacles_;
  std::vector<geom::Aabb> boxes_;  // bounding boxes of the inflated shapes
};

/// FCL (usv::collision::CollisionWorld, exact GST_INDEP distances). Box queries, which
/// only classify corners, are answered by exact geometry on the same obstacles.
class FclClearance final : public ClearanceOracle {
 public:
  explicit FclClearance(const std::vector<geom::Obstacle>& obstacles);
  ~FclClearance() override;
  double distance(geom::Vec2 p) const override;
  double distance(const geom::Segment& s) const override;
  bool segmentClear(const geom::Segment& s, double clearance_m) const override;
  bool boxFree(const geom::Aabb& box) const override;

 private:
  std::unique_ptr<collision::CollisionWorld> world_;
  ExactClearance exact_;
};

/// A circular arc: centre, radius, the angle of its start point seen from the centre, and
/// the signed sweep (positive counter-clockwise).
struct Arc {
  geom::Vec2 centre;
  double radius_m = 0.0;
  double start_angle_rad = 0.0;
  double sweep_rad = 0.0;
  geom::Vec2 pointAt(double fraction) const;
};

/// Lower bound on the arc's distance to the obstacles, from chords of at most
/// `max_chord_angle_rad` each, less their sagitta (every arc point is within the sagitta
/// of its chord), floored at 0.
double arcDistance(const ClearanceOracle& oracle, const Arc& arc, double max_chord_angle_rad = 0.05);
/// True when every point of the arc is provably at least clearance_m from the obstacles.
bool arcClear(const ClearanceOracle& oracle, const Arc& arc, double clearance_m, double max_chord_angle_rad = 0.05);

}  // namespace usv::planner
