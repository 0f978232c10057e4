// The Planner object: every status, and the properties of every path it returns, on
// hand-made maps and on the paper scenes (loaded with the scenario loader).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "usv/planner/bspline.hpp"
#include "usv/planner/planner.hpp"
#include "usv/planner/simplify.hpp"
#include "usv/planner/visibility_graph.hpp"
#include "usv/scenario/scenario.hpp"

using namespace usv::planner;
namespace geom = usv::geom;

namespace {

#ifndef USV_SOURCE_DIR
#define USV_SOURCE_DIR "."
#endif

geom::Obstacle box(const std::string& name, geom::Vec2 lo, geom::Vec2 hi, double inflation = 0.0) {
  return geom::Obstacle(name, geom::Polygon({lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}), inflation);
}

PlannerConfig smallConfig() {
  PlannerConfig c;
  c.resolution_m = 1.0;
  c.turning_radius_m = 10.0;
  c.smoothing_square_half_side_m = 5.0;
  c.budget_ms = 1000.0;
  return c;
}

// A 200 m square with an island in the middle, and a walled pen (closed ring) in a corner.
struct SmallMap {
  geom::Aabb bounds{{0, 0}, {200, 200}};
  std::vector<geom::Obstacle> truth{box("island", {80, 80}, {120, 120}), box("pen_s", {150, 150}, {195, 153}),
                                    box("pen_n", {150, 192}, {195, 195}), box("pen_w", {150, 150}, {153, 195}),
                                    box("pen_e", {192, 150}, {195, 195})};
  std::vector<geom::Obstacle> planning = geom::expandForPlanning(truth, 0.0, 2.0);
};

// Invariants of a found proposed path.
void expectValidPath(const PlanResult& r, const PlanRequest& q, const ClearanceOracle& planning) {
  ASSERT_EQ(r.status, PlanStatus::kFound) << r.message;
  const Path& c = r.curve;
  ASSERT_FALSE(c.empty());
  EXPECT_LT(geom::distance(c.pieces().front().start, q.start), 1e-9);
  EXPECT_LT(geom::distance(c.pieces().back().end(), q.goal), 1e-6);
  EXPECT_LT(c.maxPositionGap(), 1e-6) << "not continuous";
  EXPECT_LT(c.maxHeadingGap(), 1e-6) << "not G1";
  EXPECT_LE(c.maxCurvature(), 1.0 / r.metrics.turning_radius_m + 1e-12);
  EXPECT_TRUE(r.metrics.collision_free);
  EXPECT_TRUE(r.metrics.curvature_ok);
  EXPECT_GT(r.metrics.min_clearance_m, 0.0);
  if (q.start_heading_rad) {
    EXPECT_NEAR(geom::angleDifference(c.pieces().front().start_heading_rad, *q.start_heading_rad), 0.0, 1e-9);
  }
  // Samples: at most 0.5 m apart, arc length consistent, every one clear.
  const SampledPath& s = r.path;
  ASSERT_GE(s.size(), 2u);
  EXPECT_NEAR(s.length(), c.length(), 1e-6);
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_LE(geom::distance(s.points()[i - 1], s.points()[i]), 0.5 + 1e-9);
    EXPECT_GE(s.arcLengths()[i], s.arcLengths()[i - 1]);
  }
  for (const geom::Vec2& p : s.points()) EXPECT_GT(planning.distance(p), 0.0);
  // Not longer than the polyline it replaces unless clearance forced a detour at a corner.
  double poly = 0.0;
  for (std::size_t i = 1; i < r.polyline.size(); ++i) poly += geom::distance(r.polyline[i - 1], r.polyline[i]);
  bool all_fillets = !q.start_heading_rad;
  for (const CornerReport& k : r.corners) all_fillets = all_fillets && k.used == Construction::kFillet;
  if (all_fillets) {
    EXPECT_LE(c.length(), poly + 1e-9);
  }
}

}  // namespace

