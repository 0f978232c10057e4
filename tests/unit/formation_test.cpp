#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "usv/hunt/capture.hpp"
#include "usv/hunt/formation.hpp"
#include "usv/hunt/paper_coordinator.hpp"
#include "usv/hunt/prediction.hpp"

using namespace usv;
using geom::Vec2;

TEST(UArray, LambdaConditionIsTheParabolasDistanceFromTheTarget) {
  // y = x^2/20 - 190: least distance sqrt(a b - a^2/4) = sqrt(3700) = 60.8 m.
  EXPECT_NEAR(hunt::uArrayClearance(20.0, 190.0), std::sqrt(3700.0), 1e-9);
  // Brute force over the parabola agrees.
  double least = 1e9;
  for (double x = -200; x <= 200; x += 0.01) least = std::min(least, std::hypot(x, x * x / 20.0 - 190.0));
  EXPECT_NEAR(least, hunt::uArrayClearance(20.0, 190.0), 1e-3);
  EXPECT_TRUE(hunt::lambdaConditionHolds({20.0, 190.0, 8.0, 60.0}));
  EXPECT_FALSE(hunt::lambdaConditionHolds({20.0, 190.0, 8.0, 61.0}));
  EXPECT_NEAR(hunt::smallestAllowedB(20.0, 60.0), 3600.0 / 20.0 + 5.0, 1e-9);
  // Narrow U (b < a/2): the vertex is the nearest point.
  EXPECT_DOUBLE_EQ(hunt::uArrayClearance(20.0, 4.0), 4.0);
}

TEST(UArray, SlotsAreSymmetricAboutTheAxisAndOnTheParabola) {
  const auto frame = hunt::targetFrame({100, 50}, {100, 250}, 0.0);  // P_mid due north
  // y axis from P_mid to the target (south), x axis 90 degrees clockwise of it (west).
  EXPECT_NEAR(frame.y_axis.y, -1.0, 1e-12);
  EXPECT_NEAR(frame.x_axis.x, -1.0, 1e-12);
  const hunt::UArrayParams u{20.0, 190.0, 8.0, 50.0};
  const auto slots = hunt::uArraySlots(frame, 5, u, 30.0, {});
  ASSERT_EQ(slots.size(), 5u);
  // Slot 0 at the vertex, 190 m north of the target.
  EXPECT_NEAR(slots[0].position_m.x, 100.0, 1e-9);
  EXPECT_NEAR(slots[0].position_m.y, 240.0, 1e-9);
  for (int pair = 1; pair <= 3; pair += 2) {
    const Vec2 a = frame.toLocal(slots[pair].position_m);
    const Vec2 b = frame.toLocal(slots[pair + 1].position_m);
    EXPECT_NEAR(a.x, -b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(a.y, a.x * a.x / 20.0 - 190.0, 1e-9);
    EXPECT_GE(std::hypot(a.x, a.y), 50.0);
  }
  EXPECT_NEAR(std::abs(frame.toLocal(slots[3].position_m).x), 60.0, 1e-9);
}

TEST(UArray, Eq16SpacingUsesTheManhattanDistance) {
  EXPECT_NEAR(hunt::eq16Spacing(15.0, 10.0, 5.0, {30, 40}, {0, 0}), 15.0 * 70.0 / 50.0, 1e-12);
}

TEST(Circles, Eq18FactorAndTheBlockingFanOfEq26) {
  // Table 1: v_goal 10, w_goal 0.7, three USVs at 15 m/s and 1 rad/s.
  EXPECT_NEAR(hunt::eq18Factor(10.0, 0.7, {15, 15, 15}, {1, 1, 1}), 3.0 * (30.0 + 31.5) / 45.0, 1e-12);
  const hunt::TargetSnapshot target{{0, 0}, 0.0, {10, 0}};
  const auto fan = hunt::blockSlots(target, 5, 30.0, geom::kPi / 2, geom::kPi / 12);
  const double expected_deg[] = {90, 75, 105, 60, 120};  // theta_run + (-1)^i floor((i+1)/2) 15 deg
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(geom::headingOf(fan[i].position_m) * 180.0 / geom::kPi, expected_deg[i], 1e-9) << i;
    EXPECT_NEAR(geom::norm(fan[i].position_m), 30.0, 1e-9);
  }
}

TEST(Interception, ApolloniusPointOnAStraightPath) {
  // Target from the origin east at 10 m/s; a USV at (300, 300) at 15 m/s.
  hunt::TargetPredictor predictor;
  predictor.observe({0.0, {-10, 0}, 0.0, 10.0});
  predictor.observe({1.0, {0, 0}, 0.0, 10.0});
  const auto path = predictor.predict(120.0, 0.01);
  const auto p = hunt::interceptionPoint({300, 300}, 15.0, path);
  // Earliest x with |(x,0)-(300,300)| = 1.5 x: 1.25 x^2 + 600 x - 180000 = 0.
  const double x = (-600.0 + std::sqrt(600.0 * 600.0 + 4 * 1.25 * 180000.0)) / 2.5;
  EXPECT_NEAR(p.position_m.x, x, 0.2);
  EXPECT_NEAR(p.position_m.y, 0.0, 1e-9);
  EXPECT_NEAR(geom::distance(p.position_m, {300, 300}) / geom::distance(p.position_m, {0, 0}), 1.5, 0.01);
}

