#include "usv/node/convert.hpp"

namespace usv::node {

namespace {
// VesselState and TargetState carry the same motion fields.
template <class Message>
dynamics::VesselState motionOf(const Message& m) {
  dynamics::VesselState s;
  s.position_m = {m.x_m(), m.y_m()};
  s.heading_rad = m.heading_rad();
  s.surge_mps = m.surge_mps();
  s.sway_mps = m.sway_mps();
  s.yaw_rate_radps = m.yaw_rate_radps();
  return s;
}

msg::VesselStatus toMessage(sim::VesselStatus status) {
  switch (status) {
    case sim::VesselStatus::kActive: return msg::VESSEL_ACTIVE;
    case sim::VesselStatus::kCollided: return msg::VESSEL_COLLIDED;
    case sim::VesselStatus::kLost: return msg::VESSEL_LOST;
    case sim::VesselStatus::kWaiting: return msg::VESSEL_WAITING;
  }
  return msg::VESSEL_LOST;
}
}  // namespace

sim::VesselStatus statusFromMessage(msg::VesselStatus status) {
  switch (status) {
    case msg::VESSEL_ACTIVE: return sim::VesselStatus::kActive;
    case msg::VESSEL_COLLIDED: return sim::VesselStatus::kCollided;
    case msg::VESSEL_WAITING: return sim::VesselStatus::kWaiting;
    case msg::VESSEL_LOST: break;
  }
  return sim::VesselStatus::kLost;
}

msg::VesselState toMessage(const sim::SimVessel& vessel, std::uint64_t tick, std::int64_t sim_time_ns) {
  msg::VesselState m;
  m.vessel_id(vessel.id);
  m.sim_time_ns(sim_time_ns);
  m.tick(tick);
  m.x_m(vessel.state.position_m.x);
  m.y_m(vessel.state.position_m.y);
  m.heading_rad(vessel.state.heading_rad);
  m.surge_mps(vessel.state.surge_mps);
  m.sway_mps(vessel.state.sway_mps);
  m.yaw_rate_radps(vessel.state.yaw_rate_radps);
  m.status(toMessage(vessel.status));
  return m;
}

dynamics::VesselState vesselStateFromMessage(const msg::VesselState& m) { return motionOf(m); }

void fillFleetState(const sim::WorldSimulator& world, scenario::TargetBehaviour behaviour, bool finished,
                    msg::FleetState& fleet) {
  const std::uint64_t tick = world.tick();
  const std::int64_t time_ns = world.simTime_ns();
  std::vector<msg::VesselState>& vessels = fleet.vessels();
  vessels.clear();
  for (const sim::SimVessel& v : world.vessels()) vessels.push_back(toMessage(v, tick, time_ns));
  fleet.target(targetToMessage(world.target(), behaviour, world.targetEvading(), tick, time_ns));
  msg::RunStatus& status = fleet.status();
  status.sim_time_ns(time_ns);
  status.tick(tick);
  status.outcome(toMessage(world.outcome()));
  status.capture_time_s(world.captureTime_s().value_or(-1.0));
  status.collisions(static_cast<std::uint32_t>(world.collisions().size()));
  status.active_vessels(static_cast<std::uint16_t>(world.countWithStatus(sim::VesselStatus::kActive)));
  status.lost_vessels(static_cast<std::uint16_t>(world.countWithStatus(sim::VesselStatus::kLost)));
  status.rejected_commands(world.rejectedCommands());
  status.min_vessel_target_distance_m(world.currentMinTargetDistance_m());
  status.finished(finished);
  fleet.tick(tick);
  fleet.sim_time_ns(time_ns);
}

msg::TargetState targetToMessage(const dynamics::VesselState& target, scenario::TargetBehaviour behaviour, bool evading,
                                 std::uint64_t tick, std::int64_t sim_time_ns) {
  msg::TargetState m;
  m.sim_time_ns(sim_time_ns);
  m.tick(tick);
  m.x_m(target.position_m.x);
  m.y_m(target.position_m.y);
  m.heading_rad(target.heading_rad);
  m.surge_mps(target.surge_mps);
  m.sway_mps(target.sway_mps);
  m.yaw_rate_radps(target.yaw_rate_radps);
  m.behaviour(behaviour == scenario::TargetBehaviour::kRoute ? msg::TARGET_ROUTE : msg::TARGET_ESCAPE);
  m.evading(evading);
  return m;
}

dynamics::VesselState targetStateFromMessage(const msg::TargetState& m) { return motionOf(m); }

msg::VesselCommand toMessage(std::uint16_t vessel_id, std::uint64_t tick, const dynamics::VesselCommand& command) {
  msg::VesselCommand m;
  m.vessel_id(vessel_id);
  m.tick(tick);
  m.mode(command.mode == dynamics::VesselCommand::Mode::kYawRate ? msg::COMMAND_YAW_RATE : msg::COMMAND_HEADING);
  m.surge_mps(command.surge_mps);
  m.yaw_rate_radps(command.yaw_rate_radps);
  m.heading_rad(command.heading_rad);
  return m;
}

std::optional<dynamics::VesselCommand> commandFromMessage(const msg::VesselCommand& m) {
  dynamics::VesselCommand c;
  switch (m.mode()) {
    case msg::COMMAND_YAW_RATE: c.mode = dynamics::VesselCommand::Mode::kYawRate; break;
    case msg::COMMAND_HEADING: c.mode = dynamics::VesselCommand::Mode::kHeading; break;
    default: return std::nullopt;
  }
  c.surge_mps = m.surge_mps();
  c.yaw_rate_radps = m.yaw_rate_radps();
  c.heading_rad = m.heading_rad();
  return c;
}

msg::HuntPhase toMessage(hunt::Phase phase) {
  switch (phase) {
    case hunt::Phase::kIdle: return msg::PHASE_IDLE;
    case hunt::Phase::kApproach: return msg::PHASE_APPROACH;
    case hunt::Phase::kPreForm: return msg::PHASE_PRE_FORM;
    case hunt::Phase::kEncircle: return msg::PHASE_ENCIRCLE;
    case hunt::Phase::kCapture: return msg::PHASE_CAPTURE;
    case hunt::Phase::kBlock: return msg::PHASE_BLOCK;
    case hunt::Phase::kDone: return msg::PHASE_DONE;
  }
  return msg::PHASE_IDLE;
}

hunt::Phase phaseFromMessage(msg::HuntPhase phase) {
  switch (phase) {
    case msg::PHASE_APPROACH: return hunt::Phase::kApproach;
    case msg::PHASE_PRE_FORM: return hunt::Phase::kPreForm;
    case msg::PHASE_ENCIRCLE: return hunt::Phase::kEncircle;
    case msg::PHASE_CAPTURE: return hunt::Phase::kCapture;
    case msg::PHASE_BLOCK: return hunt::Phase::kBlock;
    case msg::PHASE_DONE: return hunt::Phase::kDone;
    case msg::PHASE_IDLE: break;
  }
  return hunt::Phase::kIdle;
}

msg::Assignment toMessage(const hunt::SlotAssignment& a, hunt::Phase phase, std::uint32_t epoch, std::uint64_t tick) {
  msg::Assignment m;
  m.vessel_id(a.vessel_id);
  m.tick(tick);
  m.epoch(epoch);
  m.phase(toMessage(phase));
  m.slot(static_cast<std::uint16_t>(a.slot));
  msg::Point2 p;
  p.x_m(a.point.position_m.x);
  p.y_m(a.point.position_m.y);
  m.point(p);
  m.point_vx_mps(a.point.velocity_mps.x);
  m.point_vy_mps(a.point.velocity_mps.y);
  m.arrival_speed_mps(geom::norm(a.point.velocity_mps));
  return m;
}

dds::ObstacleMapData obstacleMapOf(const scenario::Scenario& scenario) {
  dds::ObstacleMapData map;
  map.scenario_name = scenario.name;
  map.bounds_min = scenario.map.bounds.min;
  map.bounds_max = scenario.map.bounds.max;
  map.expansion_coefficient = scenario.map.expansion_coefficient;
  map.safety_margin_m = scenario.map.safety_margin_m;
  map.true_obstacles = scenario.map.true_obstacles;
  map.planning_obstacles = scenario.map.planning_obstacles;
  map.origin = scenario.map.origin;
  return map;
}

msg::RunOutcome toMessage(sim::Outcome outcome) {
  switch (outcome) {
    case sim::Outcome::kRunning: return msg::OUTCOME_RUNNING;
    case sim::Outcome::kCaptured: return msg::OUTCOME_CAPTURED;
    case sim::Outcome::kEscaped: return msg::OUTCOME_ESCAPED;
    case sim::Outcome::kTimeout: return msg::OUTCOME_TIMEOUT;
    case sim::Outcome::kFailed: return msg::OUTCOME_FAILED;
    case sim::Outcome::kAllCollided: return msg::OUTCOME_ALL_COLLIDED;
  }
  return msg::OUTCOME_FAILED;
}

const char* outcomeName(msg::RunOutcome outcome) {
  switch (outcome) {
    case msg::OUTCOME_RUNNING: return "running";
    case msg::OUTCOME_CAPTURED: return "captured";
    case msg::OUTCOME_ESCAPED: return "escaped";
    case msg::OUTCOME_TIMEOUT: return "timeout";
    case msg::OUTCOME_FAILED: return "failed";
    case msg::OUTCOME_ALL_COLLIDED: return "all_collided";
  }
  return "failed";
}

}  // namespace usv::node