TEST(Planner, EveryStatus) {
  SmallMap m;
  Planner p(m.bounds, m.truth, m.planning, smallConfig());
  PlanRequest q;
  q.start = {20, 20};
  q.goal = {180, 20};
  EXPECT_EQ(p.plan(q).status, PlanStatus::kFound);

  q.start = {100, 100};  // inside the island
  PlanResult r = p.plan(q);
  EXPECT_EQ(r.status, PlanStatus::kStartBlocked);
  EXPECT_NE(r.message.find("start"), std::string::npos);
  q.start = {-5, 20};  // outside the map
  EXPECT_EQ(p.plan(q).status, PlanStatus::kStartBlocked);
  q.start = {20, 20};
  q.goal = {81, 100};  // inside the island's safety margin
  EXPECT_EQ(p.plan(q).status, PlanStatus::kGoalBlocked);
  q.goal = {172, 172};  // inside the pen: no way in
  r = p.plan(q);
  EXPECT_EQ(r.status, PlanStatus::kUnreachable);
  EXPECT_TRUE(r.path.empty());
  q.goal = {180, 20};
  q.budget_ms = 0.0;
  EXPECT_EQ(p.plan(q).status, PlanStatus::kBudgetExhausted);

  PlannerConfig tiny = smallConfig();
  tiny.max_expansions = 1;
  Planner p1(m.bounds, m.truth, m.planning, tiny);
  PlanRequest q1;
  q1.start = {20, 20};
  q1.goal = {180, 180 - 40};
  q1.goal = {20, 180};
  EXPECT_EQ(p1.plan(q1).status, PlanStatus::kBudgetExhausted);
}

TEST(Planner, SmoothingFailureIsReportedNeverAnInvalidPath) {
  // A corridor 3 m wide with a right-angle bend: found on the grid, but a turn of radius
  // 15 m needs at least R (1 - 1/sqrt(2)) = 4.4 m, so the planner must fail rather than
  // return a too-sharp or colliding path.
  const geom::Aabb bounds{{0, 0}, {120, 120}};
  const std::vector<geom::Obstacle> walls{box("a", {0, 0}, {120, 6}), box("b", {0, 9}, {56, 120}),
                                          box("c", {59, 9}, {120, 120})};
  PlannerConfig c = smallConfig();
  c.turning_radius_m = 15.0;
  Planner p(bounds, walls, walls, c);
  PlanRequest q;
  q.start = {5, 7.5};
  q.goal = {57.5, 115};
  const PlanResult r = p.plan(q);
  EXPECT_EQ(r.status, PlanStatus::kSmoothingFailed) << r.message;
  EXPECT_TRUE(r.curve.empty());
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(r.message.find("reproduce"), std::string::npos);  // a reproducible case is logged
}

TEST(Planner, PathPropertiesOnRandomQueriesWithHeadings) {
  SmallMap m;
  Planner p(m.bounds, m.truth, m.planning, smallConfig());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(5.0, 145.0);
  std::uniform_real_distribution<double> ang(-geom::kPi, geom::kPi);
  int found = 0;
  PlanResult r;
  for (int i = 0; i < 60; ++i) {
    PlanRequest q;
    q.start = {pos(rng), pos(rng)};
    q.goal = {pos(rng), pos(rng)};
    if (i % 2) q.start_heading_rad = ang(rng);
    p.plan(q, r);
    if (r.status == PlanStatus::kStartBlocked || r.status == PlanStatus::kGoalBlocked) continue;
    if (r.status == PlanStatus::kSmoothingFailed) continue;  // allowed, but must not return a path
    expectValidPath(r, q, p.planningClearance());
    ++found;
  }
  EXPECT_GE(found, 35);
}