TEST(Interception, TurningTargetIsPredictedOnItsArc) {
  hunt::TargetPredictor predictor(5.0);
  for (int i = 0; i <= 20; ++i) {  // a 0.1 rad/s turn at 10 m/s: radius 100 m about (0, 100)
    const double t = i * 0.1, h = 0.1 * t;
    predictor.observe({t, {100 * std::sin(h), 100 - 100 * std::cos(h)}, h, 10.0});
  }
  EXPECT_NEAR(predictor.turnRate_radps(), 0.1, 1e-9);
  for (const auto& p : predictor.predict(20.0, 1.0)) EXPECT_NEAR(geom::distance(p.position_m, {0, 100}), 100.0, 0.5);
}

TEST(PaperCoordinator, AmbushThenCirclesThenBlock) {
  // The paper's order of phases, against a route target (one that flees has its plans
  // chosen by predicted capture time: below).
  hunt::PaperSettings settings;
  settings.bounds = {{-2000, -2000}, {2000, 2000}};
  settings.target_flees = false;
  hunt::PaperCoordinator coordinator(settings, nullptr);
  // The target runs east; three USVs wait far ahead of it, off its path.
  std::vector<hunt::VesselSnapshot> vessels{{1, {500, 150}}, {2, {500, -150}}, {3, {650, 0}}};
  Vec2 target{0, 0};
  hunt::CoordinatorOutput out;
  for (int i = 0; i < 3; ++i) {
    out = coordinator.update(i * 0.05, {target, 0.0, {10, 0}}, vessels);
    target += Vec2{0.5, 0};
  }
  EXPECT_EQ(out.phase, hunt::Phase::kPreForm);
  ASSERT_EQ(out.assignments.size(), 3u);
  for (const auto& a : out.assignments) {
    EXPECT_GT(a.point.position_m.x, 100.0) << "U slots lie ahead of the target";
    EXPECT_DOUBLE_EQ(geom::norm(a.point.velocity_mps), 0.0) << "the ambush is laid still";
  }
  // The target comes within the trigger distance of a USV: ENCIRCLE.
  vessels[0].position_m = target + Vec2{60, 60};
  out = coordinator.update(0.2, {target, 0.0, {10, 0}}, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kEncircle);
  // Everyone on the Rv circle, evenly spaced: after settle_s, CAPTURE on the Rc circle.
  const auto ring = hunt::circlePoints({target, 0.0, {10, 0}}, 3, settings.encircle_radius_m);
  for (std::size_t i = 0; i < 3; ++i) vessels[i].position_m = ring[i].position_m;
  for (int i = 0; i <= 25; ++i) out = coordinator.update(0.25 + i * 0.05, {target, 0.0, {10, 0}}, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kCapture);
  for (const auto& a : out.assignments) {
    EXPECT_NEAR(geom::distance(a.point.position_m, target), settings.capture_radius_m, 1e-6);
  }
  // All three USVs bunch up on one side, the target heading into the open side: BLOCK.
  vessels = {{1, target + Vec2{-30, 10}}, {2, target + Vec2{-30, -10}}, {3, target + Vec2{-35, 0}}};
  for (int i = 0; i <= 60; ++i) out = coordinator.update(2.0 + i * 0.05, {target, 0.0, {10, 0}}, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kBlock);
  for (const auto& a : out.assignments) EXPECT_GT(a.point.position_m.x - target.x, 30.0) << "the fan is ahead";
}

// Three USVs 200-250 m behind a target fleeing east. With the boundary far ahead they can
// still get ahead of it and lay the ambush; with the boundary 60 s ahead they cannot, and
// the wide circle (about a minute to form) is skipped for the capture circle.
hunt::Phase phaseOfAChaseWithBoundaryAt(double boundary_x_m) {
  hunt::PaperSettings settings;
  settings.bounds = {{-2000, -2000}, {boundary_x_m, 2000}};
  settings.target_flees = false;  // the paper's order of phases
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const std::vector<hunt::VesselSnapshot> vessels{{1, {-200, 60}}, {2, {-200, -60}}, {3, {-250, 0}}};
  hunt::CoordinatorOutput out;
  for (int i = 0; i < 10; ++i) out = coordinator.update(i * 0.05, {{0.5 * i, 0}, 0.0, {10, 0}}, vessels);
  return out.phase;
}

