#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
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
    for (auto& row : cost)
      for (double& c : row) c = cost_of(rng);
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

// Capture that knows the shore (docs/paper-mapping.md, "Capture near land").
namespace {
// An island whose west shore runs along x = 10 from y = -60 to 60, and east to x = 80.
hunt::Shore islandEastOfTheOrigin() {
  return {{geom::Obstacle("island", geom::Polygon({{10, -60}, {80, -60}, {80, 60}, {10, 60}}))}, 4.25};
}
const hunt::CaptureCriterion kCriterion{35.0, 15.0, 150.0 * geom::kPi / 180.0, 3.0};
}  // namespace

TEST(ShoreCapture, WithNoLandNearItIsThePapersHullCriterion) {
  // Land 400 m away: every configuration of USVs decides as the paper's criterion does.
  const hunt::Shore far{{geom::Obstacle("far", geom::Circle{{400, 0}, 30})}, 4.25};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> range(10.0, 60.0), bearing(0.0, 2.0 * geom::kPi);
  int captures = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Vec2> vessels(2 + trial % 3);
    for (Vec2& v : vessels) v = geom::unitVector(bearing(rng)) * range(rng);
    const auto paper = hunt::evaluateEncirclement({0, 0}, vessels, kCriterion);
    const auto shore = hunt::evaluateEncirclement({0, 0}, vessels, kCriterion, far);
    EXPECT_FALSE(shore.shore_in_reach);
    EXPECT_EQ(shore.holds(), paper.holds()) << "trial " << trial;
    EXPECT_DOUBLE_EQ(shore.largest_gap_rad, paper.largest_gap_rad);
    captures += paper.holds() ? 1 : 0;
  }
  EXPECT_GT(captures, 20) << "the sample must hold captures as well as misses";
}

TEST(ShoreCapture, LandClosesTheHeadingsItsRaysReach) {
  const auto closed = hunt::shoreClosedHeadings({0, 0}, islandEastOfTheOrigin(), 50.0);
  // Reached within 50 m: shore at 10 - 4.25 = 5.75 m, so |heading| < acos(5.75 / 50) = 83.4 deg.
  ASSERT_FALSE(closed.empty());
  for (const double h : closed) {
    const double deg = geom::angleDifference(h, 0.0) * 180.0 / geom::kPi;
    EXPECT_LT(std::abs(deg), 84.0);
  }
  EXPECT_NEAR(static_cast<double>(closed.size()), 2 * 83 + 1, 2.0);
  EXPECT_TRUE(hunt::shoreClosedHeadings({-200, 0}, islandEastOfTheOrigin(), 50.0).empty());
}

TEST(ShoreCapture, TwoUsvsAndAnIslandCapture) {
  const hunt::Shore island = islandEastOfTheOrigin();
  // Two USVs on the open side, at 135 and 225 degrees: gaps 52, 90, 52 degrees.
  const std::vector<Vec2> two{{-30, 30}, {-30, -30}};
  EXPECT_FALSE(hunt::evaluateEncirclement({0, 0}, two, kCriterion).holds()) << "two USVs alone never capture";
  const auto e = hunt::evaluateEncirclement({0, 0}, two, kCriterion, island);
  EXPECT_TRUE(e.shore_in_reach);
  EXPECT_EQ(e.usvs_within_radius, 2);
  EXPECT_NEAR(e.largest_gap_rad * 180.0 / geom::kPi, 90.0, 1.5);
  EXPECT_TRUE(e.holds());
  hunt::CaptureMonitor monitor(kCriterion, island);
  std::optional<double> captured;
  for (int i = 0; i <= 80 && !captured; ++i) captured = monitor.update(i * 0.05, {0, 0}, two);
  ASSERT_TRUE(captured.has_value());
  EXPECT_NEAR(*captured, 3.0, 1e-9);
}

TEST(ShoreCapture, LandDoesNotCloseTheOpenSide) {
  const hunt::Shore island = islandEastOfTheOrigin();
  // Both USVs north (90 and 117 degrees): the 160 degrees from there round to the island's
  // south end (277 degrees) stay open.
  EXPECT_FALSE(hunt::evaluateEncirclement({0, 0}, {{0, 45}, {-20, 40}}, kCriterion, island).holds());
  // One USV with the island is not enough, wherever it is.
  EXPECT_FALSE(hunt::evaluateEncirclement({0, 0}, {{-40, 0}}, kCriterion, island).holds());
  // Two USVs on the open side but one beyond the radius: only one closes.
  EXPECT_FALSE(hunt::evaluateEncirclement({0, 0}, {{-30, 30}, {-80, -80}}, kCriterion, island).holds());
  // A target touching the shore is not shut in by the land behind it.
  const auto aground = hunt::evaluateEncirclement({7, 0}, {{-20, 30}}, kCriterion, island);
  EXPECT_TRUE(aground.shore_in_reach);
  EXPECT_FALSE(aground.holds());
  EXPECT_LT(aground.shore_closed_share, 0.6);
}
