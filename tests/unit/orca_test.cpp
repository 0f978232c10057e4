// ORCA between USVs (common/guidance/orca.hpp): the half-plane construction, the velocity
// linear program, and the formation follower keeping the separation floor in closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "usv/collision/collision_world.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/guidance/apf_follower.hpp"
#include "usv/guidance/formation_follower.hpp"
#include "usv/guidance/orca.hpp"

using namespace usv;
using geom::Vec2;

namespace {
guidance::OrcaParams params() {
  guidance::OrcaParams p;
  p.combined_radius_m = 18.5;
  p.time_horizon_s = 5.0;
  p.step_s = 0.05;
  return p;
}

// Does the relative velocity w bring centres within r of each other within the horizon?
bool collidesWithin(Vec2 p, Vec2 w, double r, double horizon_s) {
  const double a = geom::squaredNorm(w);
  const double t = a > 0 ? std::clamp(geom::dot(p, w) / a, 0.0, horizon_s) : 0.0;
  return geom::distance(w * t, p) < r;
}
}  // namespace

TEST(OrcaHalfPlane, HeadOnVesselsGetMirroredPlanesThatExcludeTheCollisionCourse) {
  const guidance::OrcaParams pr = params();
  const Vec2 pa{0, 0}, va{10, 0}, pb{100, 0}, vb{-10, 0};
  const guidance::HalfPlane a = guidance::orcaHalfPlane(pa, va, {pb, vb, true}, 0.5, pr);
  const guidance::HalfPlane b = guidance::orcaHalfPlane(pb, vb, {pa, va, true}, 0.5, pr);
  EXPECT_FALSE(a.contains(va));
  EXPECT_FALSE(b.contains(vb));
  EXPECT_NEAR(geom::norm(a.normal), 1.0, 1e-9);
  // Reciprocity: opposite normals, and each moves by half of the same change.
  EXPECT_NEAR(a.normal.x, -b.normal.x, 1e-9);
  EXPECT_NEAR(a.normal.y, -b.normal.y, 1e-9);
  EXPECT_NEAR(geom::dot(a.point - va, a.normal), geom::dot(b.point - vb, b.normal), 1e-9);
  // Any pair of velocities taken from the two planes is collision-free over the horizon.
  for (double s : {0.0, 5.0, -5.0, 12.0}) {
    const Vec2 along{a.normal.y, -a.normal.x};
    const Vec2 new_a = a.point + along * s;
    const Vec2 new_b = b.point - along * s;
    ASSERT_TRUE(a.contains(new_a));
    ASSERT_TRUE(b.contains(new_b));
    EXPECT_FALSE(collidesWithin(pb - pa, new_a - new_b, pr.combined_radius_m - 1e-6, pr.time_horizon_s)) << s;
  }
}

TEST(OrcaHalfPlane, AVesselThatDoesNotSteerLeavesAllOfTheAvoidanceToTheOther) {
  const guidance::OrcaParams pr = params();
  const Vec2 pa{0, 0}, va{10, 1}, pb{80, 0}, vb{0, 0};
  const guidance::HalfPlane half = guidance::orcaHalfPlane(pa, va, {pb, vb, true}, 0.5, pr);
  const guidance::HalfPlane all = guidance::orcaHalfPlane(pa, va, {pb, vb, false}, 1.0, pr);
  EXPECT_NEAR(geom::dot(all.point - va, all.normal), 2.0 * geom::dot(half.point - va, half.normal), 1e-9);
  // The full change alone leaves the velocity obstacle.
  EXPECT_FALSE(collidesWithin(pb - pa, all.point - vb, pr.combined_radius_m - 1e-6, pr.time_horizon_s));
}

TEST(OrcaHalfPlane, VesselsOnSafeCoursesKeepTheirVelocities) {
  const guidance::OrcaParams pr = params();
  // Side by side, 40 m apart, same course; and moving apart.
  EXPECT_TRUE(guidance::orcaHalfPlane({0, 0}, {10, 0}, {{0, 40}, {10, 0}, true}, 0.5, pr).contains({10, 0}));
  EXPECT_TRUE(guidance::orcaHalfPlane({0, 0}, {-10, 0}, {{50, 0}, {10, 0}, true}, 0.5, pr).contains({-10, 0}));
}