TEST(PaperCoordinator, ChaseNarrowsAtOnceWhenTheBoundaryIsTooNearForTheWideCircle) {
  EXPECT_EQ(phaseOfAChaseWithBoundaryAt(1900.0), hunt::Phase::kPreForm) << "190 s to the boundary: ambush ahead";
  EXPECT_EQ(phaseOfAChaseWithBoundaryAt(600.0), hunt::Phase::kCapture) << "60 s to the boundary: no time";
}

TEST(PaperCoordinator, ATargetTurningWithinTheMapIsNotHurriedByTheBoundaryAheadOfIt) {
  // The target circles (radius 100 m) with the boundary 300 m ahead of its heading: its
  // predicted path never leaves the map, so the wide circle has all the time it needs.
  hunt::PaperSettings settings;
  settings.bounds = {{-600, -600}, {300, 600}};
  settings.target_flees = false;  // the paper's order of phases
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const std::vector<hunt::VesselSnapshot> vessels{{1, {-400, 160}}, {2, {-400, 40}}, {3, {-450, 100}}};
  const double turn_rate = 0.1, speed = 10.0;
  hunt::CoordinatorOutput out;
  for (int i = 0; i < 40; ++i) {
    const double t = i * 0.05, heading = turn_rate * t;
    const Vec2 position{100.0 * std::sin(heading), 100.0 - 100.0 * std::cos(heading)};
    out = coordinator.update(t, {position, heading, geom::unitVector(heading) * speed}, vessels);
  }
  EXPECT_NE(out.phase, hunt::Phase::kCapture);
}

// Three USVs wait far ahead of a target that flees east, as in AmbushThenCirclesThenBlock:
// the chase meets it long before it could reach the vertex of a U laid beyond them, so no
// U is laid: the chase, on the wide circle, which the USVs ahead reach sooner.
TEST(PaperCoordinator, AFleeingTargetGetsThePlanOfLeastPredictedCaptureTime) {
  hunt::PaperSettings settings;
  settings.bounds = {{-2000, -2000}, {2000, 2000}};
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const std::vector<hunt::VesselSnapshot> vessels{{1, {500, 150}}, {2, {500, -150}}, {3, {650, 0}}};
  hunt::CoordinatorOutput out;
  for (int i = 0; i < 3; ++i) out = coordinator.update(i * 0.05, {{0.5 * i, 0}, 0.0, {10, 0}}, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kEncircle);
  for (const auto& a : out.assignments) EXPECT_GT(geom::norm(a.point.velocity_mps), 0.0) << "no still U slot";
}

TEST(PaperCoordinator, AFleeingTargetKeepsTheWideRingThatFormsSoonerThanTheCaptureCircle) {
  // The USVs already on the wide ring about a fleeing target: the ring holds until it has
  // settled; the capture circle (24 m further in) would not close sooner.
  hunt::PaperSettings settings;
  settings.bounds = {{-2000, -2000}, {2000, 2000}};
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const hunt::TargetSnapshot target{{0, 0}, 0.0, {10, 0}};
  std::vector<hunt::VesselSnapshot> vessels;
  const auto ring = hunt::circlePoints(target, 3, settings.encircle_radius_m);
  for (std::uint16_t i = 0; i < 3; ++i) vessels.push_back({static_cast<std::uint16_t>(i + 1), ring[i].position_m});
  hunt::CoordinatorOutput out = coordinator.update(0.0, target, vessels);
  ASSERT_EQ(out.phase, hunt::Phase::kEncircle);
  out = coordinator.update(0.05, target, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kEncircle);
  for (const auto& a : out.assignments) {
    EXPECT_NEAR(geom::distance(a.point.position_m, target.position_m), settings.encircle_radius_m, 1e-6);
  }
}

// A fleeing target with the USVs on the wide ring but one, 60 m outside its point abeam:
// the ring forms in 5.4 s, the capture circle in 7.5 s. Three USVs keep the ring. Four also
// count the ring's way in to the circle (24 m at the 5 m/s they have over the target, 4.8 s),
// 10.2 s in all, and take the capture circle, whose gaps of a quarter turn hold the target.
hunt::Phase phaseWithOneUsvOutsideTheRing(int usvs) {
  hunt::PaperSettings settings;
  settings.bounds = {{-2000, -2000}, {2000, 2000}};
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const hunt::TargetSnapshot target{{0, 0}, 0.0, {10, 0}};
  const auto ring = hunt::circlePoints(target, usvs, settings.encircle_radius_m);
  std::vector<hunt::VesselSnapshot> vessels;
  for (int i = 0; i < usvs; ++i) vessels.push_back({static_cast<std::uint16_t>(i + 1), ring[i].position_m});
  Vec2& outside = vessels.back().position_m;
  outside = outside + geom::normalized(outside - target.position_m) * 60.0;
  hunt::CoordinatorOutput out = coordinator.update(0.0, target, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kEncircle) << usvs << " USVs";
  return coordinator.update(0.05, target, vessels).phase;
}

