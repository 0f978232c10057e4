#include "usv/sim/world_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usv::sim {
namespace {
constexpr double kMaxSubstep_s = 0.01;  // integration sub-step inside one tick
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

const char* toString(VesselStatus status) {
  switch (status) {
    case VesselStatus::kActive: return "active";
    case VesselStatus::kCollided: return "collided";
    case VesselStatus::kLost: return "lost";
    case VesselStatus::kWaiting: return "waiting";
  }
  return "unknown";
}

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning: return "running";
    case Outcome::kCaptured: return "captured";
    case Outcome::kEscaped: return "escaped";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kFailed: return "failed";
    case Outcome::kAllCollided: return "all_collided";
  }
  return "unknown";
}

const char* toString(CollisionEvent::Kind kind) {
  switch (kind) {
    case CollisionEvent::Kind::kVesselObstacle: return "vessel-obstacle";
    case CollisionEvent::Kind::kVesselVessel: return "vessel-vessel";
    case CollisionEvent::Kind::kVesselTarget: return "vessel-target";
    case CollisionEvent::Kind::kTargetObstacle: return "target-obstacle";
  }
  return "unknown";
}

bool countsAgainstStrategy(CollisionEvent::Kind kind) { return kind != CollisionEvent::Kind::kTargetObstacle; }

CollisionCounts countByKind(const std::vector<CollisionEvent>& events) {
  CollisionCounts counts;
  for (const CollisionEvent& e : events) {
    switch (e.kind) {
      case CollisionEvent::Kind::kVesselObstacle: ++counts.vessel_obstacle; break;
      case CollisionEvent::Kind::kVesselVessel: ++counts.vessel_vessel; break;
      case CollisionEvent::Kind::kVesselTarget: ++counts.vessel_target; break;
      case CollisionEvent::Kind::kTargetObstacle: ++counts.target_obstacle; break;
    }
  }
  return counts;
}

WorldSimulator::WorldSimulator(const scenario::Scenario& scenario)
    : scenario_(scenario),
      step_s_(scenario.simulation.step_s),
      substeps_(std::max(1, static_cast<int>(std::ceil(scenario.simulation.step_s / kMaxSubstep_s - 1e-9)))),
      time_limit_ticks_(
          static_cast<std::uint64_t>(std::llround(scenario.simulation.time_limit_s / scenario.simulation.step_s))),
      true_world_(scenario.map.true_obstacles),
      vessel_hull_{scenario.vessel_limits.length_m, scenario.vessel_limits.beam_m},
      target_hull_{scenario.target.limits.length_m, scenario.target.limits.beam_m},
      target_controller_(scenario.target, scenario.map, scenario.vessel_limits.max_surge_mps),
      capture_(hunt::CaptureCriterion{scenario.hunt.capture_radius_m, scenario.hunt.capture_tolerance_m,
                                      scenario.hunt.max_angular_gap_rad, scenario.hunt.capture_hold_s},
               // Land as the target meets it: its hull's half-beam plus the map's safety margin.
               hunt::Shore{scenario.map.true_obstacles,
                           0.5 * scenario.target.limits.beam_m + scenario.map.safety_margin_m}) {
  for (const scenario::VesselSpec& spec : scenario.vessels) {
    SimVessel v;
    v.id = spec.id;
    v.state.position_m = spec.start_m;
    v.state.heading_rad = spec.start_heading_rad;
    v.min_obstacle_distance_m = kInf;
    v.min_vessel_distance_m = kInf;
    v.min_target_distance_m = kInf;
    v.external = spec.source == scenario::VesselSource::kExternal;
    vessels_.push_back(v);
  }
  std::sort(vessels_.begin(), vessels_.end(), [](const SimVessel& a, const SimVessel& b) { return a.id < b.id; });
  target_.position_m = scenario.target.start_m;
  target_.heading_rad = scenario.target.start_heading_rad;
  target_.surge_mps = scenario.target.speed_mps;
  least_separation_.distance_m = kInf;
  vessel_reach_m_ = 0.5 * std::hypot(scenario.vessel_limits.length_m, scenario.vessel_limits.beam_m);
  updateClearances();
}

std::int64_t WorldSimulator::simTime_ns() const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(tick_) * step_s_ * 1e9));
}

