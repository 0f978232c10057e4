#include "usv/dds/json.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace usv::dds {

std::string jsonEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out;
}

namespace {

std::string quoted(const std::string& text) { return "\"" + jsonEscape(text) + "\""; }

std::string number(double value) {
  if (std::isnan(value)) return "\"NaN\"";
  if (std::isinf(value)) return value > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string number(unsigned long long value) { return std::to_string(value); }
std::string number(long long value) { return std::to_string(value); }
std::string boolean(bool value) { return value ? "true" : "false"; }

std::string enumName(std::uint32_t value, const std::vector<const char*>& names) {
  if (value < names.size()) return quoted(names[value]);
  return std::to_string(value);
}

std::string name(msg::VesselStatus v) {
  return enumName(v, {"VESSEL_ACTIVE", "VESSEL_COLLIDED", "VESSEL_LOST", "VESSEL_WAITING"});
}
std::string name(msg::HuntPhase v) {
  return enumName(v, {"PHASE_IDLE", "PHASE_APPROACH", "PHASE_PRE_FORM", "PHASE_ENCIRCLE",
                      "PHASE_CAPTURE", "PHASE_BLOCK", "PHASE_DONE"});
}
std::string name(msg::RunOutcome v) {
  return enumName(v, {"OUTCOME_RUNNING", "OUTCOME_CAPTURED", "OUTCOME_ESCAPED", "OUTCOME_TIMEOUT",
                      "OUTCOME_FAILED"});
}
std::string name(msg::TargetBehaviour v) { return enumName(v, {"TARGET_ROUTE", "TARGET_ESCAPE"}); }
std::string name(msg::CommandMode v) { return enumName(v, {"COMMAND_YAW_RATE", "COMMAND_HEADING"}); }
std::string name(msg::PlanStatus v) {
  return enumName(v, {"PLAN_NONE", "PLAN_FOUND", "PLAN_START_BLOCKED", "PLAN_GOAL_BLOCKED",
                      "PLAN_UNREACHABLE", "PLAN_BUDGET_EXHAUSTED", "PLAN_DIRECT"});
}
std::string name(msg::FixQuality v) {
  return enumName(v, {"FIX_NONE", "FIX_GNSS", "FIX_DGNSS", "FIX_RTK_FLOAT", "FIX_RTK_FIXED",
                      "FIX_DEAD_RECKONING", "FIX_SIMULATED"});
}
std::string name(msg::PositionFrame v) { return enumName(v, {"POSITION_LOCAL", "POSITION_WGS84"}); }

// Builds {"key":value,...} in field order.
class Object {
 public:
  Object& field(const char* key, const std::string& json_value) {
    text_ += (text_.size() > 1 ? "," : "") + quoted(key) + ":" + json_value;
    return *this;
  }
  std::string str() const { return text_ + "}"; }

 private:
  std::string text_ = "{";
};

template <class Item>
std::string array(const std::vector<Item>& items) {
  std::string text = "[";
  for (std::size_t i = 0; i < items.size(); ++i) text += (i ? "," : "") + toJson(items[i]);
  return text + "]";
}

}  // namespace

std::string toJson(const msg::Point2& p) {
  return Object().field("x_m", number(p.x_m())).field("y_m", number(p.y_m())).str();
}

std::string toJson(const msg::VesselState& s) {
  return Object()
      .field("vessel_id", number(static_cast<unsigned long long>(s.vessel_id())))
      .field("sim_time_ns", number(static_cast<long long>(s.sim_time_ns())))
      .field("tick", number(static_cast<unsigned long long>(s.tick())))
      .field("x_m", number(s.x_m()))
      .field("y_m", number(s.y_m()))
      .field("heading_rad", number(s.heading_rad()))
      .field("surge_mps", number(s.surge_mps()))
      .field("sway_mps", number(s.sway_mps()))
      .field("yaw_rate_radps", number(s.yaw_rate_radps()))
      .field("status", name(s.status()))
      .str();
}

std::string toJson(const msg::TargetState& s) {
  return Object()
      .field("sim_time_ns", number(static_cast<long long>(s.sim_time_ns())))
      .field("tick", number(static_cast<unsigned long long>(s.tick())))
      .field("x_m", number(s.x_m()))
      .field("y_m", number(s.y_m()))
      .field("heading_rad", number(s.heading_rad()))
      .field("surge_mps", number(s.surge_mps()))
      .field("sway_mps", number(s.sway_mps()))
      .field("yaw_rate_radps", number(s.yaw_rate_radps()))
      .field("behaviour", name(s.behaviour()))
      .field("evading", boolean(s.evading()))
      .str();
}

std::string toJson(const msg::ObstacleShape& s) {
  return Object()
      .field("name", quoted(s.name().to_string()))
      .field("is_circle", boolean(s.is_circle()))
      .field("vertices", array(s.vertices()))
      .field("centre", toJson(s.centre()))
      .field("radius_m", number(s.radius_m()))
      .field("inflation_m", number(s.inflation_m()))
      .str();
}

std::string toJson(const msg::ObstacleMap& m) {
  return Object()
      .field("scenario_name", quoted(m.scenario_name().to_string()))
      .field("bounds_min", toJson(m.bounds_min()))
      .field("bounds_max", toJson(m.bounds_max()))
      .field("expansion_coefficient", number(m.expansion_coefficient()))
      .field("safety_margin_m", number(m.safety_margin_m()))
      .field("true_obstacles", array(m.true_obstacles()))
      .field("planning_obstacles", array(m.planning_obstacles()))
      .field("origin", toJson(m.origin()))
      .str();
}

std::string toJson(const msg::GeoOrigin& o) {
  return Object()
      .field("valid", boolean(o.valid()))
      .field("lat_deg", number(o.lat_deg()))
      .field("lon_deg", number(o.lon_deg()))
      .str();
}

std::string toJson(const msg::VesselReport& r) {
  return Object()
      .field("vessel_id", number(static_cast<unsigned long long>(r.vessel_id())))
      .field("measurement_time_ns", number(static_cast<long long>(r.measurement_time_ns())))
      .field("fix_quality", name(r.fix_quality()))
      .field("position_frame", name(r.position_frame()))
      .field("x_m", number(r.x_m()))
      .field("y_m", number(r.y_m()))
      .field("lat_deg", number(r.lat_deg()))
      .field("lon_deg", number(r.lon_deg()))
      .field("horizontal_accuracy_m", number(r.horizontal_accuracy_m()))
      .field("heading_rad", number(r.heading_rad()))
      .field("course_rad", number(r.course_rad()))
      .field("speed_mps", number(r.speed_mps()))
      .field("yaw_rate_valid", boolean(r.yaw_rate_valid()))
      .field("yaw_rate_radps", number(r.yaw_rate_radps()))
      .str();
}

std::string toJson(const msg::RunStatus& s) {
  return Object()
      .field("sim_time_ns", number(static_cast<long long>(s.sim_time_ns())))
      .field("tick", number(static_cast<unsigned long long>(s.tick())))
      .field("outcome", name(s.outcome()))
      .field("capture_time_s", number(s.capture_time_s()))
      .field("collisions", number(static_cast<unsigned long long>(s.collisions())))
      .field("active_vessels", number(static_cast<unsigned long long>(s.active_vessels())))
      .field("lost_vessels", number(static_cast<unsigned long long>(s.lost_vessels())))
      .field("rejected_commands", number(static_cast<unsigned long long>(s.rejected_commands())))
      .field("min_vessel_target_distance_m", number(s.min_vessel_target_distance_m()))
      .field("finished", boolean(s.finished()))
      .str();
}

std::string toJson(const msg::FleetState& f) {
  return Object()
      .field("tick", number(static_cast<unsigned long long>(f.tick())))
      .field("sim_time_ns", number(static_cast<long long>(f.sim_time_ns())))
      .field("vessels", array(f.vessels()))
      .field("target", toJson(f.target()))
      .field("status", toJson(f.status()))
      .str();
}

std::string toJson(const msg::VesselCommand& c) {
  return Object()
      .field("vessel_id", number(static_cast<unsigned long long>(c.vessel_id())))
      .field("tick", number(static_cast<unsigned long long>(c.tick())))
      .field("mode", name(c.mode()))
      .field("surge_mps", number(c.surge_mps()))
      .field("yaw_rate_radps", number(c.yaw_rate_radps()))
      .field("heading_rad", number(c.heading_rad()))
      .str();
}

std::string toJson(const msg::PlannedPath& p) {
  return Object()
      .field("vessel_id", number(static_cast<unsigned long long>(p.vessel_id())))
      .field("tick", number(static_cast<unsigned long long>(p.tick())))
      .field("assignment_epoch", number(static_cast<unsigned long long>(p.assignment_epoch())))
      .field("status", name(p.status()))
      .field("length_m", number(p.length_m()))
      .field("waypoints", array(p.waypoints()))
      .str();
}

std::string toJson(const msg::Assignment& a) {
  return Object()
      .field("vessel_id", number(static_cast<unsigned long long>(a.vessel_id())))
      .field("tick", number(static_cast<unsigned long long>(a.tick())))
      .field("epoch", number(static_cast<unsigned long long>(a.epoch())))
      .field("phase", name(a.phase()))
      .field("slot", number(static_cast<unsigned long long>(a.slot())))
      .field("point", toJson(a.point()))
      .field("point_vx_mps", number(a.point_vx_mps()))
      .field("point_vy_mps", number(a.point_vy_mps()))
      .field("arrival_speed_mps", number(a.arrival_speed_mps()))
      .str();
}

std::string toJson(const msg::HuntStatus& h) {
  return Object()
      .field("tick", number(static_cast<unsigned long long>(h.tick())))
      .field("phase", name(h.phase()))
      .field("epoch", number(static_cast<unsigned long long>(h.epoch())))
      .field("strategy", quoted(h.strategy().to_string()))
      .field("formation_radius_m", number(h.formation_radius_m()))
      .field("formation_centre", toJson(h.formation_centre()))
      .field("assigned_vessels", number(static_cast<unsigned long long>(h.assigned_vessels())))
      .str();
}

}  // namespace usv::dds
