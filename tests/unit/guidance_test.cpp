#include <gtest/gtest.h>

#include <cmath>

#include "usv/dynamics/vessel_model.hpp"
#include "usv/dynamics/current_field.hpp"
#include "usv/guidance/current_compensation.hpp"
#include "usv/guidance/formation_follower.hpp"

using namespace usv;
using geom::Vec2;

namespace {
// Open water: the straight line is the path.
class StraightLine : public guidance::PathSource {
 public:
  guidance::PlannedPath plan(Vec2 start, double, Vec2 goal) override {
    ++calls;
    guidance::PlannedPath p;
    p.status = guidance::PathStatus::kDirect;
    const double length = geom::distance(start, goal);
    const int n = std::max(2, static_cast<int>(std::ceil(length / 0.5)) + 1);
    for (int i = 0; i < n; ++i) p.points.push_back(start + (goal - start) * (static_cast<double>(i) / (n - 1)));
    p.length_m = length;
    return p;
  }
  int calls = 0;
};

struct Loop {
  guidance::FollowerConfig config;
  StraightLine planner;
  collision::CollisionWorld open_water{{}};
  guidance::FormationFollower follower{config, planner, open_water};
  dynamics::VesselState own;
  double t = 0.0;

  guidance::FollowerOutput run(double seconds, Vec2 point, Vec2 point_velocity,
                               std::vector<guidance::Neighbour> others = {}) {
    guidance::FollowerOutput out;
    const double dt = 0.05;
    for (double end = t + seconds; t < end - 1e-9; t += dt) {
      guidance::FollowerInput in{t, own, point, point_velocity, others, std::nullopt};
      out = follower.update(in);
      EXPECT_EQ(dynamics::checkCommand(out.command, config.limits), dynamics::CommandCheck::kAccepted);
      for (int k = 0; k < 5; ++k) own = dynamics::step(own, out.command, config.limits, dt / 5);
      point += point_velocity * dt;
    }
    last_point = point;
    return out;
  }
  Vec2 last_point;
};
}  // namespace

TEST(FormationFollower, ReachesAStillPointAndHoldsIt) {
  Loop loop;
  loop.own.heading_rad = geom::kPi;  // facing away from the point
  const auto out = loop.run(60.0, {300, 200}, {0, 0});
  EXPECT_EQ(out.mode, guidance::FollowerMode::kStation);
  EXPECT_LT(geom::distance(loop.own.position_m, {300, 200}), 5.0);
  EXPECT_GE(loop.planner.calls, 1);
}

TEST(FormationFollower, MatchesAMovingPoint) {
  Loop loop;
  loop.run(80.0, {200, -100}, {8, 3});
  EXPECT_LT(geom::distance(loop.own.position_m, loop.last_point), 8.0);
  EXPECT_NEAR(loop.own.surge_mps, std::hypot(8.0, 3.0), 1.0);
}

TEST(FormationFollower, KeepsClearOfANeighbourOnThePoint) {
  Loop loop;
  // Another hull sits on the assigned point: the follower must stop short of it.
  loop.run(60.0, {150, 0}, {0, 0}, {{{150, 0}, {0, 0}}});
  EXPECT_GT(geom::distance(loop.own.position_m, {150, 0}), loop.config.min_separation_m * 0.8);
  EXPECT_LT(geom::distance(loop.own.position_m, {150, 0}), 3.0 * loop.config.min_separation_m);
}

TEST(FormationFollower, ReplansWhenThePointMovesAway) {
  Loop loop;
  loop.run(2.0, {500, 0}, {0, 0});
  const int before = loop.planner.calls;
  loop.run(0.1, {500, 300}, {0, 0});
  EXPECT_GT(loop.planner.calls, before);
}

TEST(FormationFollower, GoesRoundTheTargetToASlotAheadOfIt) {
  Loop loop;
  // The target runs east at 10 m/s; the slot is 35 m ahead of it; the vessel starts behind.
  Vec2 target{0, 0};
  const Vec2 target_velocity{10, 0};
  loop.own.position_m = {-40, 5};
  loop.own.surge_mps = 10;
  double closest = 1e9;
  const double dt = 0.05;
  for (int i = 0; i < 1600; ++i) {
    guidance::FollowerInput in;
    in.sim_time_s = i * dt;
    in.own = loop.own;
    in.point_m = target + Vec2{35, 0};
    in.point_velocity_mps = target_velocity;
    in.neighbours = {{target, target_velocity}};
    in.formation_centre = guidance::Neighbour{target, target_velocity};
    const auto out = loop.follower.update(in);
    for (int k = 0; k < 5; ++k) loop.own = dynamics::step(loop.own, out.command, loop.config.limits, dt / 5);
    target += target_velocity * dt;
    closest = std::min(closest, geom::distance(loop.own.position_m, target));
  }
  EXPECT_LT(geom::distance(loop.own.position_m, target + Vec2{35, 0}), 6.0);
  EXPECT_GT(closest, loop.config.min_separation_m);  // it went round, not through
}