TEST(Planner, TurningRadiusFollowsTheCommandedSpeed) {
  SmallMap m;
  PlannerConfig c = smallConfig();
  c.max_yaw_rate_radps = 0.5;
  Planner p(m.bounds, m.truth, m.planning, c);
  EXPECT_DOUBLE_EQ(p.turningRadius(std::nullopt), 10.0);
  EXPECT_DOUBLE_EQ(p.turningRadius(8.0), 16.0);  // u / r_max
  PlanRequest q;
  q.start = {20, 20};
  q.goal = {20, 180};
  q.start_heading_rad = 0.0;
  q.speed_mps = 8.0;
  const PlanResult r = p.plan(q);
  ASSERT_EQ(r.status, PlanStatus::kFound) << r.message;
  EXPECT_DOUBLE_EQ(r.metrics.turning_radius_m, 16.0);
  EXPECT_LE(r.curve.maxCurvature(), 1.0 / 16.0 + 1e-12);
}

TEST(Planner, BaselinesAreMeasuredTheSameWay) {
  SmallMap m;
  Planner p(m.bounds, m.truth, m.planning, smallConfig());
  PlanRequest q;
  q.start = {20, 100};
  q.goal = {180, 100};
  q.method = Method::kAStar;
  const PlanResult a = p.plan(q);
  ASSERT_EQ(a.status, PlanStatus::kFound);
  EXPECT_TRUE(a.metrics.collision_free);
  EXPECT_FALSE(a.metrics.curvature_ok);  // a grid path has corners
  EXPECT_TRUE(std::isinf(a.metrics.max_curvature));
  q.method = Method::kBSpline;
  const PlanResult b = p.plan(q);
  ASSERT_EQ(b.status, PlanStatus::kFound);
  EXPECT_LT(b.metrics.length_m, a.metrics.length_m);
  EXPECT_GT(b.metrics.max_curvature, 0.0);
  q.method = Method::kProposed;
  const PlanResult c = p.plan(q);
  ASSERT_EQ(c.status, PlanStatus::kFound);
  EXPECT_LT(c.metrics.length_m, a.metrics.length_m);
  EXPECT_LT(c.metrics.total_turning_deg, a.metrics.total_turning_deg);
}

TEST(Planner, BSplineNotesSayEveryProblem) {
  // Planning shapes = true shapes (no margin): a B-spline cutting the island's corners
  // enters both, and bends tighter than R; the note must say all of it (Issue 14, item 2).
  SmallMap m;
  const auto shapes = geom::expandForPlanning(m.truth, 0.0, 0.0);
  Planner p(m.bounds, shapes, shapes, smallConfig());
  int with_all_three = 0;
  for (double y : {60.0, 80.0, 100.0, 120.0, 140.0}) {
    PlanRequest q;
    q.start = {20, y};
    q.goal = {180, 200.0 - y};
    q.method = Method::kBSpline;
    const PlanResult r = p.plan(q);
    ASSERT_EQ(r.status, PlanStatus::kFound);
    const bool says_planning = r.message.find("planning (expanded) shape") != std::string::npos;
    const bool says_true = r.message.find("enters a true obstacle by up to") != std::string::npos;
    const bool says_curvature = r.message.find("curvature") != std::string::npos;
    EXPECT_EQ(says_planning, !r.metrics.collision_free) << r.message;
    EXPECT_EQ(says_true, !(r.metrics.min_clearance_true_m > 0.0)) << r.message;
    EXPECT_EQ(says_curvature, !r.metrics.curvature_ok) << r.message;
    with_all_three += says_planning && says_true && says_curvature;
  }
  EXPECT_GT(with_all_three, 0);
}

namespace {

// True when some forward motion of curvature at most 1/R leaves the start pose and stays
// clear of the planning shapes for `distance_m`: one of a fan of constant-curvature arcs.
bool forwardMotionPossible(const ClearanceOracle& planning, geom::Vec2 start, double heading, double radius,
                           double distance_m) {
  for (int k = -10; k <= 10; ++k) {
    const double curvature = k / (10.0 * radius);
    Path arc;
    arc.append(PathPiece{start, heading, distance_m, curvature});
    bool clear = true;
    const SampledPath samples = SampledPath::fromPath(arc, 0.25);
    for (const geom::Vec2& q : samples.points()) clear = clear && planning.distance(q) > 0.02;
    if (clear) return true;
  }
  return false;
}

}  // namespace