TEST(PaperCoordinator, FourUsvsTakeTheCaptureCircleWhenTheRingWouldStillHaveToCloseIn) {
  EXPECT_EQ(phaseWithOneUsvOutsideTheRing(3), hunt::Phase::kEncircle);
  EXPECT_EQ(phaseWithOneUsvOutsideTheRing(4), hunt::Phase::kCapture);
}

TEST(Interception, TimeToMeetAMovingSlot) {
  // A slot 100 m ahead running away at 10 m/s from a 15 m/s vessel: 100 / 5 = 20 s.
  EXPECT_NEAR(hunt::interceptTime({0, 0}, 15.0, {{100, 0}, {10, 0}}), 20.0, 1e-9);
  // Coming towards the vessel: 100 / 25 = 4 s.
  EXPECT_NEAR(hunt::interceptTime({0, 0}, 15.0, {{100, 0}, {-10, 0}}), 4.0, 1e-9);
  // A still slot: distance / speed.
  EXPECT_NEAR(hunt::interceptTime({0, 0}, 15.0, {{30, 40}, {0, 0}}), 50.0 / 15.0, 1e-9);
  // Faster than the vessel and running away: never.
  EXPECT_GT(hunt::interceptTime({0, 0}, 5.0, {{100, 0}, {10, 0}}), 1e5);
}

// Circles beside land and interception when behind (docs/paper-mapping.md).
namespace {
// A true island west shore at x = 10 (y -60..60), and its planner expansion.
geom::Obstacle trueIsland() {
  return geom::Obstacle("island", geom::Polygon({{10, -60}, {80, -60}, {80, 60}, {10, 60}}));
}
bool onWater(Vec2 p, const std::vector<geom::Obstacle>& expanded) {
  for (const auto& o : expanded) {
    if (o.contains(p)) return false;
  }
  return true;
}
}  // namespace

TEST(ShoreAwareCircle, PointsShareTheOpenArcAndNoneIsOnLand) {
  const std::vector<geom::Obstacle> expanded =
      geom::expandForPlanning(std::vector<geom::Obstacle>{trueIsland()}, 1.5, 3.0);
  const hunt::Shore shore{{trueIsland()}, 4.25};
  const hunt::TargetSnapshot target{{0, 0}, 0.0, {0, 0}};
  // The plain circle puts point 0 straight ahead, on the island.
  const auto plain = hunt::circlePoints(target, 3, 36.0);
  EXPECT_FALSE(onWater(plain[0].position_m, expanded));
  const auto closed = hunt::shoreClosedHeadings(target.position_m, shore, 50.0);
  const auto points = hunt::shoreAwareCirclePoints(target, 3, 36.0, closed);
  ASSERT_EQ(points.size(), 3u);
  std::vector<Vec2> directions;
  for (const auto& p : points) {
    EXPECT_NEAR(geom::distance(p.position_m, target.position_m), 36.0, 1e-9);
    EXPECT_LT(p.position_m.x, 0.0) << "on the open (west) side";
    directions.push_back(p.position_m);
  }
  for (const double h : closed) directions.push_back(target.position_m + geom::unitVector(h));
  // Open arc about 194 degrees shared by 3 points: gaps of about 48.5 degrees.
  EXPECT_LT(hunt::largestAngularGap(target.position_m, directions), 50.0 * geom::kPi / 180.0);
  // With no land the paper's circle, unchanged.
  const auto open_water = hunt::shoreAwareCirclePoints(target, 3, 36.0, {});
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(open_water[i].position_m, plain[i].position_m);
}

TEST(ShoreAwareCircle, SlotsOnLandMoveToTheNearestWaterAndOthersStay) {
  const std::vector<geom::Obstacle> expanded =
      geom::expandForPlanning(std::vector<geom::Obstacle>{trueIsland()}, 1.5, 3.0);
  const geom::Aabb bounds{{-500, -500}, {500, 500}};
  const hunt::TargetSnapshot target{{-30, 0}, 0.0, {0, 0}};
  const auto plain = hunt::circlePoints(target, 4, 60.0);
  const auto moved = hunt::keepSlotsOffLand(plain, target.position_m, expanded, bounds, 12.0);
  ASSERT_EQ(moved.size(), plain.size());
  for (std::size_t i = 0; i < moved.size(); ++i) {
    EXPECT_TRUE(hunt::slotOnWater(moved[i].position_m, expanded, bounds)) << "slot " << i;
    if (hunt::slotOnWater(plain[i].position_m, expanded, bounds)) {
      EXPECT_EQ(moved[i].position_m, plain[i].position_m);
    }
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(geom::distance(moved[i].position_m, moved[j].position_m), 12.0);
  }
  EXPECT_NE(moved[0].position_m, plain[0].position_m) << "the slot ahead lay on the island";
  // Off the map counts as land too.
  const auto edge = hunt::keepSlotsOffLand({{{-520, 0}, {}}}, {-480, 0}, {}, bounds, 12.0);
  EXPECT_TRUE(bounds.contains(edge[0].position_m));
}