TEST(OrcaHalfPlane, OverlappingHullsAreDrivenApartWithinOneStep) {
  const guidance::OrcaParams pr = params();
  const guidance::HalfPlane a = guidance::orcaHalfPlane({0, 0}, {0, 0}, {{10, 0}, {0, 0}, true}, 0.5, pr);
  EXPECT_FALSE(a.contains({0, 0}));
  EXPECT_LT(a.normal.x, -0.99);  // straight away from the other hull
  // Half of the gap (18.5 - 10) m in one 0.05 s step.
  EXPECT_NEAR(geom::dot(a.point, a.normal), 0.5 * (18.5 - 10.0) / 0.05, 1e-6);
}

TEST(VelocityProgram, ReturnsThePreferredVelocityWhenItIsAllowed) {
  const auto v = guidance::solveVelocityProgram({{{0, -1}, {0, 1}}}, 15.0, {3, 4});
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, Vec2(3, 4));
  const auto clipped = guidance::solveVelocityProgram({}, 15.0, {30, 0});
  ASSERT_TRUE(clipped);
  EXPECT_NEAR(clipped->x, 15.0, 1e-12);
}

TEST(VelocityProgram, ProjectsOntoTheViolatedLineAndKeepsEveryConstraint) {
  // y >= 2 and x <= 1: preferred (5, 0) goes to the corner (1, 2).
  const std::vector<guidance::HalfPlane> planes{{{0, 2}, {0, 1}}, {{1, 0}, {-1, 0}}};
  const auto v = guidance::solveVelocityProgram(planes, 15.0, {5, 0});
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->x, 1.0, 1e-9);
  EXPECT_NEAR(v->y, 2.0, 1e-9);
  // The speed disc cuts the line: y >= 14, preferred far right: on the circle.
  const auto on_disc = guidance::solveVelocityProgram({{{0, 14}, {0, 1}}}, 15.0, {20, 0});
  ASSERT_TRUE(on_disc);
  EXPECT_NEAR(geom::norm(*on_disc), 15.0, 1e-9);
  EXPECT_NEAR(on_disc->y, 14.0, 1e-9);
}

TEST(VelocityProgram, ReportsConstraintsWithNoCommonVelocity) {
  EXPECT_FALSE(guidance::solveVelocityProgram({{{0, 2}, {0, 1}}, {{0, 1}, {0, -1}}}, 15.0, {0, 0}));
  EXPECT_FALSE(guidance::solveVelocityProgram({{{0, 20}, {0, 1}}}, 15.0, {0, 0}));  // beyond the speed limit
}

TEST(VelocityProgram, ConflictingAvoidanceIsRelaxedEquallyWithinTheHardLimits) {
  guidance::VelocityChoice choice;
  choice.max_speed_mps = 15.0;
  choice.hard = guidance::headingSector(0.0, geom::kPi / 2.0);  // forward only
  choice.soft = {{{0, 2}, {0, 1}}, {{0, -2}, {0, -1}}};         // y >= 2 and y <= -2
  const Vec2 v = guidance::chooseVelocity(choice, {5, 0});
  EXPECT_NEAR(v.y, 0.0, 1e-2);  // both violated by the same least amount, 2
  EXPECT_GE(v.x, -1e-9);
  EXPECT_LE(geom::norm(v), 15.0 + 1e-9);
}

TEST(VelocityProgram, NeverGivesAVelocityOutsideTheVesselsLimits) {
  // Many conflicting situations: the answer is always inside the speed disc and the heading sector.
  const double max_turn = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double heading = -3.0 + 0.03 * k;
    guidance::VelocityChoice choice;
    choice.max_speed_mps = 15.0;
    choice.hard = guidance::headingSector(heading, max_turn);
    const Vec2 own_v = geom::unitVector(heading) * 12.0;
    for (int j = 0; j < 3; ++j) {
      const double bearing = heading + 0.7 * j - 0.7 + 0.01 * k;
      const Vec2 other_p = geom::unitVector(bearing) * (10.0 + 7.0 * j);
      const Vec2 other_v = geom::unitVector(bearing + geom::kPi) * 10.0;
      choice.soft.push_back(
          guidance::orcaHalfPlane({0, 0}, own_v, {other_p, other_v, j != 1}, j != 1 ? 0.5 : 1.0, params()));
    }
    const Vec2 v = guidance::chooseVelocity(choice, geom::unitVector(heading + 2.0) * 15.0);
    EXPECT_LE(geom::norm(v), 15.0 + 1e-9) << k;
    if (geom::norm(v) > 1e-6) {
      EXPECT_LE(std::abs(geom::angleDifference(geom::headingOf(v), heading)), max_turn + 1e-6) << k;
    }
  }
}

