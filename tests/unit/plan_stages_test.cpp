// The stages of Planner::plan (plan_stages.hpp), one at a time on small hand-made maps:
// what each returns on success and on each of its failures.
#include <gtest/gtest.h>

#include <memory>

#include "usv/planner/plan_stages.hpp"

using namespace usv::planner;
namespace geom = usv::geom;

namespace {

geom::Obstacle box(const std::string& name, geom::Vec2 lo, geom::Vec2 hi) {
  return geom::Obstacle(name, geom::Polygon({lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}), 0.0);
}

// A 100 m square with an island in the middle and a closed pen in the north-east corner;
// the world the stages read, built as the Planner builds it (exact geometry only), and a
// clock the test sets by hand.
struct Stages {
  explicit Stages(std::vector<geom::Obstacle> obstacles = {box("island", {40, 40}, {60, 60}),
                                                           box("pen_s", {75, 75}, {98, 77}),
                                                           box("pen_n", {75, 96}, {98, 98}),
                                                           box("pen_w", {75, 75}, {77, 98}),
                                                           box("pen_e", {96, 75}, {98, 98})},
                  geom::Aabb map = {{0, 0}, {100, 100}}, double margin_m = 1.0)
      : bounds(map),
        truth(std::move(obstacles)),
        planning(geom::expandForPlanning(truth, 0.0, margin_m)),
        grid(OccupancyGrid::rasterise(bounds, planning, 1.0)),
        search(grid),
        planning_exact(planning),
        true_exact(truth) {
    config.turning_radius_m = 8.0;
    config.smoothing_square_half_side_m = 4.0;
    config.budget_ms = 100.0;
  }
  PlanningWorld world() {
    return PlanningWorld{bounds, grid, search, scratch, planning_exact, planning_exact, true_exact, truth, config};
  }
  // A query at clock time 0 with the config's budget.
  PlanQuery query(const PlanRequest& request) {
    clock = std::make_unique<QueryClock>(now_ms, request.budget_ms.value_or(config.budget_ms));
    clock->startLap();
    return PlanQuery{request, config.turning_radius_m, config.clearance_m + 0.01, *clock};
  }

  geom::Aabb bounds;
  std::vector<geom::Obstacle> truth;
  std::vector<geom::Obstacle> planning;
  OccupancyGrid grid;
  GridSearch search;
  SearchResult scratch;
  ExactClearance planning_exact;
  ExactClearance true_exact;
  PlannerConfig config;
  double time_ms = 0.0;
  std::function<double()> now_ms = [this] { return time_ms; };
  std::unique_ptr<QueryClock> clock;
};

PlanRequest request(geom::Vec2 start, geom::Vec2 goal) {
  PlanRequest r;
  r.start = start;
  r.goal = goal;
  return r;
}

TEST(PlanStages, CheckEndpoints) {
  Stages s;
  const PlanRequest ok = request({10, 10}, {90, 20});
  const EndpointCells ends = checkEndpoints(s.world(), s.query(ok));
  ASSERT_TRUE(ends.ok());
  EXPECT_EQ(ends.start.x, 10);
  EXPECT_EQ(ends.start.y, 10);
  EXPECT_TRUE(s.grid.isFree(ends.goal));

  const PlanRequest outside = request({-5, 10}, {90, 20});
  const EndpointCells o = checkEndpoints(s.world(), s.query(outside));
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.failure->status, PlanStatus::kStartBlocked);
  EXPECT_NE(o.failure->message.find("outside the map"), std::string::npos) << o.failure->message;

  const PlanRequest in_island = request({10, 10}, {50, 50});
  const EndpointCells g = checkEndpoints(s.world(), s.query(in_island));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.failure->status, PlanStatus::kGoalBlocked);
  EXPECT_NE(g.failure->message.find("inside a planning"), std::string::npos) << g.failure->message;

  // Both blocked: the start is reported.
  const EndpointCells both = checkEndpoints(s.world(), s.query(request({50, 50}, {50, 51})));
  ASSERT_FALSE(both.ok());
  EXPECT_EQ(both.failure->status, PlanStatus::kStartBlocked);
}