TEST(PaperCoordinator, NoSlotIsEverGivenInsideAnExpandedObstacle) {
  // A target running north along the island's shore and then stopping there; three USVs
  // about it. In every phase no slot lies inside the expanded island.
  hunt::PaperSettings settings;
  settings.bounds = {{-1000, -1000}, {1000, 1000}};
  settings.expanded_obstacles = geom::expandForPlanning(std::vector<geom::Obstacle>{trueIsland()}, 1.5, 3.0);
  settings.shore = {{trueIsland()}, 4.25};
  hunt::PaperCoordinator coordinator(settings, nullptr);
  std::vector<hunt::VesselSnapshot> vessels{{1, {-200, -100}}, {2, {-250, 50}}, {3, {-150, 200}}};
  std::set<hunt::Phase> phases;
  for (int i = 0; i < 1200; ++i) {
    const double t = i * 0.05;
    const Vec2 target = i < 200 ? Vec2{-5, -50 + 0.5 * i} : Vec2{-5, 50};
    const Vec2 velocity = i < 200 ? Vec2{0, 10} : Vec2{0, 0};
    // The USVs close in on the target (a crude follower: a tenth of the way each step).
    const auto out = coordinator.update(t, {target, geom::kPi / 2, velocity}, vessels);
    phases.insert(out.phase);
    for (const auto& a : out.assignments) {
      ASSERT_TRUE(onWater(a.point.position_m, settings.expanded_obstacles))
          << "t " << t << " phase " << hunt::toString(out.phase) << " slot at " << a.point.position_m.x << ", "
          << a.point.position_m.y;
      for (auto& v : vessels) {
        if (v.id == a.vessel_id) v.position_m += (a.point.position_m - v.position_m) * 0.1;
      }
    }
  }
  EXPECT_TRUE(phases.count(hunt::Phase::kCapture) || phases.count(hunt::Phase::kBlock))
      << "the hunt reached the capture circle";
}

namespace {
// A target fleeing east at 13 m/s from the origin; the boundary at x = 800 (61.5 s).
std::vector<hunt::PredictedPoint> eastAt13() {
  std::vector<hunt::PredictedPoint> path;
  for (double t = 0.0; t < 800.0 / 13.0; t += 0.5) path.push_back({t, {13.0 * t, 0.0}});
  return path;
}
const hunt::TargetSnapshot kFleeingEast{{0, 0}, 0.0, {13, 0}};
}  // namespace

TEST(Interception, BlocksWithTheVesselThatCanGetAheadAndChasesWithTheRest) {
  // Two USVs 250-300 m behind cannot catch a 13 m/s target before the boundary (closing at
  // 2 m/s); the third, 300 m off its path ahead, can be on it first.
  const std::vector<Vec2> vessels{{-300, 0}, {-250, 60}, {250, 300}};
  const auto plan = hunt::planInterception(vessels, kFleeingEast, eastAt13(), 800.0 / 13.0, 15.0, 36.0, 3.0);
  ASSERT_GT(plan.blockers, 0);
  ASSERT_EQ(plan.slots.size(), 3u);
  EXPECT_TRUE(plan.is_blocker[2]) << "the vessel ahead blocks";
  EXPECT_FALSE(plan.is_blocker[0]) << "the vessel straight behind chases";
  EXPECT_LT(plan.capture_s, 800.0 / 13.0);
  EXPECT_GE(plan.capture_s, plan.block_time_s);
  // Blockers' slots are still, on the water ahead of the target and reached in time.
  for (std::size_t i = 0; i < 3; ++i) {
    if (!plan.is_blocker[i]) {
      EXPECT_EQ(plan.slots[i].velocity_mps, kFleeingEast.velocity_mps);
      continue;
    }
    EXPECT_DOUBLE_EQ(geom::norm(plan.slots[i].velocity_mps), 0.0);
    EXPECT_GT(plan.slots[i].position_m.x, 0.0);
    EXPECT_LE(geom::distance(vessels[i], plan.slots[i].position_m) / 15.0 + 3.0, plan.block_time_s + 1e-9);
  }
  // The choice is by predicted capture time: no block at any sampled point is sooner, and
  // the chase cannot capture before the boundary at all.
  const auto chase_only = hunt::planInterception(vessels, kFleeingEast, {}, 800.0 / 13.0, 15.0, 36.0, 3.0);
  EXPECT_EQ(chase_only.blockers, 0);
  EXPECT_TRUE(std::isinf(chase_only.capture_s));
}