TEST(Planner, StartHeadingsFailOnlyWhereNoForwardMotionIsPossible) {
  // Issue 14, item 3: random starts with random headings on the paper scenes without the
  // Eq. 4 expansion (2 m margin): a start heading may make the query fail only when the
  // vessel cannot move forward from it at all.
  for (int scene : {1, 2}) {
    usv::scenario::Scenario s = usv::scenario::loadScenario(
        std::string(USV_SOURCE_DIR) + "/deploy/scenarios/paper_scene" + std::to_string(scene) + ".yaml");
    const auto shapes = geom::expandForPlanning(s.map.true_obstacles, 0.0, 2.0);
    PlannerConfig c = s.planner;
    c.max_yaw_rate_radps = s.vessel_limits.max_yaw_rate_radps;
    c.budget_ms = 1e6;
    Planner p(s.map.bounds, s.map.true_obstacles, shapes, c);
    std::mt19937 rng(scene == 1 ? 141u : 142u);
    std::uniform_real_distribution<double> pos(-440.0, 440.0);
    std::uniform_real_distribution<double> ang(-geom::kPi, geom::kPi);
    int found = 0;
    int failed = 0;
    PlanResult r;
    for (int i = 0; i < 150; ++i) {
      PlanRequest q;
      q.start = {pos(rng), pos(rng)};
      q.goal = {pos(rng), pos(rng)};
      q.start_heading_rad = ang(rng);
      q.speed_mps = s.cruise_speed_mps;
      p.plan(q, r);
      if (r.status == PlanStatus::kStartBlocked || r.status == PlanStatus::kGoalBlocked) continue;
      if (r.status == PlanStatus::kFound) {
        expectValidPath(r, q, p.planningClearance());
        ++found;
        continue;
      }
      ++failed;
      EXPECT_FALSE(forwardMotionPossible(p.planningClearance(), q.start, *q.start_heading_rad,
                                         r.metrics.turning_radius_m, r.metrics.turning_radius_m))
          << "scene " << scene << ": " << toString(r.status) << ": " << r.message;
    }
    EXPECT_GT(found, 100);
  }
}

TEST(Planner, StartManoeuvreLeavesAChannelBeforeTurning) {
  // Heading north in a channel narrower than the turning circle, goal behind: no turn is
  // possible at the start, so the path first runs out of the channel, turns in open water
  // and comes back round the wall (what turning at the start alone could not find).
  const geom::Aabb bounds{{0, 0}, {200, 200}};
  const std::vector<geom::Obstacle> truth{box("west", {90, 60}, {95, 100}), box("east", {107, 60}, {112, 100})};
  const auto planning = geom::expandForPlanning(truth, 0.0, 2.0);
  PlannerConfig c = smallConfig();
  c.turning_radius_m = 15.0;
  Planner p(bounds, truth, planning, c);
  PlanRequest q;
  q.start = {101, 70};
  q.start_heading_rad = 0.5 * geom::kPi;
  q.goal = {101, 40};
  const PlanResult r = p.plan(q);
  expectValidPath(r, q, p.planningClearance());
  EXPECT_NE(r.message.find("start manoeuvre"), std::string::npos) << r.message;
  EXPECT_GT(r.metrics.length_m, 2.0 * 30.0 + 30.0);  // out of the channel, round the wall
  // The same channel closed at its north end: no forward motion, a clear failure.
  std::vector<geom::Obstacle> closed = truth;
  closed.push_back(box("north", {90, 100}, {112, 105}));
  const auto closed_planning = geom::expandForPlanning(closed, 0.0, 2.0);
  Planner pc(bounds, closed, closed_planning, c);
  const PlanResult rc = pc.plan(q);
  EXPECT_EQ(rc.status, PlanStatus::kSmoothingFailed);
  EXPECT_TRUE(rc.path.empty());
  EXPECT_NE(rc.message.find("start manoeuvre"), std::string::npos) << rc.message;
}