TEST(PlanStages, SearchGridPath) {
  Stages s;
  const PlanRequest r = request({10, 10}, {90, 20});
  const PlanQuery q = s.query(r);
  const EndpointCells ends = checkEndpoints(s.world(), q);
  ASSERT_TRUE(ends.ok());
  const GridPath path = searchGridPath(s.world(), q, ends);
  ASSERT_TRUE(path.ok()) << path.failure->message;
  ASSERT_EQ(path.points.size(), path.cells + 2);
  EXPECT_EQ(path.points.front(), r.start);
  EXPECT_EQ(path.points.back(), r.goal);
  EXPECT_GT(path.nodes_expanded, 0u);
  EXPECT_FALSE(s.clock->hit());

  // Inside the closed pen: no grid path, and the expansions are still counted.
  const PlanRequest pen = request({10, 10}, {86, 86});
  const PlanQuery qp = s.query(pen);
  const EndpointCells pen_ends = checkEndpoints(s.world(), qp);
  ASSERT_TRUE(pen_ends.ok());
  const GridPath none = searchGridPath(s.world(), qp, pen_ends);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.failure->status, PlanStatus::kUnreachable);
  EXPECT_GT(none.nodes_expanded, 0u);
  EXPECT_TRUE(none.points.empty());

  // No time at all: ended before the search, in stage "start".
  PlanRequest zero = r;
  zero.budget_ms = 0.0;
  const PlanQuery qz = s.query(zero);
  const GridPath z = searchGridPath(s.world(), qz, ends);
  ASSERT_FALSE(z.ok());
  EXPECT_EQ(z.failure->status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(z.failure->message, "zero time budget");
  EXPECT_EQ(s.clock->hitStage(), PlanStage::kStart);

  // The deadline passed while searching: the search stops, stage "search".
  const PlanQuery qd = s.query(r);
  s.time_ms = 1000.0;
  const GridPath late = searchGridPath(s.world(), qd, ends);
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.failure->status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(s.clock->hitStage(), PlanStage::kSearch);
  EXPECT_NE(late.failure->message.find("hit in stage search"), std::string::npos) << late.failure->message;
}

// The grid path of a query round the island, at clock time 0.
struct Searched {
  explicit Searched(Stages& s, PlanRequest r) : request(std::move(r)), query(s.query(request)) {
    ends = checkEndpoints(s.world(), query);
    path = searchGridPath(s.world(), query, ends);
  }
  PlanRequest request;
  PlanQuery query;
  EndpointCells ends;
  GridPath path;
};

TEST(PlanStages, SimplifyGridPath) {
  Stages s;
  Searched q(s, request({10, 50}, {90, 50}));
  ASSERT_TRUE(q.path.ok());
  const SimplifiedPath simplified = simplifyGridPath(s.world(), q.query, q.path);
  ASSERT_TRUE(simplified.ok()) << simplified.failure->message;
  ASSERT_GE(simplified.polyline.size(), 3u);  // it must turn round the island
  EXPECT_LT(simplified.polyline.size(), q.path.points.size());
  EXPECT_EQ(simplified.polyline.front(), q.request.start);
  EXPECT_EQ(simplified.polyline.back(), q.request.goal);
  EXPECT_GT(simplified.line_of_sight_checks, 0u);
  for (std::size_t i = 1; i < simplified.polyline.size(); ++i) {
    EXPECT_TRUE(s.planning_exact.segmentClear({simplified.polyline[i - 1], simplified.polyline[i]}, 0.0));
  }

  // Deadline passed by the end of the stage: the polyline is there but the query ends.
  Searched late(s, request({10, 50}, {90, 50}));
  s.time_ms = 1000.0;
  const SimplifiedPath over = simplifyGridPath(s.world(), late.query, late.path);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.failure->status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(s.clock->hitStage(), PlanStage::kSimplify);
  EXPECT_FALSE(over.polyline.empty());
}

