#pragma once
// Conversion between the IDL messages and the domain types, one place per message family.
// Messages from outside (bridges) may hold anything: the from-message direction reports
// malformed content instead of passing it on.

#include <cstdint>
#include <optional>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/hunt/coordinator.hpp"
#include "usv/idl/usv.h"
#include "usv/sim/world_simulator.hpp"

namespace usv::node {

msg::VesselState toMessage(const sim::SimVessel& vessel, std::uint64_t tick, std::int64_t sim_time_ns);
dynamics::VesselState vesselStateFromMessage(const msg::VesselState& message);
sim::VesselStatus statusFromMessage(msg::VesselStatus status);

msg::TargetState targetToMessage(const dynamics::VesselState& target, scenario::TargetBehaviour behaviour, bool evading,
                                 std::uint64_t tick, std::int64_t sim_time_ns);
dynamics::VesselState targetStateFromMessage(const msg::TargetState& message);

msg::VesselCommand toMessage(std::uint16_t vessel_id, std::uint64_t tick, const dynamics::VesselCommand& command);
/// nullopt when the mode is not one of the CommandMode values.
std::optional<dynamics::VesselCommand> commandFromMessage(const msg::VesselCommand& message);

msg::HuntPhase toMessage(hunt::Phase phase);
hunt::Phase phaseFromMessage(msg::HuntPhase phase);
msg::Assignment toMessage(const hunt::SlotAssignment& assignment, hunt::Phase phase, std::uint32_t epoch,
                          std::uint64_t tick);

msg::RunOutcome toMessage(sim::Outcome outcome);
/// The world's usv/fleet_state of its current tick, every field as the world process
/// publishes it (docs/topics.md), written into `fleet`, whose vessel list is reused.
void fillFleetState(const sim::WorldSimulator& world, scenario::TargetBehaviour behaviour, bool finished,
                    msg::FleetState& fleet);
/// The content of usv/obstacle_map the world publishes for a scenario.
dds::ObstacleMapData obstacleMapOf(const scenario::Scenario& scenario);
const char* outcomeName(msg::RunOutcome outcome);

}  // namespace usv::node