namespace {
class StraightLine : public guidance::PathSource {
 public:
  guidance::PlannedPath plan(Vec2 start, double, Vec2 goal) override {
    guidance::PlannedPath p;
    p.status = guidance::PathStatus::kDirect;
    const double length = geom::distance(start, goal);
    const int n = std::max(2, static_cast<int>(std::ceil(length / 0.5)) + 1);
    for (int i = 0; i < n; ++i) p.points.push_back(start + (goal - start) * (static_cast<double>(i) / (n - 1)));
    p.length_m = length;
    return p;
  }
};

struct Boat {
  dynamics::VesselState state;
  Vec2 goal;
};

// Every boat follows its own still point with its own follower; the world steps them.
// Returns the least centre-to-centre distance over the run.
double sail(std::vector<Boat>& boats, double seconds, const collision::CollisionWorld& obstacles, bool apf = false,
            bool avoidance = true) {
  guidance::FollowerConfig config;
  config.reciprocal_avoidance = avoidance;
  StraightLine planner;
  std::vector<guidance::FormationFollower> followers;
  std::vector<guidance::ApfFollower> fields;
  for (std::size_t i = 0; i < boats.size(); ++i) {
    followers.emplace_back(config, planner, obstacles);
    fields.emplace_back(guidance::ApfParams{}, config, obstacles);
  }
  double least = std::numeric_limits<double>::infinity();
  const double dt = config.control_step_s;
  for (double t = 0.0; t < seconds; t += dt) {
    std::vector<dynamics::VesselCommand> commands;
    for (std::size_t i = 0; i < boats.size(); ++i) {
      guidance::FollowerInput in{t, boats[i].state, boats[i].goal, {0, 0}, {}, std::nullopt};
      for (std::size_t j = 0; j < boats.size(); ++j) {
        if (j != i) in.neighbours.push_back({boats[j].state.position_m, boats[j].state.velocity_mps(), true, true});
      }
      const guidance::FollowerOutput out = apf ? fields[i].update(in) : followers[i].update(in);
      EXPECT_EQ(dynamics::checkCommand(out.command, config.limits), dynamics::CommandCheck::kAccepted);
      commands.push_back(out.command);
    }
    for (std::size_t i = 0; i < boats.size(); ++i) {
      for (int k = 0; k < 5; ++k) boats[i].state = dynamics::step(boats[i].state, commands[i], config.limits, dt / 5);
    }
    for (std::size_t i = 0; i < boats.size(); ++i) {
      for (std::size_t j = i + 1; j < boats.size(); ++j) {
        least = std::min(least, geom::distance(boats[i].state.position_m, boats[j].state.position_m));
      }
    }
  }
  return least;
}

// The floor hull to hull is half the separation; the hulls' circles give the centres' floor.
double centreFloor() {
  const guidance::FollowerConfig c;
  return 0.5 * c.min_separation_m + 2.0 * c.hull_radius_m;
}
}  // namespace

TEST(OrcaFollower, TwoVesselsHeadOnKeepTheSeparationFloorAndPass) {
  collision::CollisionWorld open_water{{}};
  std::vector<Boat> boats(2);
  boats[0].state.position_m = {0, 0};
  boats[0].state.heading_rad = 0.0;
  boats[0].state.surge_mps = 15.0;
  boats[0].goal = {400, 0};
  boats[1].state.position_m = {400, 0};
  boats[1].state.heading_rad = geom::kPi;
  boats[1].state.surge_mps = 15.0;
  boats[1].goal = {0, 0};
  const double least = sail(boats, 60.0, open_water);
  EXPECT_GE(least, centreFloor());
  EXPECT_LT(geom::distance(boats[0].state.position_m, {400, 0}), 10.0);
  EXPECT_LT(geom::distance(boats[1].state.position_m, {0, 0}), 10.0);
}

