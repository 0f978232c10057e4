// Algorithm 1 smoother: the three cases of the paper on small hand-made maps, plus the
// properties every smoothed path must have.
#include <gtest/gtest.h>

#include <cmath>

#include "usv/planner/clearance.hpp"
#include "usv/planner/smoother.hpp"

using namespace usv::planner;
namespace geom = usv::geom;

namespace {

constexpr double kR = 15.0;
constexpr double kRs = 6.0;

geom::Obstacle box(const std::string& name, geom::Vec2 lo, geom::Vec2 hi) {
  return geom::Obstacle(name, geom::Polygon({lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}));
}

SmootherConfig config() {
  SmootherConfig c;
  c.turning_radius_m = kR;
  c.square_half_side_m = kRs;
  return c;
}

double polylineLength(const std::vector<geom::Vec2>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += geom::distance(p[i - 1], p[i]);
  return l;
}

// G1, curvature <= 1/R and clearance, checked piece by piece with exact geometry.
void expectValid(const Path& path, const ClearanceOracle& oracle, geom::Vec2 start, geom::Vec2 goal) {
  ASSERT_FALSE(path.empty());
  EXPECT_LT(geom::distance(path.pieces().front().start, start), 1e-9);
  EXPECT_LT(geom::distance(path.pieces().back().end(), goal), 1e-6);
  EXPECT_LT(path.maxPositionGap(), 1e-6);
  EXPECT_LT(path.maxHeadingGap(), 1e-6);
  EXPECT_LE(path.maxCurvature(), 1.0 / kR + 1e-12);
  // Dense check of clearance on samples every 5 cm.
  const SampledPath s = SampledPath::fromPath(path, 0.05);
  for (const geom::Vec2& p : s.points()) EXPECT_GT(oracle.distance(p), 0.0) << p.x << ", " << p.y;
}

// The left turn (0, 0) -> T = (100, 0) -> (100, 100) used by the case tests.
const geom::Vec2 kP{0, 0};
const geom::Vec2 kT{100, 0};
const geom::Vec2 kN{100, 100};
// An islet just inside the corner: a fillet of radius R would cut through it.
const geom::Obstacle kInnerIslet("inner", geom::Circle{{95.0, 6.0}, 2.0});

}  // namespace

TEST(Smoother, CaseOneFreeSquareCutsTheCorner) {
  const ExactClearance oracle(std::vector<geom::Obstacle>{});
  EXPECT_EQ(classifyCorner(kP, kT, kN, oracle, kRs), CornerCase::kCutCorner);
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  ASSERT_EQ(r.corners.size(), 1u);
  EXPECT_EQ(r.corners[0].corner_case, CornerCase::kCutCorner);
  EXPECT_EQ(r.corners[0].used, Construction::kFillet);
  // A quarter circle replaces 2 R of polyline: exactly shorter by (2 - pi / 2) R.
  EXPECT_NEAR(r.path.length(), 200.0 - (2.0 - geom::kPi / 2.0) * kR, 1e-9);
  EXPECT_NEAR(r.path.totalTurning(), geom::kPi / 2.0, 1e-9);
  expectValid(r.path, oracle, kP, kN);
}

TEST(Smoother, CaseTwoObstacleBesideTheRunBeforeTurnsLate) {
  // A wall along the outer (right) side of the run before T, and the islet inside the corner.
  const ExactClearance oracle(std::vector<geom::Obstacle>{box("wall", {40, -20}, {98, -2}), kInnerIslet});
  EXPECT_EQ(classifyCorner(kP, kT, kN, oracle, kRs), CornerCase::kTurnLate);
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  ASSERT_EQ(r.corners.size(), 1u);
  EXPECT_EQ(r.corners[0].corner_case, CornerCase::kTurnLate);
  EXPECT_EQ(r.corners[0].used, Construction::kLate);
  EXPECT_FALSE(r.corners[0].fallback);
  // Turning late: the path stays on the run before the turn all the way to T.
  const PathPiece& first = r.path.pieces().front();
  EXPECT_FALSE(first.isArc());
  EXPECT_LT(geom::distance(first.end(), kT), 1e-9);
  EXPECT_TRUE(r.path.pieces()[1].isArc());
  expectValid(r.path, oracle, kP, kN);
}