TEST(Planner, Issue14StartHeadingQueryIsPlanned) {
  // The query of issue 14 (item 3): no expansion, 2 m margin, R = 15 m.
  for (int scene : {1, 2}) {
    usv::scenario::Scenario s = usv::scenario::loadScenario(
        std::string(USV_SOURCE_DIR) + "/deploy/scenarios/paper_scene" + std::to_string(scene) + ".yaml");
    const auto shapes = geom::expandForPlanning(s.map.true_obstacles, 0.0, 2.0);
    PlannerConfig c = s.planner;
    c.budget_ms = 1e6;
    Planner p(s.map.bounds, s.map.true_obstacles, shapes, c);
    PlanRequest q;
    q.start = {196.3, -101.38};
    q.start_heading_rad = -98.4 * geom::kPi / 180.0;
    q.goal = {-63.35, 21.39};
    q.speed_mps = 15.0;
    const PlanResult r = p.plan(q);
    EXPECT_DOUBLE_EQ(r.metrics.turning_radius_m, 15.0);
    expectValidPath(r, q, p.planningClearance());
  }
}

TEST(Planner, BudgetIsNeverExceededByMoreThanOneStep) {
  // Issue 14, item 4, on a clock that advances 1 ms at every reading: the planner reads it
  // at every search expansion and between stages, so once a reading reaches the deadline
  // the query ends within a few readings (the stage's own time and the total), whichever
  // stage it was in, and the metrics say the budget was hit and where.
  SmallMap m;
  double clock = 0.0;
  double deadline = 0.0;
  int readings_after_deadline = 0;
  PlannerOptions o;
  o.now_ms = [&] {
    clock += 1.0;
    if (clock > deadline) ++readings_after_deadline;  // this reading is at or past it
    return clock;
  };
  Planner p(m.bounds, m.truth, m.planning, smallConfig(), o);
  std::set<PlanStage> stages;
  int found = 0;
  for (const double heading : {0.25 * geom::kPi, -0.75 * geom::kPi}) {
    for (int budget = 1; budget <= 60; ++budget) {  // a whole plan takes about 25 readings
      PlanRequest q;
      q.start = {30, 20};
      q.start_heading_rad = heading;
      q.goal = {130, 185};
      q.budget_ms = budget;
      deadline = clock + 1.0 + budget;  // the first reading is the query's start, t0
      readings_after_deadline = 0;
      const PlanResult r = p.plan(q);
      EXPECT_DOUBLE_EQ(r.metrics.budget_ms, budget);
      if (r.metrics.budget_hit) {
        stages.insert(r.metrics.budget_stage);
        // The reading that found the deadline passed, then the stage time and the total.
        EXPECT_LE(readings_after_deadline, 3) << "budget " << budget << " stage " << toString(r.metrics.budget_stage);
        EXPECT_LE(r.metrics.time.total_ms, budget + 3.0);
        if (r.status != PlanStatus::kFound) {
          EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted) << r.message;
          EXPECT_NE(r.message.find("budget"), std::string::npos) << r.message;
        }
      } else {
        // Checked after the validation: only the sampling and the total reading follow.
        EXPECT_LE(r.metrics.time.total_ms, budget + 2.0);
        EXPECT_NE(r.status, PlanStatus::kBudgetExhausted);
      }
      found += r.ok();
    }
  }
  EXPECT_GT(found, 0);
  // The sweep ends queries in the search and in later stages.
  EXPECT_TRUE(stages.count(PlanStage::kSearch));
  EXPECT_GE(stages.size(), 3u);
}

