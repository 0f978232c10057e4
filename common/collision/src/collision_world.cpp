#include "usv/collision/collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>

namespace usv::collision {
namespace {

using Real = double;
using Transform = fcl::Transform3<Real>;
using GeometryPtr = std::shared_ptr<fcl::CollisionGeometry<Real>>;

// Every 2-D shape lives in this z band; query shapes sit at z = 0 inside it.
constexpr Real kPrismHalfHeight = 10.0;
// Queries for points and segments use shapes this thin (a point is a tiny sphere).
constexpr Real kProbeRadius = 1e-6;

GeometryPtr makePrism(const std::vector<geom::Vec2>& ccw_convex_ring) {
  const int n = static_cast<int>(ccw_convex_ring.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3<Real>>>();
  for (const geom::Vec2& v : ccw_convex_ring) vertices->emplace_back(v.x, v.y, -kPrismHalfHeight);
  for (const geom::Vec2& v : ccw_convex_ring) vertices->emplace_back(v.x, v.y, kPrismHalfHeight);
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);  // top, counter-clockwise seen from above
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  faces->push_back(n);  // bottom, counter-clockwise seen from below
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  for (int i = 0; i < n; ++i) {  // sides, outward for a counter-clockwise ring
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convex<Real>>(vertices, n + 2, faces);
}

struct Piece {
  std::size_t obstacle_index;
  GeometryPtr geometry;
  Transform placement;
  geom::Aabb box;  // 2-D bounds of the core piece
};

Transform planarTransform(geom::Vec2 p, double heading_rad) {
  Transform t = Transform::Identity();
  t.translation() = fcl::Vector3<Real>(p.x, p.y, 0.0);
  t.linear() = fcl::AngleAxis<Real>(heading_rad, fcl::Vector3<Real>::UnitZ()).toRotationMatrix();
  return t;
}

double aabbDistance(const geom::Aabb& a, const geom::Aabb& b) {
  const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
  const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
  return std::hypot(dx, dy);
}

// Exact distance between two separated shapes, or 0 if they overlap.
double shapeDistance(const fcl::CollisionGeometry<Real>* a, const Transform& ta, const fcl::CollisionGeometry<Real>* b,
                     const Transform& tb) {
  fcl::CollisionRequest<Real> collision_request;
  collision_request.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResult<Real> collision_result;
  fcl::collide(a, ta, b, tb, collision_request, collision_result);
  if (collision_result.isCollision()) return 0.0;

  fcl::DistanceRequest<Real> request;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.enable_nearest_points = false;
  fcl::DistanceResult<Real> result;
  fcl::distance(a, ta, b, tb, request, result);
  const double d = result.min_distance;
  // FCL leaves min_distance at its max() sentinel for pairs it does not support.
  if (!std::isfinite(d) || d >= std::numeric_limits<Real>::max() * 0.5 || d < -1e-6) {
    throw CollisionError("FCL could not compute a distance between shape types " +
                         std::to_string(static_cast<int>(a->getNodeType())) + " and " +
                         std::to_string(static_cast<int>(b->getNodeType())));
  }
  return std::max(0.0, d);
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<geom::Obstacle> obstacles;
  std::vector<Piece> pieces;

  // Smallest (core distance - inflation) over pieces, for a query shape covering `query_box`.
  // Returns {distance, obstacle index}; pieces whose box lower bound cannot beat the best
  // so far are skipped.
  std::pair<double, std::size_t> nearest(const fcl::CollisionGeometry<Real>* query, const Transform& tq,
                                         const geom::Aabb& query_box, double stop_below) const {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (const Piece& piece : pieces) {
      const double inflation = obstacles[piece.obstacle_index].inflation_m();
      if (aabbDistance(piece.box, query_box) - inflation >= best) continue;
      const double d = std::max(0.0, shapeDistance(query, tq, piece.geometry.get(), piece.placement) - inflation);
      if (d < best) {
        best = d;
        best_index = piece.obstacle_index;
        if (best <= stop_below) break;
      }
    }
    return {best, best_index};
  }
};

CollisionWorld::CollisionWorld(const std::vector<geom::Obstacle>& obstacles) : impl_(std::make_unique<Impl>()) {
  impl_->obstacles = obstacles;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const geom::Obstacle& o = obstacles[i];
    if (const geom::Circle* c = o.circle()) {
      const geom::Aabb box{c->centre - geom::Vec2{c->radius_m, c->radius_m},
                           c->centre + geom::Vec2{c->radius_m, c->radius_m}};
      impl_->pieces.push_back({i, std::make_shared<fcl::Cylinder<Real>>(c->radius_m, 2.0 * kPrismHalfHeight),
                               planarTransform(c->centre, 0.0), box});
      continue;
    }
    const geom::Polygon& poly = *o.polygon();
    if (poly.isConvex()) {
      impl_->pieces.push_back({i, makePrism(poly.vertices()), Transform::Identity(), poly.boundingBox()});
      continue;
    }
    // Convex requires convexity, so a non-convex island is split into triangles.
    for (const auto& tri : poly.triangulate()) {
      const std::vector<geom::Vec2> ring{tri[0], tri[1], tri[2]};
      impl_->pieces.push_back({i, makePrism(ring), Transform::Identity(), geom::Polygon(ring).boundingBox()});
    }
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

std::size_t CollisionWorld::size() const { return impl_->obstacles.size(); }
const geom::Obstacle& CollisionWorld::obstacle(std::size_t index) const { return impl_->obstacles.at(index); }

double CollisionWorld::distance(geom::Vec2 p) const {
  const fcl::Sphere<Real> probe(kProbeRadius);
  const geom::Aabb box{p, p};
  const double d = impl_->nearest(&probe, planarTransform(p, 0.0), box, 0.0).first;
  return d > 0.0 ? d + kProbeRadius : 0.0;  // inf stays inf
}

double CollisionWorld::distance(const geom::Segment& s) const {
  const double length = s.length();
  if (length < 1e-9) return distance(s.a);
  // FCL's capsule runs along its local z axis: turn it into the plane along the segment.
  const fcl::Capsule<Real> probe(kProbeRadius, length);
  const geom::Vec2 mid = (s.a + s.b) * 0.5;
  const geom::Vec2 dir = (s.b - s.a) / length;
  Transform t = Transform::Identity();
  t.translation() = fcl::Vector3<Real>(mid.x, mid.y, 0.0);
  const fcl::Vector3<Real> axis(dir.x, dir.y, 0.0);
  t.linear() = Eigen::Quaternion<Real>::FromTwoVectors(fcl::Vector3<Real>::UnitZ(), axis).toRotationMatrix();
  const geom::Aabb box{{std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)},
                       {std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)}};
  const double d = impl_->nearest(&probe, t, box, 0.0).first;
  return d > 0.0 ? d + kProbeRadius : 0.0;  // inf stays inf
}

bool CollisionWorld::segmentClear(const geom::Segment& s, double clearance_m) const {
  return distance(s) >= clearance_m;
}

namespace {
geom::Aabb hullBox(const Pose2& pose, const Footprint& hull) {
  const double r = 0.5 * std::hypot(hull.length_m, hull.beam_m);
  return {pose.position_m - geom::Vec2{r, r}, pose.position_m + geom::Vec2{r, r}};
}
}  // namespace

std::optional<NearestObstacle> CollisionWorld::nearestToHull(const Pose2& pose, const Footprint& hull) const {
  if (impl_->pieces.empty()) return std::nullopt;
  const fcl::Box<Real> box(hull.length_m, hull.beam_m, 1.0);
  const auto [d, index] =
      impl_->nearest(&box, planarTransform(pose.position_m, pose.heading_rad), hullBox(pose, hull), 0.0);
  return NearestObstacle{index, d};
}

std::optional<std::size_t> CollisionWorld::hullCollision(const Pose2& pose, const Footprint& hull) const {
  const auto nearest = nearestToHull(pose, hull);
  if (nearest && nearest->distance_m <= 0.0) return nearest->index;
  return std::nullopt;
}

double CollisionWorld::hullDistance(const Pose2& a, const Footprint& hull_a, const Pose2& b, const Footprint& hull_b) {
  const fcl::Box<Real> box_a(hull_a.length_m, hull_a.beam_m, 1.0);
  const fcl::Box<Real> box_b(hull_b.length_m, hull_b.beam_m, 1.0);
  return shapeDistance(&box_a, planarTransform(a.position_m, a.heading_rad), &box_b,
                       planarTransform(b.position_m, b.heading_rad));
}

}  // namespace usv::collision
