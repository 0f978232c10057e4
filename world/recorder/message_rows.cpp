#include "message_rows.hpp"

#include "usv/dds/topic_fields.hpp"
#include "usv/record/row_fields.hpp"

namespace usv::recorder {
namespace {

// Field by field, as the two field lists pair them (usv/dds/topic_fields.hpp,
// usv/record/row_fields.hpp).
template <class Row, class Msg>
Row rowOf(const Msg& m) {
  Row r;
  dds::copyFields(m, r);
  return r;
}

}  // namespace

record::VesselStateRow toRow(const msg::VesselState& m) { return rowOf<record::VesselStateRow>(m); }
record::TargetStateRow toRow(const msg::TargetState& m) { return rowOf<record::TargetStateRow>(m); }
record::RunStatusRow toRow(const msg::RunStatus& m) { return rowOf<record::RunStatusRow>(m); }
record::VesselCommandRow toRow(const msg::VesselCommand& m) { return rowOf<record::VesselCommandRow>(m); }
record::AssignmentRow toRow(const msg::Assignment& m) { return rowOf<record::AssignmentRow>(m); }
record::HuntStatusRow toRow(const msg::HuntStatus& m) { return rowOf<record::HuntStatusRow>(m); }
record::PlannedPathRow toRow(const msg::PlannedPath& m) { return rowOf<record::PlannedPathRow>(m); }
record::ObstacleMapRow toRow(const msg::ObstacleMap& m) { return rowOf<record::ObstacleMapRow>(m); }

record::VesselReportRow toRow(const msg::VesselReport& m, std::uint64_t tick) {
  record::VesselReportRow r = rowOf<record::VesselReportRow>(m);
  r.tick = tick;
  return r;
}

}  // namespace usv::recorder