TEST(Planner, RepeatedQueriesAgree) {
  SmallMap m;
  Planner p(m.bounds, m.truth, m.planning, smallConfig());
  PlanRequest q;
  q.start = {10, 190};
  q.goal = {190, 10};
  PlanResult first = p.plan(q);
  PlanResult again;
  for (int i = 0; i < 20; ++i) {
    p.plan(q, again);
    ASSERT_EQ(again.status, PlanStatus::kFound);
    EXPECT_EQ(again.path.size(), first.path.size());
    EXPECT_DOUBLE_EQ(again.metrics.length_m, first.metrics.length_m);
  }
}

class PaperScene : public ::testing::TestWithParam<int> {};

TEST_P(PaperScene, Table3QueriesGiveValidNearShortestPaths) {
  const std::string file =
      std::string(USV_SOURCE_DIR) + "/deploy/scenarios/paper_scene" + std::to_string(GetParam()) + ".yaml";
  const usv::scenario::Scenario s = usv::scenario::loadScenario(file);
  PlannerConfig c = s.planner;
  c.max_yaw_rate_radps = s.vessel_limits.max_yaw_rate_radps;
  Planner p(s.map.bounds, s.map.true_obstacles, s.map.planning_obstacles, c);
  const VisibilityGraph graph(s.map.planning_obstacles, s.map.bounds);
  std::vector<std::pair<geom::Vec2, geom::Vec2>> queries;
  if (GetParam() == 1) {
    queries = {{{-55, -284}, {291, -49}}};
  } else {
    queries = {
        {{181, -419}, {-84, 103}}, {{-94, -27}, {347, -451}}, {{400, 400}, {-400, -400}}, {{400, -400}, {-400, 400}}};
  }
  for (const auto& [a, b] : queries) {
    PlanRequest q;
    q.start = a;
    q.goal = b;
    q.speed_mps = s.cruise_speed_mps;
    const PlanResult r = p.plan(q);
    expectValidPath(r, q, p.planningClearance());
    // Within a few percent of the Euclidean lower bound (the benchmark measures it exactly).
    const VisibilityGraph::Result lb = graph.shortestPath(a, b);
    ASSERT_TRUE(lb.found);
    EXPECT_GE(r.metrics.length_m, lb.length_m - 1e-6);
    EXPECT_LE(r.metrics.length_m, 1.05 * lb.length_m);
    // The start and goal, and the whole path, are in free water of the true map too.
    EXPECT_GT(r.metrics.min_clearance_true_m, 0.0);
    // With a start heading (the reverse of the first leg) the path still exists and is valid.
    q.start_heading_rad = geom::headingOf(r.polyline[1] - r.polyline[0]) + geom::kPi;
    expectValidPath(p.plan(q), q, p.planningClearance());
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PaperScene, ::testing::Values(1, 2));

TEST(Simplify, DivideAndConquerKeepsOnlyTurningPointsWithLineOfSight) {
  const std::vector<geom::Obstacle> obstacles{box("wall", {10, -50}, {20, 50})};
  const ExactClearance oracle(obstacles);
  // A grid-like path around the wall's south end: down, east, up.
  std::vector<geom::Vec2> nodes;
  for (int y = 0; y >= -55; --y) nodes.push_back({5.0, static_cast<double>(y)});
  for (int x = 6; x <= 25; ++x) nodes.push_back({static_cast<double>(x), -55.0});
  for (int y = -54; y <= 0; ++y) nodes.push_back({25.0, static_cast<double>(y)});
  SimplifyStats stats;
  const std::vector<geom::Vec2> out = simplifyPath(nodes, oracle, 0.0, &stats);
  // Kept nodes are grid nodes: the bottom needs three of them (the taut path would bend at
  // the wall's two corners, which are not grid nodes).
  ASSERT_GE(out.size(), 3u);
  EXPECT_LE(out.size(), 5u);
  EXPECT_EQ(out.front(), nodes.front());
  EXPECT_EQ(out.back(), nodes.back());
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_TRUE(oracle.segmentClear({out[i - 1], out[i]}, 0.0));
  // Far fewer checks than testing all pairs of nodes.
  EXPECT_LT(stats.line_of_sight_checks, nodes.size() * 2);
  // The refinement only shortens and keeps every leg clear.
  std::vector<geom::Vec2> taut = out;
  tautenPath(taut, oracle, 0.0, 4);
  double before = 0.0;
  double after = 0.0;
  for (std::size_t i = 1; i < out.size(); ++i) before += geom::distance(out[i - 1], out[i]);
  for (std::size_t i = 1; i < taut.size(); ++i) {
    after += geom::distance(taut[i - 1], taut[i]);
    EXPECT_TRUE(oracle.segmentClear({taut[i - 1], taut[i]}, 0.0));
  }
  EXPECT_LE(after, before + 1e-9);
  // Around the wall's corners (10, -50) and (20, -50) the taut path is 2 hypot(5, 50) + 10;
  // the refinement is a relaxation, so only close to it on a hairpin like this one.
  const double taut_length = 2.0 * std::hypot(5.0, 50.0) + 10.0;
  EXPECT_GE(after, taut_length - 1e-6);
  EXPECT_LE(after, 1.02 * taut_length);
  EXPECT_LT(after, before - 5.0);
}

TEST(VisibilityGraph, ShortestPathAroundASquareIsExact) {
  // Square core 20 x 20 at the origin inflated by 2: going from (-30, 0) to (30, 0) around it.
  const std::vector<geom::Obstacle> o{box("sq", {-10, -10}, {10, 10}, 2.0)};
  const VisibilityGraph g(o, {{-50, -50}, {50, 50}}, 0.001);
  const VisibilityGraph::Result r = g.shortestPath({-30, 0}, {30, 0});
  ASSERT_TRUE(r.found);
  // Tangents from (+-30, 0) to the rounded corner circles (radius 2 about (+-10, +-10)), the
  // top edge, and the arcs between.
  const double d = std::hypot(20.0, 10.0);
  const double tangent = std::sqrt(d * d - 4.0);
  const double phi = std::atan2(10.0, 20.0) + std::asin(2.0 / d);  // heading change at each corner
  const double exact = 2.0 * tangent + 20.0 + 2.0 * 2.0 * phi;
  EXPECT_LE(r.length_m, exact + 1e-9);
  EXPECT_NEAR(r.length_m, exact, 0.01);
  EXPECT_FALSE(g.shortestPath({0, 0}, {30, 0}).found);  // start inside
}

TEST(VisibilityGraph, ZeroMarginPolygonsAreNotCrossedAlongTheirDiagonals) {
  // Without inflation a polygon's triangles only share their diagonals; the bound must
  // still go around the polygon (Issue 14: 652.06 m reported for a 661.53 m optimum).
  const std::vector<geom::Obstacle> square{box("sq", {-10, -10}, {10, 10})};
  const VisibilityGraph gs(square, {{-50, -50}, {50, 50}});
  // Corner to corner across either diagonal: around one corner, 2 sqrt(30^2 + 10^2).
  for (const auto& [a, b] : {std::pair<geom::Vec2, geom::Vec2>{{-20, -20}, {20, 20}}, {{20, -20}, {-20, 20}}}) {
    const VisibilityGraph::Result r = gs.shortestPath(a, b);
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.length_m, 2.0 * std::sqrt(1000.0), 1e-9);
  }
  EXPECT_FALSE(gs.visible({-10, -10}, {10, 10}));        // the diagonal, vertex to vertex
  EXPECT_TRUE(gs.visible({-10, -10}, {10, -10}));        // an edge
  EXPECT_FALSE(gs.shortestPath({1, 1}, {30, 0}).found);  // start on the inside of a diagonal
  // An L: the straight line runs through its inner corner (5, 5); the optimum goes round
  // an arm's end, 2 sqrt(5^2 + 25^2).
  const std::vector<geom::Obstacle> ell{
      geom::Obstacle("L", geom::Polygon({{0, 0}, {20, 0}, {20, 5}, {5, 5}, {5, 20}, {0, 20}}))};
  const VisibilityGraph gl(ell, {{-50, -50}, {50, 50}});
  const VisibilityGraph::Result r = gl.shortestPath({25, 25}, {-5, -5});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length_m, 2.0 * std::sqrt(650.0), 1e-9);
  // Along the boundary is allowed: from outside the notch corner to the arm's end.
  EXPECT_TRUE(gl.visible({5, 5}, {20, 5}));
  EXPECT_FALSE(gl.visible({0, 0}, {5, 5}));
}