// Steering in a current (issue 13).
TEST(CurrentCompensation, ThroughWaterPlusCurrentRunsAlongTheWantedCourse) {
  const Vec2 current{0.0, 3.0};
  const Vec2 within = guidance::throughWater({10.0, 0.0}, current, 15.0);
  EXPECT_NEAR(within.x, 10.0, 1e-12);
  EXPECT_NEAR(within.y, -3.0, 1e-12);  // bow up-current: the crab angle
  // Beyond the speed limit: full speed, the course over ground still east.
  const Vec2 fast = guidance::throughWater({15.0, 0.0}, current, 15.0);
  EXPECT_NEAR(geom::norm(fast), 15.0, 1e-9);
  EXPECT_NEAR((fast + current).y, 0.0, 1e-9);
  EXPECT_GT((fast + current).x, 14.0);
  // A current too strong across the course: all the hull has, against the drift.
  const Vec2 swept = guidance::throughWater({1.0, 0.0}, {0.0, 5.0}, 2.0);
  EXPECT_NEAR(swept.x, 0.0, 1e-12);
  EXPECT_NEAR(swept.y, -2.0, 1e-12);
  // No current: unchanged, bit for bit.
  const Vec2 same = guidance::throughWater({3.25, -1.5}, {0.0, 0.0}, 15.0);
  EXPECT_EQ(same.x, 3.25);
  EXPECT_EQ(same.y, -1.5);
}

namespace {
/// A vessel sails from (0, 0) towards a still point at (600, 0) in a 3 m/s current to the
/// north; the follower knows the current or not. Returns its track from x = 100 to 500.
std::vector<Vec2> trackInCrossCurrent(bool follower_knows_current) {
  const dynamics::CurrentField current(dynamics::currentFromSet(3.0, 0.0), {});
  guidance::FollowerConfig config;
  if (follower_knows_current) config.current = current;
  StraightLine planner;
  collision::CollisionWorld open_water{{}};
  guidance::FormationFollower follower{config, planner, open_water};
  dynamics::VesselState own;
  std::vector<Vec2> track;
  for (double t = 0.0; t < 60.0 && own.position_m.x < 500.0; t += 0.05) {
    guidance::FollowerInput in{t, own, {600, 0}, {0, 0}, {}, std::nullopt};
    const guidance::FollowerOutput out = follower.update(in);
    for (int k = 0; k < 5; ++k) own = dynamics::stepInCurrent(own, out.command, config.limits, 0.01, current);
    if (own.position_m.x >= 100.0) track.push_back(own.position_m);
  }
  EXPECT_GE(own.position_m.x, 500.0);
  return track;
}

/// Largest distance of the track from the straight line through its ends.
double bowFromStraight(const std::vector<Vec2>& track) {
  const Vec2 a = track.front(), b = track.back();
  const Vec2 along = geom::normalized(b - a);
  double worst = 0.0;
  for (const Vec2& p : track) worst = std::max(worst, std::abs(geom::cross(along, p - a)));
  return worst;
}
}  // namespace

TEST(CurrentCompensation, CrabAngleHoldsAStraightCourseOverGroundInACrossCurrent) {
  const std::vector<Vec2> with_crab = trackInCrossCurrent(true);
  const std::vector<Vec2> without = trackInCrossCurrent(false);
  ASSERT_GT(with_crab.size(), 10u);
  ASSERT_GT(without.size(), 10u);
  // With the crab angle (asin(3 / 15) = 11.5 deg into the current) the track is a straight line on the point.
  EXPECT_LT(bowFromStraight(with_crab), 0.2);
  EXPECT_LT(std::abs(with_crab.back().y), 2.0);
  // Without it the current sets the vessel north and line-of-sight steering bends the track back.
  EXPECT_GT(bowFromStraight(without), 3.0);
  EXPECT_GT(std::abs(without.back().y), 10.0);
}
