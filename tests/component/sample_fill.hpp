#pragma once
// One filled sample of every topic type, shared by the component tests and the test writer.

#include <cmath>
#include <vector>

#include "usv/idl/usv.h"

namespace usv::test {

inline msg::Point2 point(double x, double y) {
  msg::Point2 p;
  p.x_m(x);
  p.y_m(y);
  return p;
}

inline void fill(msg::VesselState& s) {
  s.vessel_id(7);
  s.sim_time_ns(1'500'000'000);
  s.tick(15);
  s.x_m(12.5);
  s.y_m(-3.25);
  s.heading_rad(0.75);
  s.surge_mps(2.5);
  s.sway_mps(-0.1);
  s.yaw_rate_radps(0.05);
  s.status(msg::VESSEL_ACTIVE);
}
inline void fill(msg::TargetState& s) {
  s.sim_time_ns(2'000'000'000);
  s.tick(20);
  s.x_m(100.0);
  s.y_m(50.0);
  s.heading_rad(-1.0);
  s.surge_mps(3.0);
  s.sway_mps(0.2);
  s.yaw_rate_radps(-0.02);
  s.behaviour(msg::TARGET_ESCAPE);
  s.evading(true);
}
inline void fill(msg::ObstacleMap& s) {
  s.scenario_name("harbour");
  s.bounds_min(point(-100, -100));
  s.bounds_max(point(100, 100));
  s.expansion_coefficient(0.2);
  s.safety_margin_m(3.0);
  msg::ObstacleShape shape;
  shape.name("pier");
  shape.is_circle(false);
  shape.vertices({point(0, 0), point(4, 0), point(0, 3)});
  shape.centre(point(4.0 / 3.0, 1.0));
  s.true_obstacles({shape});
  shape.inflation_m(2.0);
  s.planning_obstacles({shape});
  s.origin().valid(true);
  s.origin().lat_deg(59.4370);
  s.origin().lon_deg(24.7536);
}
inline void fill(msg::RunStatus& s) {
  s.sim_time_ns(3'000'000'000);
  s.tick(30);
  s.outcome(msg::OUTCOME_CAPTURED);
  s.capture_time_s(2.9);
  s.collisions(1);
  s.active_vessels(5);
  s.lost_vessels(1);
  s.rejected_commands(4);
  s.min_vessel_target_distance_m(8.5);
  s.finished(true);
}
inline void fill(msg::VesselCommand& s) {
  s.vessel_id(3);
  s.tick(30);
  s.mode(msg::COMMAND_HEADING);
  s.surge_mps(1.5);
  s.yaw_rate_radps(0.1);
  s.heading_rad(1.2);
}
inline void fill(msg::PlannedPath& s) {
  s.vessel_id(4);
  s.tick(10);
  s.assignment_epoch(2);
  s.status(msg::PLAN_FOUND);
  s.length_m(42.0);
  std::vector<msg::Point2> waypoints;
  for (int i = 0; i < 2048; ++i) waypoints.push_back(point(0.5 * i, std::sin(0.01 * i)));
  s.waypoints(waypoints);
}
inline void fill(msg::Assignment& s) {
  s.vessel_id(2);
  s.tick(11);
  s.epoch(3);
  s.phase(msg::PHASE_ENCIRCLE);
  s.slot(1);
  s.point(point(10, 20));
  s.point_vx_mps(0.5);
  s.point_vy_mps(-0.5);
  s.arrival_speed_mps(1.0);
}
inline void fill(msg::HuntStatus& s) {
  s.tick(12);
  s.phase(msg::PHASE_CAPTURE);
  s.epoch(4);
  s.strategy("paper");
  s.formation_radius_m(25.0);
  s.formation_centre(point(1, 2));
  s.assigned_vessels(6);
}

inline void fill(msg::FleetAssignment& s) {
  s.tick(11);
  std::vector<msg::Assignment> assignments(3);
  for (std::size_t i = 0; i < assignments.size(); ++i) {
    fill(assignments[i]);
    assignments[i].vessel_id(static_cast<std::uint16_t>(i + 1));
  }
  s.assignments(assignments);
}

inline void fill(msg::FleetState& s) {
  s.tick(15);
  s.sim_time_ns(1'500'000'000);
  std::vector<msg::VesselState> vessels(3);
  for (std::size_t i = 0; i < vessels.size(); ++i) {
    fill(vessels[i]);
    vessels[i].vessel_id(static_cast<std::uint16_t>(i + 1));
  }
  s.vessels(vessels);
  fill(s.target());
  fill(s.status());
}
inline void fill(msg::VesselReport& s) {
  s.vessel_id(2);
  s.measurement_time_ns(1'797'000'000'123'456'789);
  s.fix_quality(msg::FIX_RTK_FIXED);
  s.position_frame(msg::POSITION_WGS84);
  s.x_m(0.0);
  s.y_m(0.0);
  s.lat_deg(59.4371);
  s.lon_deg(24.7538);
  s.horizontal_accuracy_m(0.05);
  s.heading_rad(0.3);
  s.course_rad(0.32);
  s.speed_mps(2.1);
  s.yaw_rate_valid(true);
  s.yaw_rate_radps(-0.01);
}

}  // namespace usv::test