TEST(Interception, ChasesWhenTheChaseIsSooner) {
  // USVs already close about the target: the chase captures in seconds, no block is sooner.
  const std::vector<Vec2> vessels{{60, 40}, {60, -40}, {-30, 0}};
  const auto plan = hunt::planInterception(vessels, kFleeingEast, eastAt13(), 800.0 / 13.0, 15.0, 36.0, 3.0);
  EXPECT_EQ(plan.blockers, 0);
  EXPECT_LT(plan.capture_s, 30.0);
  for (const auto& s : plan.slots) EXPECT_NEAR(geom::distance(s.position_m, kFleeingEast.position_m), 36.0, 1e-9);
}

TEST(Interception, NoPlanWhenNobodyCanGetAheadOrCatchUp) {
  // All far behind: no block can be laid in time and the chase ends at the boundary.
  const std::vector<Vec2> vessels{{-400, 0}, {-450, 50}, {-450, -50}};
  const auto plan = hunt::planInterception(vessels, kFleeingEast, eastAt13(), 800.0 / 13.0, 15.0, 36.0, 3.0);
  EXPECT_EQ(plan.blockers, 0);
  EXPECT_TRUE(std::isinf(plan.capture_s));
}

TEST(PaperCoordinator, BehindTheTargetItInterceptsInsteadOfSkippingToTheCircle) {
  hunt::PaperSettings settings;
  settings.bounds = {{-800, -800}, {800, 800}};
  hunt::PaperCoordinator coordinator(settings, nullptr);
  const std::vector<hunt::VesselSnapshot> vessels{{1, {-300, 0}}, {2, {-250, 60}}, {3, {250, 300}}};
  hunt::CoordinatorOutput out;
  for (int i = 0; i < 10; ++i) out = coordinator.update(i * 0.05, {{0.65 * i, 0}, 0.0, {13, 0}}, vessels);
  EXPECT_EQ(out.phase, hunt::Phase::kPreForm) << "the U cannot be laid, but a block can";
  EXPECT_TRUE(coordinator.intercepting());
  ASSERT_EQ(out.assignments.size(), 3u);
  const auto& blocker = out.assignments[2];
  EXPECT_EQ(blocker.vessel_id, 3);
  EXPECT_DOUBLE_EQ(geom::norm(blocker.point.velocity_mps), 0.0);
  EXPECT_GT(blocker.point.position_m.x, 100.0) << "laid ahead on the target's path";
  EXPECT_LT(std::abs(blocker.point.position_m.y), 40.0);
}

TEST(WayOut, TheNearestExitIsTheNearestPointOfTheMapsEdge) {
  const geom::Aabb map{{-800, -800}, {800, 800}};
  auto expectExit = [&](Vec2 from, Vec2 expected) {
    const Vec2 exit = hunt::nearestExit(from, map);
    EXPECT_NEAR(exit.x, expected.x, 1e-9) << "from " << from.x << ", " << from.y;
    EXPECT_NEAR(exit.y, expected.y, 1e-9) << "from " << from.x << ", " << from.y;
  };
  expectExit({600, 100}, {800, 100});
  expectExit({-700, 0}, {-800, 0});
  expectExit({100, 650}, {100, 800});
  expectExit({-50, -790}, {-50, -800});
}

TEST(WayOut, AVesselHeadsOffTheRunWhereItIsFirstWithTheMargin) {
  // A 13 m/s target runs from the origin east to the exit at (800, 0); a 15 m/s USV 300 m
  // to its side, level with it, can be on the run first from x = 521 m on (Apollonius),
  // 3 s before the target from about 695 m on.
  const Vec2 usv{0, -300};
  const auto meet = hunt::interceptOnRun(usv, 15.0, {0, 0}, {800, 0}, 13.0, 3.0, 0.5);
  ASSERT_TRUE(meet);
  EXPECT_NEAR(meet->position_m.y, 0.0, 1e-9) << "on the run";
  EXPECT_NEAR(meet->position_m.x, 13.0 * meet->time_s, 1e-6) << "time_s is the target's time to the point";
  EXPECT_GT(meet->position_m.x, 650.0);
  EXPECT_LT(meet->position_m.x, 800.0);
  EXPECT_LE(geom::distance(usv, meet->position_m) / 15.0 + 3.0, meet->time_s + 1e-9) << "there with the margin";
  const Vec2 sample_before{meet->position_m.x - 13.0 * 0.5, 0.0};
  EXPECT_GT(geom::distance(usv, sample_before) / 15.0 + 3.0, meet->time_s - 0.5) << "and the earliest such point";
  const auto without_margin = hunt::interceptOnRun(usv, 15.0, {0, 0}, {800, 0}, 13.0, 0.0, 0.5);
  ASSERT_TRUE(without_margin);
  EXPECT_NEAR(without_margin->position_m.x, 521.0, 13.0 * 0.5);
  // Behind the target, or too far to the side, it never gets ahead before the exit.
  EXPECT_FALSE(hunt::interceptOnRun({-100, 0}, 15.0, {0, 0}, {800, 0}, 13.0, 3.0, 0.5));
  EXPECT_FALSE(hunt::interceptOnRun({0, -600}, 15.0, {0, 0}, {800, 0}, 13.0, 3.0, 0.5));
  EXPECT_FALSE(hunt::interceptOnRun(usv, 15.0, {0, 0}, {800, 0}, 0.0, 3.0, 0.5)) << "no run without speed";
}

