#include <gtest/gtest.h>

#include <cmath>

#include "usv/collision/collision_world.hpp"

using namespace usv;
using geom::Vec2;

namespace {
geom::Polygon triangle() { return geom::Polygon({{0, 0}, {4, 0}, {0, 4}}); }
geom::Polygon lShape() { return geom::Polygon({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}); }
}  // namespace

// Exact answers known by construction; fcl-notes.md warns the default solver misses
// these by tens of percent at a few metres.
TEST(CollisionWorld, PointDistancesAreExactAtRange) {
  const collision::CollisionWorld world({geom::Obstacle("tri", triangle())});
  EXPECT_NEAR(world.distance(Vec2{-5, 1}), 5.0, 1e-4);
  EXPECT_NEAR(world.distance(Vec2{2, -1}), 1.0, 1e-4);
  EXPECT_NEAR(world.distance(Vec2{2, -0.1}), 0.1, 1e-4);
  // Beyond the hypotenuse x + y = 4.
  EXPECT_NEAR(world.distance(Vec2{4, 4}), 4.0 / std::sqrt(2.0), 1e-4);
  EXPECT_DOUBLE_EQ(world.distance(Vec2{1, 1}), 0.0);
}

TEST(CollisionWorld, InflationIsSubtractedExactly) {
  const collision::CollisionWorld world(
      {geom::Obstacle("tri", triangle(), 2.0), geom::Obstacle("buoy", geom::Circle{{20, 0}, 3.0}, 1.0)});
  EXPECT_NEAR(world.distance(Vec2{-5, 1}), 3.0, 1e-4);
  EXPECT_DOUBLE_EQ(world.distance(Vec2{-1.5, 1}), 0.0);
  EXPECT_NEAR(world.distance(Vec2{20, 10}), 6.0, 1e-4);
}

TEST(CollisionWorld, NonConvexIslandsAreHandled) {
  const collision::CollisionWorld world({geom::Obstacle("l", lShape())});
  EXPECT_NEAR(world.distance(Vec2{3, 3}), 2.0, 1e-4);  // in the notch: nearest (3, 1) or (1, 3)
  EXPECT_DOUBLE_EQ(world.distance(Vec2{0.5, 3.5}), 0.0);
  EXPECT_NEAR(world.distance(geom::Segment{{2, 2}, {3, 2}}), 1.0, 1e-4);
}

TEST(CollisionWorld, SegmentQueriesSeeThroughAndAround) {
  const collision::CollisionWorld world({geom::Obstacle("tri", triangle())});
  EXPECT_DOUBLE_EQ(world.distance(geom::Segment{{-2, 1}, {6, 1}}), 0.0);  // crosses it
  EXPECT_NEAR(world.distance(geom::Segment{{-2, -3}, {6, -3}}), 3.0, 1e-4);
  EXPECT_TRUE(world.segmentClear(geom::Segment{{-2, -3}, {6, -3}}, 2.9));
  EXPECT_FALSE(world.segmentClear(geom::Segment{{-2, -3}, {6, -3}}, 3.1));
  // Segment entirely inside the obstacle: never "clear".
  EXPECT_DOUBLE_EQ(world.distance(geom::Segment{{0.5, 0.5}, {1.0, 0.5}}), 0.0);
}

TEST(CollisionWorld, HullQueriesUseTheRotatedFootprint) {
  const collision::CollisionWorld world({geom::Obstacle("tri", triangle())});
  const collision::Footprint hull{2.0, 1.0};
  // Box centred at (-3, 1), long axis along x: its near face is at x = -2.
  auto nearest = world.nearestToHull({{-3, 1}, 0.0}, hull);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_NEAR(nearest->distance_m, 2.0, 1e-4);
  // Turned 90 degrees, the near face is at x = -2.5.
  nearest = world.nearestToHull({{-3, 1}, geom::kPi / 2}, hull);
  EXPECT_NEAR(nearest->distance_m, 2.5, 1e-4);
  EXPECT_FALSE(world.hullCollision({{-3, 1}, 0.0}, hull).has_value());
  EXPECT_EQ(world.hullCollision({{-0.5, 1}, 0.0}, hull).value_or(99), 0u);
}

TEST(CollisionWorld, HullToHullDistance) {
  const collision::Footprint hull{6.0, 2.0};
  EXPECT_NEAR(collision::CollisionWorld::hullDistance({{0, 0}, 0.0}, hull, {{10, 0}, 0.0}, hull), 4.0, 1e-4);
  EXPECT_NEAR(collision::CollisionWorld::hullDistance({{0, 0}, 0.0}, hull, {{0, 7}, 0.0}, hull), 5.0, 1e-4);
  EXPECT_DOUBLE_EQ(collision::CollisionWorld::hullDistance({{0, 0}, 0.0}, hull, {{3, 0}, 1.0}, hull), 0.0);
}

TEST(CollisionWorld, EmptyWorldIsClearEverywhere) {
  const collision::CollisionWorld world({});
  EXPECT_TRUE(std::isinf(world.distance(Vec2{0, 0})));
  EXPECT_FALSE(world.nearestToHull({{0, 0}, 0.0}, {}).has_value());
}
