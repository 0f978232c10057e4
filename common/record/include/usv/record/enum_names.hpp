#pragma once
// The names of the IDL enumerations (idl/usv.idl), by ordinal: the run log's enum_names
// table and usv_topic's JSON lines spell them from here. DDS-free.

#include <vector>

namespace usv::record {

inline const std::vector<const char*> kVesselStatusNames = {"VESSEL_ACTIVE", "VESSEL_COLLIDED", "VESSEL_LOST",
                                                            "VESSEL_WAITING"};
inline const std::vector<const char*> kHuntPhaseNames = {
    "PHASE_IDLE", "PHASE_APPROACH", "PHASE_PRE_FORM", "PHASE_ENCIRCLE", "PHASE_CAPTURE", "PHASE_BLOCK", "PHASE_DONE"};
inline const std::vector<const char*> kRunOutcomeNames = {"OUTCOME_RUNNING", "OUTCOME_CAPTURED",
                                                          "OUTCOME_ESCAPED", "OUTCOME_TIMEOUT",
                                                          "OUTCOME_FAILED",  "OUTCOME_ALL_COLLIDED"};
inline const std::vector<const char*> kTargetBehaviourNames = {"TARGET_ROUTE", "TARGET_ESCAPE"};
inline const std::vector<const char*> kCommandModeNames = {"COMMAND_YAW_RATE", "COMMAND_HEADING"};
inline const std::vector<const char*> kPlanStatusNames = {
    "PLAN_NONE",  "PLAN_FOUND", "PLAN_START_BLOCKED", "PLAN_GOAL_BLOCKED", "PLAN_UNREACHABLE", "PLAN_BUDGET_EXHAUSTED",
    "PLAN_DIRECT"};
inline const std::vector<const char*> kFixQualityNames = {
    "FIX_NONE", "FIX_GNSS", "FIX_DGNSS", "FIX_RTK_FLOAT", "FIX_RTK_FIXED", "FIX_DEAD_RECKONING", "FIX_SIMULATED"};
inline const std::vector<const char*> kPositionFrameNames = {"POSITION_LOCAL", "POSITION_WGS84"};

struct IdlEnum {
  const char* name;
  const std::vector<const char*>& values;
};

/// Every IDL enumeration, in the order of the run log's enum_names table.
inline const IdlEnum kIdlEnums[] = {
    {"VesselStatus", kVesselStatusNames}, {"HuntPhase", kHuntPhaseNames},
    {"RunOutcome", kRunOutcomeNames},     {"TargetBehaviour", kTargetBehaviourNames},
    {"CommandMode", kCommandModeNames},   {"PlanStatus", kPlanStatusNames},
    {"FixQuality", kFixQualityNames},     {"PositionFrame", kPositionFrameNames},
};

}  // namespace usv::record
