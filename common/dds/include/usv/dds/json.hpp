#pragma once
// One-line JSON text of every topic type, for tools and logs (usv_topic echo), derived
// from the field lists of usv/dds/topic_fields.hpp. Enums are
// written by name (their number when unknown); non-finite doubles as the strings "NaN",
// "Infinity" and "-Infinity", so that a bad value from a bridge stays visible.

#include <string>

#include "usv/idl/usv.h"

namespace usv::dds {

std::string toJson(const msg::Point2& point);
std::string toJson(const msg::VesselState& state);
std::string toJson(const msg::TargetState& state);
std::string toJson(const msg::ObstacleShape& shape);
std::string toJson(const msg::ObstacleMap& map);
std::string toJson(const msg::RunStatus& status);
std::string toJson(const msg::VesselCommand& command);
std::string toJson(const msg::PlannedPath& path);
std::string toJson(const msg::Assignment& assignment);
std::string toJson(const msg::HuntStatus& status);
std::string toJson(const msg::FleetState& fleet);
std::string toJson(const msg::FleetAssignment& fleet);
std::string toJson(const msg::GeoOrigin& origin);
std::string toJson(const msg::VesselReport& report);

}  // namespace usv::dds