const SimVessel* WorldSimulator::findVessel(std::uint16_t id) const {
  for (const SimVessel& v : vessels_) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

std::size_t WorldSimulator::countWithStatus(VesselStatus status) const {
  return static_cast<std::size_t>(
      std::count_if(vessels_.begin(), vessels_.end(), [status](const SimVessel& v) { return v.status == status; }));
}

CommandResult WorldSimulator::applyCommand(std::uint16_t vessel_id, const dynamics::VesselCommand& command,
                                           std::string* reason) {
  auto it =
      std::find_if(vessels_.begin(), vessels_.end(), [vessel_id](const SimVessel& v) { return v.id == vessel_id; });
  if (it == vessels_.end()) {
    ++rejected_commands_;
    if (reason) *reason = "unknown vessel id " + std::to_string(vessel_id);
    return CommandResult::kUnknownVessel;
  }
  const dynamics::CommandCheck check = dynamics::checkCommand(command, scenario_.vessel_limits);
  if (check != dynamics::CommandCheck::kAccepted) {
    ++rejected_commands_;
    if (reason) *reason = std::string("vessel ") + std::to_string(vessel_id) + ": " + dynamics::describe(check);
    return CommandResult::kInvalid;
  }
  if (it->status == VesselStatus::kCollided || it->status == VesselStatus::kLost) {
    if (reason) *reason = std::string("vessel ") + std::to_string(vessel_id) + " is " + toString(it->status);
    return CommandResult::kVesselNotActive;
  }
  it->command = command;
  it->status = VesselStatus::kActive;
  return CommandResult::kAccepted;
}

bool WorldSimulator::markLost(std::uint16_t vessel_id, const std::string& reason) {
  for (SimVessel& v : vessels_) {
    if (v.id != vessel_id) continue;
    if (v.status == VesselStatus::kCollided || v.status == VesselStatus::kLost) return false;
    v.status = VesselStatus::kLost;
    v.command = dynamics::VesselCommand{};  // all stop
    if (v.times_lost++ == 0) {
      v.first_lost_s = simTime_s();
      v.first_lost_reason = reason;
    }
    return true;
  }
  return false;
}

std::vector<VesselLoss> WorldSimulator::lostVessels() const {
  std::vector<VesselLoss> lost;
  for (const SimVessel& v : vessels_) {
    if (v.times_lost == 0 || v.status == VesselStatus::kCollided) continue;
    lost.push_back({v.id, v.first_lost_s, v.first_lost_reason, v.times_lost, v.status});
  }
  std::stable_sort(lost.begin(), lost.end(),
                   [](const VesselLoss& a, const VesselLoss& b) { return a.first_lost_s < b.first_lost_s; });
  return lost;
}

void WorldSimulator::readmit(std::uint16_t vessel_id) {
  for (SimVessel& v : vessels_) {
    if (v.id == vessel_id && v.status == VesselStatus::kLost) v.status = VesselStatus::kActive;
  }
}

bool WorldSimulator::setMeasuredState(std::uint16_t vessel_id, const dynamics::VesselState& state) {
  for (SimVessel& v : vessels_) {
    if (v.id != vessel_id) continue;
    if (!v.external || v.status == VesselStatus::kCollided) return false;
    v.path_length_m += geom::distance(v.state.position_m, state.position_m);
    v.state = state;
    if (v.status == VesselStatus::kWaiting) v.status = VesselStatus::kActive;
    return true;
  }
  return false;
}

void WorldSimulator::step() {
  if (outcome_ != Outcome::kRunning) return;
  const double dt = step_s_ / substeps_;

  std::vector<geom::Vec2> usv_positions;
  for (const SimVessel& v : vessels_) {
    if (v.status == VesselStatus::kActive || v.status == VesselStatus::kWaiting)
      usv_positions.push_back(v.state.position_m);
  }
  const dynamics::VesselCommand target_command =
      target_collided_ ? dynamics::VesselCommand{}
                       : target_controller_.decide(target_, usv_positions, &target_evading_);

  for (SimVessel& v : vessels_) {
    if (v.external) continue;  // it moves itself: setMeasuredState
    // Collided and lost vessels drift to a stop under the all-stop command.
    const dynamics::VesselCommand command = v.status == VesselStatus::kActive ? v.command : dynamics::VesselCommand{};
    const geom::Vec2 before = v.state.position_m;
    // A collided hull is aground or wrecked: it stays where it hit. Every other hull, lost
    // ones too, is carried by the current.
    const dynamics::CurrentField& water =
        v.status == VesselStatus::kCollided ? still_water_ : scenario_.environment.current;
    for (int i = 0; i < substeps_; ++i) {
      v.state = dynamics::stepInCurrent(v.state, command, scenario_.vessel_limits, dt, water);
    }
    v.path_length_m += geom::distance(before, v.state.position_m);
  }
  const dynamics::CurrentField& target_water = target_collided_ ? still_water_ : scenario_.environment.current;
  for (int i = 0; i < substeps_; ++i) {
    target_ = dynamics::stepInCurrent(target_, target_command, scenario_.target.limits, dt, target_water);
  }
  ++tick_;

  updateClearances();
  detectCollisions();
  decideOutcome();
}

// Hull-to-hull distances are exact (FCL) where they can matter: a pair of USVs whose
// circumscribed circles are farther apart than both of their least distances so far cannot
// touch nor lower either, so it is skipped (at 48 USVs most of the 1128 pairs).
void WorldSimulator::updateClearances() {
  current_min_target_distance_m_ = kInf;
  contacts_.resize(vessels_.size());
  for (std::size_t i = 0; i < vessels_.size(); ++i) {
    SimVessel& v = vessels_[i];
    TickContacts& contact = contacts_[i];
    contact.touching_later_vessels.clear();
    contact.obstacle = true_world_.nearestToHull(poseOf(v.state), vessel_hull_);
    if (contact.obstacle) v.min_obstacle_distance_m = std::min(v.min_obstacle_distance_m, contact.obstacle->distance_m);
    contact.target_distance_m =
        collision::CollisionWorld::hullDistance(poseOf(v.state), vessel_hull_, poseOf(target_), target_hull_);
    v.min_target_distance_m = std::min(v.min_target_distance_m, contact.target_distance_m);
    if (v.status == VesselStatus::kActive || v.status == VesselStatus::kWaiting) {
      current_min_target_distance_m_ = std::min(current_min_target_distance_m_, contact.target_distance_m);
    }
    for (std::size_t j = i + 1; j < vessels_.size(); ++j) {
      SimVessel& w = vessels_[j];
      const double lower_bound = geom::distance(v.state.position_m, w.state.position_m) - 2.0 * vessel_reach_m_;
      if (lower_bound > 0.0 && lower_bound >= std::max(v.min_vessel_distance_m, w.min_vessel_distance_m)) continue;
      const double d =
          collision::CollisionWorld::hullDistance(poseOf(v.state), vessel_hull_, poseOf(w.state), vessel_hull_);
      v.min_vessel_distance_m = std::min(v.min_vessel_distance_m, d);
      w.min_vessel_distance_m = std::min(w.min_vessel_distance_m, d);
      if (d < least_separation_.distance_m) least_separation_ = {d, v.id, w.id, simTime_s()};
      if (d <= 0.0) contact.touching_later_vessels.push_back(j);
    }
  }
}

void WorldSimulator::detectCollisions() {
  const double now = simTime_s();
  auto collide = [&](SimVessel& v, CollisionEvent::Kind kind, std::string other) {
    collisions_.push_back({kind, now, v.id, std::move(other), v.status == VesselStatus::kLost});
    v.status = VesselStatus::kCollided;
    v.command = dynamics::VesselCommand{};
    v.state.surge_mps = 0.0;
    v.state.yaw_rate_radps = 0.0;
  };
  for (std::size_t i = 0; i < vessels_.size(); ++i) {
    SimVessel& v = vessels_[i];
    if (v.status == VesselStatus::kCollided) continue;
    const TickContacts& contact = contacts_[i];
    if (contact.obstacle && contact.obstacle->distance_m <= 0.0) {
      collide(v, CollisionEvent::Kind::kVesselObstacle, true_world_.obstacle(contact.obstacle->index).name());
      continue;
    }
    if (contact.target_distance_m <= 0.0) {
      collide(v, CollisionEvent::Kind::kVesselTarget, "target");
      continue;
    }
    for (std::size_t j : contact.touching_later_vessels) {
      SimVessel& w = vessels_[j];
      if (w.status == VesselStatus::kCollided) continue;
      collide(v, CollisionEvent::Kind::kVesselVessel, "vessel " + std::to_string(w.id));
      collide(w, CollisionEvent::Kind::kVesselVessel, "vessel " + std::to_string(v.id));
      break;
    }
  }
  if (!target_collided_) {
    if (const auto hit = true_world_.hullCollision(poseOf(target_), target_hull_)) {
      collisions_.push_back({CollisionEvent::Kind::kTargetObstacle, now, 0, true_world_.obstacle(*hit).name(), false});
      target_collided_ = true;
      target_.surge_mps = 0.0;
      target_.yaw_rate_radps = 0.0;
    }
  }
}

void WorldSimulator::decideOutcome() {
  std::vector<geom::Vec2> hunters;
  for (const SimVessel& v : vessels_) {
    if (v.status == VesselStatus::kActive) hunters.push_back(v.state.position_m);
  }
  if (capture_.update(simTime_s(), target_.position_m, hunters)) {
    outcome_ = Outcome::kCaptured;
    return;
  }
  const geom::Aabb& b = scenario_.map.bounds;
  const geom::Vec2 p = target_.position_m;
  const double margin = scenario_.simulation.boundary_margin_m;
  if (p.x <= b.min.x + margin || p.x >= b.max.x - margin || p.y <= b.min.y + margin || p.y >= b.max.y - margin) {
    outcome_ = Outcome::kEscaped;
    return;
  }
  if (countWithStatus(VesselStatus::kActive) + countWithStatus(VesselStatus::kWaiting) == 0) {
    // Collisions are the strategy's own doing and end a valid hunt; a lost vessel is a fault.
    outcome_ = countWithStatus(VesselStatus::kLost) == 0 ? Outcome::kAllCollided : Outcome::kFailed;
    return;
  }
  if (tick_ >= time_limit_ticks_) outcome_ = Outcome::kTimeout;
}

}  // namespace usv::sim