// The target runs north at 13 m/s, 600 m from the east edge (its nearest way out, 46 s
// off) and far from the north edge; the USVs are far behind it: no U, no block, so a
// circle about the target after ten ticks (a fleeing target's the capture circle: behind
// it, the USVs close that sooner than they could form the wide one).
struct RunningNorthNearTheEastEdge {
  explicit RunningNorthNearTheEastEdge(bool target_flees)
      : settings(settingsFor(target_flees)), coordinator(settings, nullptr) {
    for (int i = 0; i < 10; ++i) {
      target = {0.0, 0.65 * i};
      out = coordinator.update(i * 0.05, {target, geom::kPi / 2, {0, 13}}, vessels);
    }
  }
  static hunt::PaperSettings settingsFor(bool target_flees) {
    hunt::PaperSettings s;
    s.bounds = {{-2000, -2000}, {600, 2000}};
    s.target_flees = target_flees;
    return s;
  }
  hunt::PaperSettings settings;
  hunt::PaperCoordinator coordinator;
  const std::vector<hunt::VesselSnapshot> vessels{{1, {60, -250}}, {2, {-60, -250}}, {3, {0, -300}}};
  hunt::CoordinatorOutput out;
  Vec2 target;
};

TEST(PaperCoordinator, TheRingClosesTheNearestExitAndItsUsvHeadsOffTheRunThere) {
  // The ring's first point is east, towards the exit, not north along the course; the USV
  // given it, not yet between the target and the exit, is sent still to the point of the
  // target's run east that it can reach first.
  RunningNorthNearTheEastEdge run(true);
  hunt::CoordinatorOutput& out = run.out;
  const Vec2& target = run.target;
  const hunt::PaperSettings& settings = run.settings;
  ASSERT_EQ(out.phase, hunt::Phase::kCapture);
  ASSERT_EQ(out.assignments.size(), 3u);
  int still = 0;
  for (const auto& a : out.assignments) {
    const Vec2 offset = a.point.position_m - target;
    if (geom::norm(a.point.velocity_mps) == 0.0) {
      ++still;
      EXPECT_NEAR(offset.y, 0.0, 1e-6) << "on the run east";
      EXPECT_GT(offset.x, 0.0);
      EXPECT_LT(a.point.position_m.x, 600.0);
      continue;
    }
    EXPECT_NEAR(geom::norm(offset), settings.capture_radius_m, 1e-6);
    const double from_exit = std::abs(geom::angleDifference(geom::headingOf(offset), 0.0));
    EXPECT_NEAR(from_exit, 2.0 * geom::kPi / 3.0, 1e-6) << "the ring's other points, 120 degrees from the exit";
  }
  EXPECT_EQ(still, 1) << "one USV heads off the way out";

  // Once that USV is between the target and the exit, close by, it holds the ring's point there.
  std::vector<hunt::VesselSnapshot> placed = run.vessels;
  for (const auto& a : out.assignments) {
    if (geom::norm(a.point.velocity_mps) > 0.0) continue;
    for (auto& v : placed) {
      if (v.id == a.vessel_id) v.position_m = target + Vec2{50, 5};
    }
  }
  out = run.coordinator.update(0.5, {target, geom::kPi / 2, {0, 13}}, placed);
  for (const auto& a : out.assignments) {
    EXPECT_GT(geom::norm(a.point.velocity_mps), 0.0) << "every point moves with the target";
  }
}

TEST(PaperCoordinator, ARouteTargetIsNotEscapingTheRingFollowsItsCourse) {
  // The same run, but a route target (not fleeing): the ring's first point lies north
  // along the course, and no USV is sent still to a run east.
  const RunningNorthNearTheEastEdge run(false);
  const hunt::CoordinatorOutput& out = run.out;
  const Vec2& target = run.target;
  ASSERT_EQ(out.phase, hunt::Phase::kEncircle);
  ASSERT_EQ(out.assignments.size(), 3u);
  bool one_ahead = false;
  for (const auto& a : out.assignments) {
    EXPECT_GT(geom::norm(a.point.velocity_mps), 0.0) << "every point moves with the target";
    const Vec2 offset = a.point.position_m - target;
    EXPECT_NEAR(geom::norm(offset), run.settings.encircle_radius_m, 1e-6);
    if (std::abs(geom::angleDifference(geom::headingOf(offset), geom::kPi / 2)) < 1e-6) one_ahead = true;
  }
  EXPECT_TRUE(one_ahead) << "the ring's first point lies ahead along the course";
}