TEST(PlanStages, SmoothPolyline) {
  Stages s;
  Searched q(s, request({10, 50}, {90, 50}));
  SimplifiedPath simplified = simplifyGridPath(s.world(), q.query, q.path);
  ASSERT_TRUE(simplified.ok());
  const SmoothedPath smoothed = smoothPolyline(s.world(), q.query, q.ends, q.path, simplified);
  ASSERT_TRUE(smoothed.ok()) << smoothed.failure->message;
  ASSERT_FALSE(smoothed.curve.empty());
  EXPECT_LT(geom::distance(smoothed.curve.pieces().front().start, q.request.start), 1e-9);
  EXPECT_LT(geom::distance(smoothed.curve.pieces().back().end(), q.request.goal), 1e-6);
  EXPECT_LE(smoothed.curve.maxCurvature(), 1.0 / s.config.turning_radius_m + 1e-12);
  EXPECT_EQ(smoothed.corners.size(), smoothed.polyline.size() - 2);
  EXPECT_TRUE(smoothed.fallback_note.empty());

  // Deadline passed: the smoother stops, stage "smooth", no curve.
  Searched late(s, request({10, 50}, {90, 50}));
  SimplifiedPath late_simplified = simplifyGridPath(s.world(), late.query, late.path);
  ASSERT_TRUE(late_simplified.ok());
  s.time_ms = 1000.0;
  const SmoothedPath over = smoothPolyline(s.world(), late.query, late.ends, late.path, late_simplified);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.failure->status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(s.clock->hitStage(), PlanStage::kSmooth);
  EXPECT_TRUE(over.curve.empty());
  EXPECT_TRUE(over.corners.empty());

  // A corridor 3 m wide with a right-angle bend: a grid path, but no turn of radius 15 m
  // fits, after the denser retries too.
  Stages bend({box("a", {0, 0}, {120, 6}), box("b", {0, 9}, {56, 120}), box("c", {59, 9}, {120, 120})},
              {{0, 0}, {120, 120}}, 0.0);  // no margin: the corridor stays 3 m wide
  bend.config.turning_radius_m = 15.0;
  Searched b(bend, request({5, 7.5}, {57.5, 115}));
  ASSERT_TRUE(b.path.ok());
  const SimplifiedPath bent = simplifyGridPath(bend.world(), b.query, b.path);
  ASSERT_TRUE(bent.ok());
  const SmoothedPath failed = smoothPolyline(bend.world(), b.query, b.ends, b.path, bent);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.failure->status, PlanStatus::kSmoothingFailed);
  EXPECT_NE(failed.failure->message.find("[reproduce: start (5, 7.5)"), std::string::npos) << failed.failure->message;
  EXPECT_TRUE(failed.curve.empty());
  EXPECT_TRUE(failed.used_fallback);  // the denser retries were tried
  EXPECT_FALSE(bend.clock->hit());
}

