#pragma once
// The fields of every run-log row, listed once, in the order of its IDL type
// (idl/usv.idl; names as in docs/topics.md, the unit in the name's suffix). The run log's
// columns, binds and decoding (log.cpp, log_reader.cpp), and so its CSV export, are derived
// from these lists; the recorder copies a message into its row by pairing them, in order,
// with the message's list (usv/dds/topic_fields.hpp; tests/unit/topic_fields_test.cpp
// checks that the two agree).
//
// RowFields<Row>::visit(row, f) calls f(name, member) for every field; a PointRow member
// is one field (its columns are <name>_x_m, <name>_y_m), a list one field (its rows are in
// a child table).

#include <type_traits>

#include "usv/record/rows.hpp"

namespace usv::record {

template <class Row>
struct RowFields;

/// Calls f(name, member) for every field of the row (const or not), in IDL order.
template <class Row, class Visit>
void visitFields(Row& row, Visit&& f) {
  RowFields<std::remove_const_t<Row>>::visit(row, f);
}

// The motion fields that vessel and target states share, in their order.
template <class State, class F>
void visitMotion(State& r, F& f) {
  f("x_m", r.x_m);
  f("y_m", r.y_m);
  f("heading_rad", r.heading_rad);
  f("surge_mps", r.surge_mps);
  f("sway_mps", r.sway_mps);
  f("yaw_rate_radps", r.yaw_rate_radps);
}

template <>
struct RowFields<PointRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("x_m", r.x_m);
    f("y_m", r.y_m);
  }
};

template <>
struct RowFields<VesselStateRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("vessel_id", r.vessel_id);
    f("sim_time_ns", r.sim_time_ns);
    f("tick", r.tick);
    visitMotion(r, f);
    f("status", r.status);
  }
};

template <>
struct RowFields<TargetStateRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("sim_time_ns", r.sim_time_ns);
    f("tick", r.tick);
    visitMotion(r, f);
    f("behaviour", r.behaviour);
    f("evading", r.evading);
  }
};

template <>
struct RowFields<RunStatusRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("sim_time_ns", r.sim_time_ns);
    f("tick", r.tick);
    f("outcome", r.outcome);
    f("capture_time_s", r.capture_time_s);
    f("collisions", r.collisions);
    f("active_vessels", r.active_vessels);
    f("lost_vessels", r.lost_vessels);
    f("rejected_commands", r.rejected_commands);
    f("min_vessel_target_distance_m", r.min_vessel_target_distance_m);
    f("finished", r.finished);
  }
};

template <>
struct RowFields<VesselCommandRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("vessel_id", r.vessel_id);
    f("tick", r.tick);
    f("mode", r.mode);
    f("surge_mps", r.surge_mps);
    f("yaw_rate_radps", r.yaw_rate_radps);
    f("heading_rad", r.heading_rad);
  }
};

/// The waypoints are not a column: the log keeps them in planned_path_point.
template <>
struct RowFields<PlannedPathRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("vessel_id", r.vessel_id);
    f("tick", r.tick);
    f("assignment_epoch", r.assignment_epoch);
    f("status", r.status);
    f("length_m", r.length_m);
    f("waypoints", r.waypoints);
  }
};

/// The vertices are not columns: the log keeps them in obstacle_vertex.
template <>
struct RowFields<ShapeRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("name", r.name);
    f("is_circle", r.is_circle);
    f("vertices", r.vertices);
    f("centre", r.centre);
    f("radius_m", r.radius_m);
    f("inflation_m", r.inflation_m);
  }
};

/// The obstacle lists are not columns: the log keeps them in obstacle. The map's origin
/// (the message's last field) is not logged.
template <>
struct RowFields<ObstacleMapRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("scenario_name", r.scenario_name);
    f("bounds_min", r.bounds_min);
    f("bounds_max", r.bounds_max);
    f("expansion_coefficient", r.expansion_coefficient);
    f("safety_margin_m", r.safety_margin_m);
    f("true_obstacles", r.true_obstacles);
    f("planning_obstacles", r.planning_obstacles);
  }
};

template <>
struct RowFields<AssignmentRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("vessel_id", r.vessel_id);
    f("tick", r.tick);
    f("epoch", r.epoch);
    f("phase", r.phase);
    f("slot", r.slot);
    f("point", r.point);
    f("point_vx_mps", r.point_vx_mps);
    f("point_vy_mps", r.point_vy_mps);
    f("arrival_speed_mps", r.arrival_speed_mps);
  }
};

template <>
struct RowFields<HuntStatusRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("tick", r.tick);
    f("phase", r.phase);
    f("epoch", r.epoch);
    f("strategy", r.strategy);
    f("formation_radius_m", r.formation_radius_m);
    f("formation_centre", r.formation_centre);
    f("assigned_vessels", r.assigned_vessels);
  }
};

/// The report's own fields, then `tick`, which the recorder adds (the report has none).
template <>
struct RowFields<VesselReportRow> {
  template <class R, class F>
  static void visit(R& r, F& f) {
    f("vessel_id", r.vessel_id);
    f("measurement_time_ns", r.measurement_time_ns);
    f("fix_quality", r.fix_quality);
    f("position_frame", r.position_frame);
    f("x_m", r.x_m);
    f("y_m", r.y_m);
    f("lat_deg", r.lat_deg);
    f("lon_deg", r.lon_deg);
    f("horizontal_accuracy_m", r.horizontal_accuracy_m);
    f("heading_rad", r.heading_rad);
    f("course_rad", r.course_rad);
    f("speed_mps", r.speed_mps);
    f("yaw_rate_valid", r.yaw_rate_valid);
    f("yaw_rate_radps", r.yaw_rate_radps);
    f("tick", r.tick);
  }
};

}  // namespace usv::record