TEST(PaperCoordinator, ATargetStoppedWithItsBowOnTheShoreIsNotBreakingOut) {
  // The target has stopped 5 m off the island, heading into it; the three USVs lie close on
  // its open (west) side. Seen from the target the USVs leave 300 degrees open on its
  // heading, but land closes those headings: no BLOCK (without the island: BLOCK).
  auto blocks = [](bool with_island) {
    hunt::PaperSettings settings;
    settings.bounds = {{-1000, -1000}, {1000, 1000}};
    if (with_island) {
      settings.expanded_obstacles = geom::expandForPlanning(std::vector<geom::Obstacle>{trueIsland()}, 1.5, 3.0);
      settings.shore = {{trueIsland()}, 4.25};
    }
    hunt::PaperCoordinator coordinator(settings, nullptr);
    const std::vector<hunt::VesselSnapshot> vessels{{1, {-35, 20}}, {2, {-35, -20}}, {3, {-40, 0}}};
    bool blocked = false;
    for (int i = 0; i < 100; ++i) {
      const auto out = coordinator.update(i * 0.05, {{5, 0}, 0.0, {0, 0}}, vessels);
      blocked = blocked || out.phase == hunt::Phase::kBlock;
    }
    return blocked;
  };
  EXPECT_FALSE(blocks(true));
  EXPECT_TRUE(blocks(false)) << "in open water the same ring is broken out of";
}

TEST(PaperCoordinator, TheWayOutUsvHoldsItsGroundWhileTheLastUsvCatchesUp) {
  // Four USVs; the target flees east at 10 m/s for the exit at (800, 0), 850 m (85 s) off.
  // Three USVs ride with it on the capture circle, one ahead between it and the exit, one
  // each side. The fourth is `lagger_m` behind and gains only 5 m/s on its point behind
  // the target: from 500 m it cannot be there before the target is out, from 150 m it
  // needs 20 s. The USV ahead, on a point that gives way at the target's speed, would only
  // escort the target away from it (to the edge, from 500 m). So it holds its ground on the
  // run: its point comes no nearer the exit than it is. With the fourth on its point, and
  // with a side point not held (the target could go round the USV ahead), every point moves
  // with the target.
  auto pointAhead = [](double lagger_m, double side_m) {
    hunt::PaperSettings settings;
    settings.bounds = {{-2000, -2000}, {800, 2000}};
    settings.encircle_radius_m = 60.0;
    settings.capture_radius_m = 49.0;
    hunt::PaperCoordinator coordinator(settings, nullptr);
    hunt::CoordinatorOutput out;
    Vec2 target, ahead;
    for (int i = 0; i < 30; ++i) {
      target = {-50.0 + 0.5 * i, 0.0};
      ahead = target + Vec2{45, 0};
      const std::vector<hunt::VesselSnapshot> vessels{
          {1, ahead}, {2, target + Vec2{0, 49}}, {3, target + Vec2{0, -side_m}}, {4, target + Vec2{-lagger_m, 0}}};
      out = coordinator.update(i * 0.05, {target, 0.0, {10, 0}}, vessels);
    }
    // From 150 m the wide ring can still form in time (the capture circle would not be sooner).
    EXPECT_EQ(out.phase, lagger_m == 150.0 ? hunt::Phase::kEncircle : hunt::Phase::kCapture)
        << "lagger " << lagger_m << " m, side " << side_m << " m";
    for (const auto& a : out.assignments) {
      if (a.vessel_id == 1) return std::make_pair(a.point, ahead);
    }
    ADD_FAILURE() << "USV 1 has no point";
    return std::make_pair(hunt::VirtualPoint{}, ahead);
  };
  for (const double lagger_m : {500.0, 150.0}) {
    const auto [held, held_usv] = pointAhead(lagger_m, 49.0);
    EXPECT_LE(held.position_m.x, held_usv.x + 1e-6) << lagger_m << " m: no nearer the exit than the USV is";
    EXPECT_GT(held.position_m.x, held_usv.x - 10.0) << lagger_m << " m: on the run at the USV's own distance";
    EXPECT_NEAR(held.position_m.y, 0.0, 1e-6) << lagger_m << " m: on the run";
    EXPECT_NEAR(held.velocity_mps.x, 0.0, 1e-9) << lagger_m << " m: gives no ground towards the exit";
  }

  for (const auto& [lagger_m, side_m] : {std::make_pair(60.0, 49.0), std::make_pair(500.0, 120.0)}) {
    const auto [ring, ring_usv] = pointAhead(lagger_m, side_m);
    EXPECT_NEAR(ring.velocity_mps.x, 10.0, 1e-9)
        << "lagger " << lagger_m << " m, side " << side_m << " m: the point moves with the target";
    EXPECT_GT(ring.position_m.x, ring_usv.x) << "its place on the capture circle, 49 m ahead";
  }
}