TEST(PlanStages, ValidateCurve) {
  Stages s;
  Searched q(s, request({10, 50}, {90, 50}));
  const SmoothedPath smoothed =
      smoothPolyline(s.world(), q.query, q.ends, q.path, simplifyGridPath(s.world(), q.query, q.path));
  ASSERT_TRUE(smoothed.ok());
  const ValidatedPath valid = validateCurve(s.world(), q.query, smoothed.curve);
  ASSERT_TRUE(valid.ok()) << valid.failure->message;
  EXPECT_EQ(valid.curve.pieces().size(), smoothed.curve.pieces().size());
  EXPECT_DOUBLE_EQ(valid.curve.length(), smoothed.curve.length());

  // Straight through the island.
  Path through;
  through.append(PathPiece{{10, 50}, 0.0, 80.0, 0.0});
  const ValidatedPath hit = validateCurve(s.world(), q.query, through);
  ASSERT_FALSE(hit.ok());
  EXPECT_EQ(hit.failure->status, PlanStatus::kSmoothingFailed);
  EXPECT_NE(hit.failure->message.find("within"), std::string::npos) << hit.failure->message;
  EXPECT_TRUE(hit.curve.empty());

  // An arc of radius 4 m, sharper than R = 8 m, in open water.
  Path sharp;
  sharp.append(PathPiece{{10, 10}, 0.0, 3.0, 0.25});
  const ValidatedPath tight = validateCurve(s.world(), q.query, sharp);
  ASSERT_FALSE(tight.ok());
  EXPECT_NE(tight.failure->message.find("curvature"), std::string::npos) << tight.failure->message;

  // Two pieces that do not join.
  Path gap;
  gap.append(PathPiece{{10, 10}, 0.0, 5.0, 0.0});
  gap.append(PathPiece{{16, 10}, 0.0, 5.0, 0.0});
  const ValidatedPath broken = validateCurve(s.world(), q.query, gap);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.failure->message.find("gap"), std::string::npos) << broken.failure->message;

  // A valid curve checked past the deadline is still returned; the clock notes the stage.
  Searched late(s, request({10, 50}, {90, 50}));
  s.time_ms = 1000.0;
  const ValidatedPath past = validateCurve(s.world(), late.query, smoothed.curve);
  EXPECT_TRUE(past.ok());
  EXPECT_EQ(s.clock->hitStage(), PlanStage::kValidate);
}

TEST(PlanStages, SampleCurveAndBaselines) {
  Stages s;
  Searched q(s, request({10, 50}, {90, 50}));
  const SmoothedPath smoothed =
      smoothPolyline(s.world(), q.query, q.ends, q.path, simplifyGridPath(s.world(), q.query, q.path));
  ASSERT_TRUE(smoothed.ok());
  const SampledOutput sampled = sampleCurve(s.world(), q.query, smoothed.curve);
  ASSERT_TRUE(sampled.ok());
  const SampledPath& p = sampled.path;
  ASSERT_GE(p.size(), 2u);
  EXPECT_LT(geom::distance(p.points().front(), q.request.start), 1e-9);
  EXPECT_LT(geom::distance(p.points().back(), q.request.goal), 1e-6);
  EXPECT_NEAR(p.length(), smoothed.curve.length(), 1e-6);
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_LE(geom::distance(p.points()[i - 1], p.points()[i]), s.config.sample_spacing_m + 1e-9);
  }

  // kAStar: the grid path's corners; kBSpline: a spline through them, sharper than 1/R
  // round the island, which its note says.
  const SampledOutput grid = gridPathAsPolyline(s.world(), q.query, q.path);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid.polyline.front(), q.request.start);
  EXPECT_EQ(grid.polyline.back(), q.request.goal);
  EXPECT_LE(grid.polyline.size(), q.path.points.size());
  const SampledOutput spline = bsplineOfGridPath(s.world(), q.query, q.path);
  ASSERT_TRUE(spline.ok());
  EXPECT_GT(spline.max_curvature, 1.0 / s.config.turning_radius_m);
  EXPECT_NE(spline.note.find("B-spline curvature"), std::string::npos) << spline.note;
}

TEST(PlanStages, StageNames) {
  EXPECT_STREQ(toString(PlanStage::kNone), "");
  EXPECT_STREQ(toString(PlanStage::kStart), "start");
  EXPECT_STREQ(toString(PlanStage::kSearch), "search");
  EXPECT_STREQ(toString(PlanStage::kSimplify), "simplify");
  EXPECT_STREQ(toString(PlanStage::kSmooth), "smooth");
  EXPECT_STREQ(toString(PlanStage::kStartManoeuvre), "start manoeuvre");
  EXPECT_STREQ(toString(PlanStage::kValidate), "validate");
}

}  // namespace