TEST(Smoother, CaseThreeObstacleBesideTheRunAfterTurnsEarly) {
  // A wall along the outer (right) side of the run after T, and the islet inside the corner.
  const ExactClearance oracle(std::vector<geom::Obstacle>{box("wall", {102, 2}, {120, 60}), kInnerIslet});
  EXPECT_EQ(classifyCorner(kP, kT, kN, oracle, kRs), CornerCase::kTurnEarly);
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  ASSERT_EQ(r.corners.size(), 1u);
  EXPECT_EQ(r.corners[0].corner_case, CornerCase::kTurnEarly);
  EXPECT_EQ(r.corners[0].used, Construction::kEarly);
  // Turning early: the turn ends at T, and the path then runs straight along the run after it.
  const PathPiece& last = r.path.pieces().back();
  EXPECT_FALSE(last.isArc());
  EXPECT_LT(geom::distance(last.start, kT), 1e-9);
  EXPECT_NEAR(last.start_heading_rad, geom::kPi / 2.0, 1e-9);
  expectValid(r.path, oracle, kP, kN);
}

TEST(Smoother, ObstacleAtTheCornerOnlyGoesAroundIt) {
  const ExactClearance oracle(std::vector<geom::Obstacle>{kInnerIslet});
  EXPECT_EQ(classifyCorner(kP, kT, kN, oracle, kRs), CornerCase::kAroundCorner);
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.corners[0].used, Construction::kAround);
  // Clearance forces the path outside the corner: longer than the polyline, but only a little.
  EXPECT_GT(r.path.length(), 200.0);
  EXPECT_LT(r.path.length(), 203.0);
  expectValid(r.path, oracle, kP, kN);
}

TEST(Smoother, PaperLiteralOrderUsesTheCaseConstructionFirst) {
  // With prefer_fillet off, a turn-late corner turns late even where a fillet would fit.
  const ExactClearance oracle(std::vector<geom::Obstacle>{box("wall", {40, -20}, {98, -2})});
  SmootherConfig c = config();
  c.prefer_fillet = false;
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, c);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.corners[0].used, Construction::kLate);
  c.prefer_fillet = true;
  const SmoothResult shorter = smoothPath({kP, kT, kN}, std::nullopt, oracle, c);
  ASSERT_TRUE(shorter.ok());
  EXPECT_EQ(shorter.corners[0].used, Construction::kFillet);
  EXPECT_LT(shorter.path.length(), r.path.length());
}

TEST(Smoother, FreeWaterZigZagIsNotLongerAndKeepsTheRadius) {
  const ExactClearance oracle(std::vector<geom::Obstacle>{});
  const std::vector<geom::Vec2> poly{{0, 0}, {60, 10}, {90, 70}, {160, 60}, {170, 140}, {100, 200}};
  const SmoothResult r = smoothPath(poly, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_LE(r.path.length(), polylineLength(poly));
  expectValid(r.path, oracle, poly.front(), poly.back());
}

TEST(Smoother, TightCornersAreMergedIntoOneTurn) {
  // Two 45-degree turns 3 m apart cannot each take a fillet of radius 15 m.
  const ExactClearance oracle(std::vector<geom::Obstacle>{});
  const std::vector<geom::Vec2> poly{{0, 0}, {50, 0}, {52.1213, 2.1213}, {52.1213, 60}};
  const SmoothResult r = smoothPath(poly, std::nullopt, oracle, config());
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.merged_corners, 1u);
  EXPECT_EQ(r.corners.size(), 1u);
  expectValid(r.path, oracle, poly.front(), poly.back());
}

TEST(Smoother, StartHeadingIsHonoured) {
  const ExactClearance oracle(std::vector<geom::Obstacle>{});
  // Heading away from the goal: the path must leave along the heading and turn round.
  for (double heading : {geom::kPi, -geom::kPi / 2.0, 0.3}) {
    const SmoothResult r = smoothPath({{0, 0}, {200, 0}}, heading, oracle, config());
    ASSERT_TRUE(r.ok()) << r.failure;
    EXPECT_NEAR(geom::angleDifference(r.path.pieces().front().start_heading_rad, heading), 0.0, 1e-9);
    EXPECT_EQ(r.path.pieces().front().isArc(), true);
    expectValid(r.path, oracle, {0, 0}, {200, 0});
  }
}

TEST(Smoother, FailsCleanlyWhereNoTurnFits) {
  // A 90-degree bend in a corridor 8 m wide: no radius-15 turn fits, at any stand-off.
  const std::vector<geom::Obstacle> walls{box("outer_a", {-10, -20}, {54, -4}), box("outer_b", {54, -20}, {70, 100}),
                                          box("inner", {-10, 4}, {46, 100})};
  const ExactClearance oracle(walls);
  const SmoothResult r = smoothPath({{0, 0}, {50, 0}, {50, 90}}, std::nullopt, oracle, config());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.path.empty());
  EXPECT_FALSE(r.failure.empty());
}

TEST(Smoother, StopsWhenTheCallerSaysSo) {
  const ExactClearance oracle(std::vector<geom::Obstacle>{});
  const SmoothResult r = smoothPath({kP, kT, kN}, std::nullopt, oracle, config(), [] { return true; });
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, SmoothStatus::kBudgetExhausted);
}
