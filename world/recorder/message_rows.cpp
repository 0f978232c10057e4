#include "message_rows.hpp"

namespace usv::recorder {
namespace {

record::PointRow point(const msg::Point2& p) { return {p.x_m(), p.y_m()}; }

std::vector<record::PointRow> points(const std::vector<msg::Point2>& list) {
  std::vector<record::PointRow> out;
  out.reserve(list.size());
  for (const msg::Point2& p : list) out.push_back(point(p));
  return out;
}

record::ShapeRow shape(const msg::ObstacleShape& s) {
  record::ShapeRow r;
  r.name = s.name().c_str();
  r.is_circle = s.is_circle();
  r.vertices = points(s.vertices());
  r.centre = point(s.centre());
  r.radius_m = s.radius_m();
  r.inflation_m = s.inflation_m();
  return r;
}

}  // namespace

record::VesselStateRow toRow(const msg::VesselState& m) {
  record::VesselStateRow r;
  r.sim_time_ns = m.sim_time_ns();
  r.tick = m.tick();
  r.vessel_id = m.vessel_id();
  r.x_m = m.x_m();
  r.y_m = m.y_m();
  r.heading_rad = m.heading_rad();
  r.surge_mps = m.surge_mps();
  r.sway_mps = m.sway_mps();
  r.yaw_rate_radps = m.yaw_rate_radps();
  r.status = static_cast<int>(m.status());
  return r;
}

record::TargetStateRow toRow(const msg::TargetState& m) {
  record::TargetStateRow r;
  r.sim_time_ns = m.sim_time_ns();
  r.tick = m.tick();
  r.x_m = m.x_m();
  r.y_m = m.y_m();
  r.heading_rad = m.heading_rad();
  r.surge_mps = m.surge_mps();
  r.sway_mps = m.sway_mps();
  r.yaw_rate_radps = m.yaw_rate_radps();
  r.behaviour = static_cast<int>(m.behaviour());
  r.evading = m.evading();
  return r;
}

record::RunStatusRow toRow(const msg::RunStatus& m) {
  record::RunStatusRow r;
  r.sim_time_ns = m.sim_time_ns();
  r.tick = m.tick();
  r.outcome = static_cast<int>(m.outcome());
  r.capture_time_s = m.capture_time_s();
  r.collisions = m.collisions();
  r.active_vessels = m.active_vessels();
  r.lost_vessels = m.lost_vessels();
  r.rejected_commands = m.rejected_commands();
  r.min_vessel_target_distance_m = m.min_vessel_target_distance_m();
  r.finished = m.finished();
  return r;
}

record::VesselCommandRow toRow(const msg::VesselCommand& m) {
  return {m.tick(), m.vessel_id(), static_cast<int>(m.mode()), m.surge_mps(), m.yaw_rate_radps(), m.heading_rad()};
}

record::PlannedPathRow toRow(const msg::PlannedPath& m) {
  return {m.tick(), m.vessel_id(), m.assignment_epoch(), static_cast<int>(m.status()), m.length_m(),
          points(m.waypoints())};
}

record::AssignmentRow toRow(const msg::Assignment& m) {
  return {m.tick(),          m.vessel_id(),      m.epoch(),          static_cast<int>(m.phase()),
          m.slot(),          m.point().x_m(),    m.point().y_m(),    m.point_vx_mps(),
          m.point_vy_mps(),  m.arrival_speed_mps()};
}

record::HuntStatusRow toRow(const msg::HuntStatus& m) {
  return {m.tick(),
          static_cast<int>(m.phase()),
          m.epoch(),
          m.strategy().c_str(),
          m.formation_radius_m(),
          m.formation_centre().x_m(),
          m.formation_centre().y_m(),
          m.assigned_vessels()};
}

record::ObstacleMapRow toRow(const msg::ObstacleMap& m) {
  record::ObstacleMapRow r;
  r.scenario_name = m.scenario_name().c_str();
  r.bounds_min = point(m.bounds_min());
  r.bounds_max = point(m.bounds_max());
  r.expansion_coefficient = m.expansion_coefficient();
  r.safety_margin_m = m.safety_margin_m();
  for (const msg::ObstacleShape& s : m.true_obstacles()) r.true_obstacles.push_back(shape(s));
  for (const msg::ObstacleShape& s : m.planning_obstacles()) r.planning_obstacles.push_back(shape(s));
  return r;
}

record::VesselReportRow toRow(const msg::VesselReport& m, std::uint64_t tick) {
  record::VesselReportRow r;
  r.tick = tick;
  r.vessel_id = m.vessel_id();
  r.measurement_time_ns = m.measurement_time_ns();
  r.fix_quality = static_cast<int>(m.fix_quality());
  r.position_frame = static_cast<int>(m.position_frame());
  r.x_m = m.x_m();
  r.y_m = m.y_m();
  r.lat_deg = m.lat_deg();
  r.lon_deg = m.lon_deg();
  r.horizontal_accuracy_m = m.horizontal_accuracy_m();
  r.heading_rad = m.heading_rad();
  r.course_rad = m.course_rad();
  r.speed_mps = m.speed_mps();
  r.yaw_rate_valid = m.yaw_rate_valid();
  r.yaw_rate_radps = m.yaw_rate_radps();
  return r;
}

}  // namespace usv::recorder
