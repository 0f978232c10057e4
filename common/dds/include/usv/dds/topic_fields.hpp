#pragma once
// The fields of every IDL type (idl/usv.idl), listed once, in IDL order, with the names of
// docs/topics.md (the unit is the name's suffix). usv_topic's JSON lines (json.cpp) and the
// recorder's message-to-row copy (copyFields below, paired with usv/record/row_fields.hpp)
// are derived from these lists.
//
// MessageFields<Msg>::visit(message, f) calls f(name, value) for every field.

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "usv/idl/usv.h"

namespace usv::dds {

template <class Msg>
struct MessageFields;

/// Calls f(name, value) for every field of the message, in IDL order.
template <class Msg, class Visit>
void visitFields(const Msg& message, Visit&& f) {
  MessageFields<Msg>::visit(message, f);
}

// The motion fields that vessel and target states share, in their order.
template <class State, class F>
void visitMotion(const State& m, F& f) {
  f("x_m", m.x_m());
  f("y_m", m.y_m());
  f("heading_rad", m.heading_rad());
  f("surge_mps", m.surge_mps());
  f("sway_mps", m.sway_mps());
  f("yaw_rate_radps", m.yaw_rate_radps());
}

template <>
struct MessageFields<msg::Point2> {
  template <class F>
  static void visit(const msg::Point2& m, F& f) {
    f("x_m", m.x_m());
    f("y_m", m.y_m());
  }
};

template <>
struct MessageFields<msg::GeoOrigin> {
  template <class F>
  static void visit(const msg::GeoOrigin& m, F& f) {
    f("valid", m.valid());
    f("lat_deg", m.lat_deg());
    f("lon_deg", m.lon_deg());
  }
};

template <>
struct MessageFields<msg::VesselState> {
  template <class F>
  static void visit(const msg::VesselState& m, F& f) {
    f("vessel_id", m.vessel_id());
    f("sim_time_ns", m.sim_time_ns());
    f("tick", m.tick());
    visitMotion(m, f);
    f("status", m.status());
  }
};

template <>
struct MessageFields<msg::TargetState> {
  template <class F>
  static void visit(const msg::TargetState& m, F& f) {
    f("sim_time_ns", m.sim_time_ns());
    f("tick", m.tick());
    visitMotion(m, f);
    f("behaviour", m.behaviour());
    f("evading", m.evading());
  }
};

template <>
struct MessageFields<msg::ObstacleShape> {
  template <class F>
  static void visit(const msg::ObstacleShape& m, F& f) {
    f("name", m.name());
    f("is_circle", m.is_circle());
    f("vertices", m.vertices());
    f("centre", m.centre());
    f("radius_m", m.radius_m());
    f("inflation_m", m.inflation_m());
  }
};

template <>
struct MessageFields<msg::ObstacleMap> {
  template <class F>
  static void visit(const msg::ObstacleMap& m, F& f) {
    f("scenario_name", m.scenario_name());
    f("bounds_min", m.bounds_min());
    f("bounds_max", m.bounds_max());
    f("expansion_coefficient", m.expansion_coefficient());
    f("safety_margin_m", m.safety_margin_m());
    f("true_obstacles", m.true_obstacles());
    f("planning_obstacles", m.planning_obstacles());
    f("origin", m.origin());
  }
};

template <>
struct MessageFields<msg::RunStatus> {
  template <class F>
  static void visit(const msg::RunStatus& m, F& f) {
    f("sim_time_ns", m.sim_time_ns());
    f("tick", m.tick());
    f("outcome", m.outcome());
    f("capture_time_s", m.capture_time_s());
    f("collisions", m.collisions());
    f("active_vessels", m.active_vessels());
    f("lost_vessels", m.lost_vessels());
    f("rejected_commands", m.rejected_commands());
    f("min_vessel_target_distance_m", m.min_vessel_target_distance_m());
    f("finished", m.finished());
  }
};

template <>
struct MessageFields<msg::VesselCommand> {
  template <class F>
  static void visit(const msg::VesselCommand& m, F& f) {
    f("vessel_id", m.vessel_id());
    f("tick", m.tick());
    f("mode", m.mode());
    f("surge_mps", m.surge_mps());
    f("yaw_rate_radps", m.yaw_rate_radps());
    f("heading_rad", m.heading_rad());
  }
};

template <>
struct MessageFields<msg::PlannedPath> {
  template <class F>
  static void visit(const msg::PlannedPath& m, F& f) {
    f("vessel_id", m.vessel_id());
    f("tick", m.tick());
    f("assignment_epoch", m.assignment_epoch());
    f("status", m.status());
    f("length_m", m.length_m());
    f("waypoints", m.waypoints());
  }
};

template <>
struct MessageFields<msg::Assignment> {
  template <class F>
  static void visit(const msg::Assignment& m, F& f) {
    f("vessel_id", m.vessel_id());
    f("tick", m.tick());
    f("epoch", m.epoch());
    f("phase", m.phase());
    f("slot", m.slot());
    f("point", m.point());
    f("point_vx_mps", m.point_vx_mps());
    f("point_vy_mps", m.point_vy_mps());
    f("arrival_speed_mps", m.arrival_speed_mps());
  }
};

template <>
struct MessageFields<msg::HuntStatus> {
  template <class F>
  static void visit(const msg::HuntStatus& m, F& f) {
    f("tick", m.tick());
    f("phase", m.phase());
    f("epoch", m.epoch());
    f("strategy", m.strategy());
    f("formation_radius_m", m.formation_radius_m());
    f("formation_centre", m.formation_centre());
    f("assigned_vessels", m.assigned_vessels());
  }
};

template <>
struct MessageFields<msg::FleetState> {
  template <class F>
  static void visit(const msg::FleetState& m, F& f) {
    f("tick", m.tick());
    f("sim_time_ns", m.sim_time_ns());
    f("vessels", m.vessels());
    f("target", m.target());
    f("status", m.status());
  }
};

template <>
struct MessageFields<msg::FleetAssignment> {
  template <class F>
  static void visit(const msg::FleetAssignment& m, F& f) {
    f("tick", m.tick());
    f("assignments", m.assignments());
  }
};

template <>
struct MessageFields<msg::VesselReport> {
  template <class F>
  static void visit(const msg::VesselReport& m, F& f) {
    f("vessel_id", m.vessel_id());
    f("measurement_time_ns", m.measurement_time_ns());
    f("fix_quality", m.fix_quality());
    f("position_frame", m.position_frame());
    f("x_m", m.x_m());
    f("y_m", m.y_m());
    f("lat_deg", m.lat_deg());
    f("lon_deg", m.lon_deg());
    f("horizontal_accuracy_m", m.horizontal_accuracy_m());
    f("heading_rad", m.heading_rad());
    f("course_rad", m.course_rad());
    f("speed_mps", m.speed_mps());
    f("yaw_rate_valid", m.yaw_rate_valid());
    f("yaw_rate_radps", m.yaw_rate_radps());
  }
};

template <class Msg, class Plain>
void copyFields(const Msg& message, Plain& plain);

namespace detail {

template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T, std::void_t<decltype(sizeof(MessageFields<T>))>> : std::true_type {};

template <class T>
struct IsList : std::false_type {};
template <class T>
struct IsList<std::vector<T>> : std::true_type {};

template <class T>
struct IsBoundedString : std::false_type {};
template <std::size_t N>
struct IsBoundedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};

// Every pair of a message field's and a plain member's types is compiled (the pairing is
// by position at run time); only the pairs below are ever copied.
template <class Target, class Value>
void copyValue(Target& target, const Value& value) {
  if constexpr (std::is_same_v<Target, std::string> && IsBoundedString<Value>::value) {
    target = value.to_string();
  } else if constexpr (std::is_arithmetic_v<Target> && (std::is_arithmetic_v<Value> || std::is_enum_v<Value>)) {
    target = static_cast<Target>(value);
  } else if constexpr (IsList<Target>::value && IsList<Value>::value) {
    target.clear();
    target.reserve(value.size());
    for (const auto& item : value) copyValue(target.emplace_back(), item);
  } else if constexpr (std::is_class_v<Target> && !std::is_same_v<Target, std::string> && !IsList<Target>::value &&
                       HasFields<Value>::value) {
    copyFields(value, target);  // a nested struct (a point) into its plain twin
  } else {
    throw std::logic_error("a field of the message and of its plain struct have different kinds");
  }
}

}  // namespace detail

/// Copies the message into a plain struct with a field list of its own (visitFields(plain,
/// f) calls f(name, member), e.g. usv/record/row_fields.hpp). The two lists pair up in
/// order; the plain struct may end with fields the message lacks, and lack fields the
/// message has at its end. Throws std::logic_error when the lists disagree on a name.
template <class Msg, class Plain>
void copyFields(const Msg& message, Plain& plain) {
  std::size_t index = 0;
  visitFields(message, [&](const char* name, const auto& value) {
    std::size_t at = 0;
    visitFields(plain, [&](const char* plain_name, auto& member) {
      if (at++ != index) return;
      if (std::strcmp(name, plain_name) != 0) {
        throw std::logic_error(std::string("field lists disagree: message field ") + name + ", plain field " +
                               plain_name);
      }
      detail::copyValue(member, value);
    });
    ++index;
  });
}

}  // namespace usv::dds
