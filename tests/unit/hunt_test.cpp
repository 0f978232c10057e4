#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "usv/hunt/approach.hpp"
#include "usv/hunt/assignment.hpp"
#include "usv/hunt/capture.hpp"
#include "usv/hunt/coordinator.hpp"

using namespace usv;
using geom::Vec2;

TEST(Assignment, MatchesBruteForceOnRandomSmallCases) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> cost_of(0.0, 100.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 5;
    const int cols = rows + trial % 3;
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    for (auto& row : cost) for (double& c : row) c = cost_of(rng);
    const std::vector<int> got = hunt::solveAssignment(cost);
    // Every vessel a distinct slot.
    std::vector<int> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
    // Brute force over permutations of the columns.
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {
      double total = 0.0;
      for (int i = 0; i < rows; ++i) total += cost[i][perm[i]];
      best = std::min(best, total);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(hunt::assignmentCost(cost, got), best, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, RejectsImpossibleProblems) {
  EXPECT_THROW(hunt::solveAssignment({{1.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(hunt::solveAssignment({{std::nan("")}}), std::invalid_argument);
  EXPECT_TRUE(hunt::solveAssignment({}).empty());
}

TEST(Approach, PointsAreEvenlySpacedAndTheFirstIsAhead) {
  const hunt::TargetSnapshot target{{10, 20}, geom::kPi / 2, {0, 10}};
  const auto points = hunt::circlePoints(target, 4, 30.0);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_NEAR(points[0].position_m.x, 10.0, 1e-9);
  EXPECT_NEAR(points[0].position_m.y, 50.0, 1e-9);
  for (const auto& p : points) {
    EXPECT_NEAR(geom::distance(p.position_m, target.position_m), 30.0, 1e-9);
    EXPECT_DOUBLE_EQ(p.velocity_mps.y, 10.0);
  }
  EXPECT_NEAR(hunt::largestAngularGap(target.position_m, {points[0].position_m, points[1].position_m,
                                                          points[2].position_m, points[3].position_m}),
              geom::kPi / 2, 1e-9);
}

TEST(Capture, GapAndHullTests) {
  const std::vector<Vec2> triangle{{10, 0}, {-5, 8.66}, {-5, -8.66}};
  EXPECT_NEAR(hunt::largestAngularGap({0, 0}, triangle), 2.0 * geom::kPi / 3.0, 1e-3);
  EXPECT_TRUE(hunt::insideConvexHull({0, 0}, triangle));
  EXPECT_FALSE(hunt::insideConvexHull({20, 0}, triangle));
  EXPECT_FALSE(hunt::insideConvexHull({0, 0}, {{1, 0}, {-1, 0}}));  // two vessels enclose nothing
}

TEST(Capture, MustHoldForTheHoldTime) {
  hunt::CaptureMonitor monitor({30.0, 5.0, 150.0 * geom::kPi / 180.0, 2.0});
  const std::vector<Vec2> ring{{30, 0}, {-15, 26}, {-15, -26}};
  EXPECT_FALSE(monitor.update(0.0, {0, 0}, ring));
  EXPECT_FALSE(monitor.update(1.0, {0, 0}, ring));
  // One vessel too far breaks the hold; the clock starts again.
  EXPECT_FALSE(monitor.update(1.5, {0, 0}, {{60, 0}, {-15, 26}, {-15, -26}}));
  EXPECT_FALSE(monitor.update(3.0, {0, 0}, ring));
  EXPECT_FALSE(monitor.update(4.9, {0, 0}, ring));
  const auto captured = monitor.update(5.0, {0, 0}, ring);
  ASSERT_TRUE(captured.has_value());
  EXPECT_DOUBLE_EQ(*captured, 5.0);
}

TEST(Capture, AllOnOneSideIsNotACapture) {
  const auto e = hunt::evaluateEncirclement({0, 0}, {{20, 0}, {20, 10}, {20, -10}}, {30.0, 5.0, 2.6, 1.0});
  EXPECT_TRUE(e.all_within_radius);
  EXPECT_FALSE(e.target_inside_hull);
  EXPECT_FALSE(e.holds());
}

TEST(ApproachCoordinator, AssignsByLeastDistanceAndReassignsWhenAVesselDrops) {
  hunt::ApproachCoordinator coordinator({30.0, 2.0, 0.1});
  const hunt::TargetSnapshot target{{0, 0}, 0.0, {10, 0}};
  // Three vessels placed right next to the three circle points, in scrambled order.
  const auto points = hunt::circlePoints(target, 3, 30.0);
  std::vector<hunt::VesselSnapshot> vessels{{7, points[2].position_m + Vec2{1, 0}},
                                            {3, points[0].position_m + Vec2{0, 1}},
                                            {5, points[1].position_m + Vec2{-1, 0}}};
  auto out = coordinator.update(0.0, target, vessels);
  ASSERT_EQ(out.assignments.size(), 3u);
  EXPECT_EQ(out.epoch, 1u);
  EXPECT_EQ(out.assignments[0].slot, 2);
  EXPECT_EQ(out.assignments[1].slot, 0);
  EXPECT_EQ(out.assignments[2].slot, 1);
  EXPECT_DOUBLE_EQ(out.assignments[0].point.velocity_mps.x, 10.0);

  // Same fleet, same geometry: the epoch stays.
  out = coordinator.update(0.5, target, vessels);
  EXPECT_EQ(out.epoch, 1u);

  // Vessel 5 drops out: two slots now, re-solved at once.
  vessels.pop_back();
  out = coordinator.update(0.6, target, vessels);
  EXPECT_EQ(out.epoch, 2u);
  ASSERT_EQ(out.assignments.size(), 2u);
  EXPECT_NE(out.assignments[0].slot, out.assignments[1].slot);
  EXPECT_NEAR(geom::distance(out.assignments[0].point.position_m, out.assignments[1].point.position_m), 60.0, 1e-9);
}
