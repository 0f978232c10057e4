#include "message_rows.hpp"

#include "usv/dds/topic_fields.hpp"
#include "usv/record/row_fields.hpp"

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

// Field by field, as the two field lists pair them (usv/dds/topic_fields.hpp,
// usv/record/row_fields.hpp).
template <class Row, class Msg>
Row rowOf(const Msg& m) {
  Row r;
  dds::copyFields(m, r);
  return r;
}

record::VesselStateRow toRow(const msg::VesselState& m) { return rowOf<record::VesselStateRow>(m); }
record::TargetStateRow toRow(const msg::TargetState& m) { return rowOf<record::TargetStateRow>(m); }
record::RunStatusRow toRow(const msg::RunStatus& m) { return rowOf<record::RunStatusRow>(m); }
record::VesselCommandRow toRow(const msg::VesselCommand& m) { return rowOf<record::VesselCommandRow>(m); }
record::AssignmentRow toRow(const msg::Assignment& m) { return rowOf<record::AssignmentRow>(m); }
record::HuntStatusRow toRow(const msg::HuntStatus& m) { return rowOf<record::HuntStatusRow>(m); }

record::PlannedPathRow toRow(const msg::PlannedPath& m) {
  record::PlannedPathRow r = rowOf<record::PlannedPathRow>(m);
  r.waypoints = points(m.waypoints());
  return r;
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
  record::VesselReportRow r = rowOf<record::VesselReportRow>(m);
  r.tick = tick;
  return r;
}

}  // namespace usv::recorder
