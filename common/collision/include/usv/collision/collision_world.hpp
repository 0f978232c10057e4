#pragma once
// Collision and clearance queries against 2-D obstacles, done by FCL in 3-D: every
// obstacle core is a prism (convex pieces) or a cylinder extruded over a z band shared by
// every query shape. An obstacle's inflation (the Eq. 4 safety margin) is applied exactly
// by subtracting it from core distances, which is what a Minkowski sum with a disc means.
//
// FCL's default GJK solver gives distances wrong by tens of percent at a few metres
// (shared/docs/fcl-notes.md): every request here uses GST_INDEP. A query FCL cannot
// answer (unsupported pair, NaN result) throws CollisionError; it never reads as "clear".

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::collision {

class CollisionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Rectangular hull footprint centred on the vessel's reference point.
struct Footprint {
  double length_m = 6.0;  // along the bow
  double beam_m = 2.5;    // across
};

struct Pose2 {
  geom::Vec2 position_m;
  double heading_rad = 0.0;
};

struct NearestObstacle {
  std::size_t index = 0;    // into the obstacle list the world was built from
  double distance_m = 0.0;  // 0 when touching or overlapping
};

class CollisionWorld {
 public:
  explicit CollisionWorld(const std::vector<geom::Obstacle>& obstacles);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  std::size_t size() const;
  const geom::Obstacle& obstacle(std::size_t index) const;

  /// Distance from p to the nearest obstacle (inflation included); 0 inside.
  /// Infinity when there are no obstacles.
  double distance(geom::Vec2 p) const;
  /// Distance from the segment to the nearest obstacle; 0 when they touch.
  double distance(const geom::Segment& s) const;
  /// True when every point of the segment is at least clearance_m from every obstacle.
  bool segmentClear(const geom::Segment& s, double clearance_m) const;

  /// Nearest obstacle to the hull at `pose`; nullopt when there are no obstacles.
  std::optional<NearestObstacle> nearestToHull(const Pose2& pose, const Footprint& hull) const;
  /// Index of an obstacle the hull overlaps, if any.
  std::optional<std::size_t> hullCollision(const Pose2& pose, const Footprint& hull) const;

  /// Exact distance between two hulls (0 when they overlap); used for vessel-vessel checks.
  static double hullDistance(const Pose2& a, const Footprint& hull_a, const Pose2& b, const Footprint& hull_b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usv::collision
