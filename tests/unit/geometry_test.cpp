#include <gtest/gtest.h>

#include <stdexcept>

#include "usv/geometry/obstacle.hpp"

using namespace usv::geom;

namespace {
Polygon square(double half, Vec2 c = {}) {
  return Polygon({c + Vec2{-half, -half}, c + Vec2{half, -half}, c + Vec2{half, half}, c + Vec2{-half, half}});
}
}  // namespace

TEST(Angles, WrapIntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrapAngle(3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(2.0 * kPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(angleDifference(-3.0, 3.0), 2.0 * kPi - 6.0, 1e-12);
}

TEST(Segments, DistanceAndIntersection) {
  const Segment s{{0, 0}, {10, 0}};
  EXPECT_DOUBLE_EQ(distance(s, Vec2{5, 3}), 3.0);
  EXPECT_DOUBLE_EQ(distance(s, Vec2{13, 4}), 5.0);
  EXPECT_TRUE(segmentsIntersect(s, Segment{{5, -1}, {5, 1}}));
  EXPECT_TRUE(segmentsIntersect(s, Segment{{10, 0}, {12, 5}}));  // shared end point
  EXPECT_FALSE(segmentsIntersect(s, Segment{{0, 1}, {10, 1}}));
  EXPECT_DOUBLE_EQ(distance(s, Segment{{0, 2}, {10, 2}}), 2.0);
}

TEST(Polygon, NormalisesWindingAndComputesArea) {
  const Polygon clockwise({{0, 0}, {0, 2}, {2, 2}, {2, 0}});
  EXPECT_DOUBLE_EQ(clockwise.area(), 4.0);
  EXPECT_NEAR(clockwise.centroid().x, 1.0, 1e-12);
  EXPECT_NEAR(clockwise.centroid().y, 1.0, 1e-12);
  EXPECT_TRUE(clockwise.isConvex());
}

TEST(Polygon, RejectsDegenerateAndSelfIntersectingShapes) {
  EXPECT_THROW(Polygon({{0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(Polygon({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);
  EXPECT_THROW(Polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}), std::invalid_argument);  // bow tie
}

TEST(Polygon, ContainmentAndDistances) {
  const Polygon l_shape({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}});
  EXPECT_FALSE(l_shape.isConvex());
  EXPECT_TRUE(l_shape.contains({0.5, 3.0}));
  EXPECT_TRUE(l_shape.contains({4.0, 0.5}));  // boundary
  EXPECT_FALSE(l_shape.contains({2.0, 2.0}));
  EXPECT_DOUBLE_EQ(distance(l_shape, Vec2{2.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(distance(l_shape, Vec2{0.5, 0.5}), 0.0);
  EXPECT_DOUBLE_EQ(distance(l_shape, Segment{{2, 3}, {3, 3}}), 1.0);  // nearest: (1, 3)
  EXPECT_DOUBLE_EQ(distance(square(1.0, {10, 0}), square(1.0)), 8.0);
}

TEST(Polygon, TriangulationCoversTheArea) {
  const Polygon l_shape({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}});
  double sum = 0.0;
  const auto triangles = l_shape.triangulate();
  EXPECT_EQ(triangles.size(), 4u);
  for (const auto& t : triangles) sum += signedArea({t[0], t[1], t[2]});
  EXPECT_NEAR(sum, l_shape.area(), 1e-9);
}

TEST(Obstacle, Eq4ExpansionScalesAboutTheCentreThenAddsTheMargin) {
  const Obstacle island("island", square(10.0, {100, 50}));
  const Obstacle planning = expandForPlanning(island, 1.5, 2.0);
  // Half side 10 -> 25 (factor 2.5), then 2 m margin.
  EXPECT_NEAR(planning.distanceTo({100 + 30, 50}), 3.0, 1e-9);
  EXPECT_NEAR(planning.distanceTo({100 + 27, 50}), 0.0, 1e-9);
  EXPECT_NEAR(planning.boundingBox().max.x, 127.0, 1e-9);
  EXPECT_TRUE(planning.contains({126.5, 50}));
  EXPECT_FALSE(island.contains({126.5, 50}));

  const Obstacle buoy("buoy", Circle{{0, 0}, 4.0});
  const Obstacle buoy_planning = expandForPlanning(buoy, 1.5, 1.0);
  EXPECT_NEAR(buoy_planning.distanceTo({20, 0}), 20.0 - 11.0, 1e-9);
  EXPECT_NEAR(buoy_planning.distanceTo(Segment{{-20, 12}, {20, 12}}), 1.0, 1e-9);
}

TEST(Obstacle, TheBoundingBoxShortcutsAgreeWithTheMeasuredDistance) {
  // contains() and certainlyFartherThan() skip measuring far obstacles: over a grid of
  // points and segments around an inflated polygon and a circle, they never disagree with
  // distanceTo(), and the shortcut does fire for the far ones.
  const std::vector<Obstacle> obstacles{Obstacle("rock", Polygon({{0, 0}, {40, 5}, {30, 30}, {5, 25}}), 6.0),
                                        Obstacle("buoy", Circle{{100, -20}, 8.0}, 2.5)};
  int skipped = 0;
  for (const Obstacle& o : obstacles) {
    for (double x = -60; x <= 160; x += 3.7) {
      for (double y = -70; y <= 80; y += 3.3) {
        const Vec2 p{x, y};
        const double d = o.distanceTo(p);
        EXPECT_EQ(o.contains(p), d <= 0.0) << o.name() << " " << x << "," << y;
        for (const double limit : {0.0, 5.0, 20.0}) {
          if (o.certainlyFartherThan(p, limit)) {
            ++skipped;
            EXPECT_GT(d, limit) << o.name() << " " << x << "," << y;
          }
          const Segment s{p, p + Vec2{17.0, -9.0}};
          if (o.certainlyFartherThan(s, limit)) EXPECT_GT(o.distanceTo(s), limit) << o.name() << " " << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(skipped, 1000);
}

TEST(Obstacle, RejectsBadShapes) {
  EXPECT_THROW(Obstacle("x", Circle{{0, 0}, 0.0}), std::invalid_argument);
  EXPECT_THROW(Obstacle("x", Circle{{0, 0}, 1.0}, -1.0), std::invalid_argument);
  EXPECT_THROW(expandForPlanning(Obstacle("x", Circle{{0, 0}, 1.0}), -0.5, 0.0), std::invalid_argument);
}
