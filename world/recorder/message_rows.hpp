#pragma once
// IDL message -> run-log row, one overload per topic: a field-for-field copy, nothing
// validated (the log keeps what was sent, malformed or not).

#include "usv/idl/usv.h"
#include "usv/record/rows.hpp"

namespace usv::recorder {

record::VesselStateRow toRow(const msg::VesselState& m);
record::TargetStateRow toRow(const msg::TargetState& m);
record::RunStatusRow toRow(const msg::RunStatus& m);
record::VesselCommandRow toRow(const msg::VesselCommand& m);
record::PlannedPathRow toRow(const msg::PlannedPath& m);
record::AssignmentRow toRow(const msg::Assignment& m);
record::HuntStatusRow toRow(const msg::HuntStatus& m);
record::ObstacleMapRow toRow(const msg::ObstacleMap& m);
/// `tick`: the world's newest tick at receipt (a report carries none).
record::VesselReportRow toRow(const msg::VesselReport& m, std::uint64_t tick);

}  // namespace usv::recorder