TEST(VisibilityGraph, ZeroMarginSceneBoundIsBelowEveryPlannedPath) {
  // paper_scene1 with no expansion and no margin: the planner's paths keep out of the
  // true shapes, so none may be shorter than the bound.
  usv::scenario::Scenario s =
      usv::scenario::loadScenario(std::string(USV_SOURCE_DIR) + "/deploy/scenarios/paper_scene1.yaml");
  const auto shapes = geom::expandForPlanning(s.map.true_obstacles, 0.0, 0.0);
  PlannerConfig c = s.planner;
  c.method = Method::kAStar;
  Planner p(s.map.bounds, shapes, shapes, c);
  const VisibilityGraph graph(shapes, s.map.bounds);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-440.0, 440.0);
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    PlanRequest q;
    q.start = {u(rng), u(rng)};
    q.goal = {u(rng), u(rng)};
    const PlanResult r = p.plan(q);
    if (!r.ok()) continue;
    const VisibilityGraph::Result lb = graph.shortestPath(q.start, q.goal);
    ASSERT_TRUE(lb.found);
    EXPECT_LE(lb.length_m, r.metrics.length_m + 1e-6);
    // The grid path (8-connected, then shortcut) is within a few percent of the optimum.
    EXPECT_GE(lb.length_m, r.metrics.length_m / 1.1);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(BSpline, ClampedThroughEndsAndExactOnALine) {
  const BSplineCurve line = bsplineThrough({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}, 0.5);
  EXPECT_NEAR(line.samples.length(), 4.0, 1e-9);
  EXPECT_NEAR(line.max_curvature, 0.0, 1e-12);
  const BSplineCurve bend = bsplineThrough({{0, 0}, {10, 0}, {10, 10}, {20, 10}}, 0.5);
  EXPECT_EQ(bend.samples.points().front(), (geom::Vec2{0, 0}));
  EXPECT_LT(geom::distance(bend.samples.points().back(), {20, 10}), 1e-9);
  EXPECT_GT(bend.max_curvature, 0.0);
  for (std::size_t i = 1; i < bend.samples.size(); ++i) {
    EXPECT_LE(geom::distance(bend.samples.points()[i - 1], bend.samples.points()[i]), 0.5 + 1e-9);
  }
}

TEST(SampledPath, QueriesAlongTheArcLength) {
  Path path;
  path.append(PathPiece{{0, 0}, 0.0, 10.0, 0.0});
  path.append(PathPiece{{10, 0}, 0.0, 5.0 * geom::kPi, 0.2});  // half circle of radius 5
  const SampledPath s = SampledPath::fromPath(path, 0.5);
  EXPECT_NEAR(s.length(), 10.0 + 5.0 * geom::kPi, 1e-9);
  EXPECT_LT(geom::distance(s.pointAt(5.0), {5, 0}), 1e-9);
  EXPECT_LT(geom::distance(s.points().back(), {10, 10}), 1e-9);
  EXPECT_NEAR(s.project({5, -3}), 5.0, 1e-9);
  EXPECT_NEAR(s.headingAt(10.0 + 5.0 * geom::kPi), geom::kPi, 1e-6);
}
