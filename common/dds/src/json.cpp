#include "usv/dds/json.hpp"

#include <type_traits>
#include <vector>

#include "usv/dds/topic_fields.hpp"
#include "usv/json/writer.hpp"
#include "usv/record/enum_names.hpp"

namespace usv::dds {

namespace {

// An enumeration by name, by number when unknown.
void enumName(json::Writer& j, std::uint32_t value, const std::vector<const char*>& names) {
  if (value < names.size()) {
    j.value(names[value]);
  } else {
    j.value(static_cast<unsigned long long>(value));
  }
}

void put(json::Writer& j, msg::VesselStatus v) { enumName(j, v, record::kVesselStatusNames); }
void put(json::Writer& j, msg::HuntPhase v) { enumName(j, v, record::kHuntPhaseNames); }
void put(json::Writer& j, msg::RunOutcome v) { enumName(j, v, record::kRunOutcomeNames); }
void put(json::Writer& j, msg::TargetBehaviour v) { enumName(j, v, record::kTargetBehaviourNames); }
void put(json::Writer& j, msg::CommandMode v) { enumName(j, v, record::kCommandModeNames); }
void put(json::Writer& j, msg::PlanStatus v) { enumName(j, v, record::kPlanStatusNames); }
void put(json::Writer& j, msg::FixQuality v) { enumName(j, v, record::kFixQualityNames); }
void put(json::Writer& j, msg::PositionFrame v) { enumName(j, v, record::kPositionFrameNames); }

template <class T>
void put(json::Writer& j, const std::vector<T>& items);

template <std::size_t N>
void put(json::Writer& j, const eprosima::fastrtps::fixed_string<N>& text) {
  j.value(text.to_string());
}

// Numbers, booleans and nested types; a nested type is an object of its fields
// (topic_fields.hpp), in field order.
template <class T>
void put(json::Writer& j, const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    j.value(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    j.exact(value);
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    j.value(static_cast<long long>(value));
  } else if constexpr (std::is_integral_v<T>) {
    j.value(static_cast<unsigned long long>(value));
  } else {
    j.beginObject();
    visitFields(value, [&](const char* name, const auto& field) {
      j.key(name);
      put(j, field);
    });
    j.endObject();
  }
}

template <class T>
void put(json::Writer& j, const std::vector<T>& items) {
  j.beginArray();
  for (const T& item : items) put(j, item);
  j.endArray();
}

template <class Msg>
std::string lineOf(const Msg& message) {
  json::Writer j(json::Layout::kCompact);
  put(j, message);
  return j.str();
}

}  // namespace

std::string toJson(const msg::Point2& p) { return lineOf(p); }
std::string toJson(const msg::VesselState& s) { return lineOf(s); }
std::string toJson(const msg::TargetState& s) { return lineOf(s); }
std::string toJson(const msg::ObstacleShape& s) { return lineOf(s); }
std::string toJson(const msg::ObstacleMap& m) { return lineOf(m); }
std::string toJson(const msg::GeoOrigin& o) { return lineOf(o); }
std::string toJson(const msg::VesselReport& r) { return lineOf(r); }
std::string toJson(const msg::RunStatus& s) { return lineOf(s); }
std::string toJson(const msg::FleetState& f) { return lineOf(f); }
std::string toJson(const msg::FleetAssignment& f) { return lineOf(f); }
std::string toJson(const msg::VesselCommand& c) { return lineOf(c); }
std::string toJson(const msg::PlannedPath& p) { return lineOf(p); }
std::string toJson(const msg::Assignment& a) { return lineOf(a); }
std::string toJson(const msg::HuntStatus& h) { return lineOf(h); }

}  // namespace usv::dds