TEST(OrcaFollower, ThreeVesselsCrossingThroughOnePointKeepTheFloor) {
  collision::CollisionWorld open_water{{}};
  std::vector<Boat> boats(3);
  for (int i = 0; i < 3; ++i) {
    const double bearing = 2.0 * geom::kPi * i / 3.0;
    boats[i].state.position_m = geom::unitVector(bearing) * 200.0;
    boats[i].state.heading_rad = bearing + geom::kPi;
    boats[i].state.surge_mps = 12.0;
    boats[i].goal = geom::unitVector(bearing + geom::kPi) * 200.0;
  }
  EXPECT_GE(sail(boats, 60.0, open_water), centreFloor());
}

TEST(OrcaFollower, WithoutItTheCrossingVesselsComeUnderTheFloor) {
  // The same crossing with only the old repulsion: the floor is not kept (so the test
  // above can fail).
  collision::CollisionWorld open_water{{}};
  std::vector<Boat> boats(3);
  for (int i = 0; i < 3; ++i) {
    const double bearing = 2.0 * geom::kPi * i / 3.0;
    boats[i].state.position_m = geom::unitVector(bearing) * 200.0;
    boats[i].state.heading_rad = bearing + geom::kPi;
    boats[i].state.surge_mps = 12.0;
    boats[i].goal = geom::unitVector(bearing + geom::kPi) * 200.0;
  }
  EXPECT_LT(sail(boats, 60.0, open_water, false, false), centreFloor());
}

TEST(OrcaFollower, TheApfBaselineKeepsTheFloorToo) {
  collision::CollisionWorld open_water{{}};
  std::vector<Boat> boats(2);
  boats[0].state.position_m = {0, 0};
  boats[0].goal = {300, 5};
  boats[0].state.surge_mps = 15.0;
  boats[1].state.position_m = {300, 0};
  boats[1].state.heading_rad = geom::kPi;
  boats[1].state.surge_mps = 15.0;
  boats[1].goal = {0, -5};
  EXPECT_GE(sail(boats, 40.0, open_water, true), centreFloor());
}

TEST(OrcaFollower, AvoidanceNeverPushesAVesselTowardsAnExpandedObstacle) {
  // An island just north of the vessel; another USV closes in from the south-east on a
  // collision course: the avoidance may not move it north faster than its plan does.
  collision::CollisionWorld island{{geom::Obstacle("island", geom::Circle{{0, 40}, 20.0})}};
  guidance::FollowerConfig config;
  guidance::FollowerInput in;
  in.own.position_m = {0, 0};
  in.own.heading_rad = 0.0;
  in.own.surge_mps = 10.0;
  in.neighbours.push_back({{20, -15}, {-8, 6}, true, false});
  const Vec2 preferred{10, 0};
  const Vec2 v = guidance::avoidVessels(config, in, preferred, island);
  EXPECT_NE(v, preferred);  // it did avoid
  const double allowed_north = (20.0 - config.obstacle_clearance_m) / config.obstacle_look_ahead_s;
  EXPECT_LE(v.y, allowed_north + 1e-2);
  EXPECT_LE(geom::norm(v), config.limits.max_surge_mps + 1e-9);
}

TEST(OrcaFollower, LeavesThePreferredVelocityAloneWithNoUsvNear) {
  collision::CollisionWorld open_water{{}};
  guidance::FollowerConfig config;
  guidance::FollowerInput in;
  in.own.surge_mps = 10.0;
  in.neighbours.push_back({{1000, 0}, {-10, 0}, true, true});  // far away
  in.neighbours.push_back({{30, 0}, {0, 0}, false, true});     // the target: not avoided by ORCA
  EXPECT_EQ(guidance::avoidVessels(config, in, {10, 0}, open_water), Vec2(10, 0));
}
