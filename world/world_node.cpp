#include "world_node.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "usv/dds/obstacle_convert.hpp"
#include "usv/node/convert.hpp"
#include "usv/node/json.hpp"
#include "usv/node/shutdown.hpp"

namespace usv::world {
namespace {
using std::chrono::milliseconds;

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::uint16_t> vesselIds(const scenario::Scenario& s) {
  std::vector<std::uint16_t> ids;
  for (const auto& v : s.vessels) ids.push_back(v.id);
  return ids;
}
}  // namespace

WorldNode::WorldNode(const scenario::Scenario& scenario, dds::Participant& participant, WorldNodeOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      world_(scenario),
      vessel_states_(participant, scenario.vessels.size()),
      target_states_(participant, scenario.vessels.size()),
      run_statuses_(participant, scenario.vessels.size()),
      obstacle_map_(participant, scenario.vessels.size()),
      hunt_statuses_(participant, scenario.vessels.size()),
      commands_(participant, scenario.vessels.size(),
                dds::ReaderOptions{[this](const dds::LivelinessEvent& event) {
                                     if (event.alive) return;
                                     const std::lock_guard<std::mutex> lock(lost_mutex_);
                                     for (dds::InstanceKey key : event.keys) liveliness_lost_.push_back(key);
                                   },
                                   4096}),
      trajectory_(options_.out_dir + "/trajectory.csv"),
      distances_(options_.out_dir + "/distances.csv", 0.5) {
  summary_.scenario_name = scenario.name;
  summary_.scenario_file = scenario.source_file;
  summary_.seed = scenario.seed;
  summary_.time_mode = scenario::toString(scenario.simulation.mode);
}

double WorldNode::wallSeconds() const { return steadySeconds() - start_wall_s_; }

void WorldNode::publishMap() {
  dds::ObstacleMapData map;
  map.scenario_name = scenario_.name;
  map.bounds_min = scenario_.map.bounds.min;
  map.bounds_max = scenario_.map.bounds.max;
  map.expansion_coefficient = scenario_.map.expansion_coefficient;
  map.safety_margin_m = scenario_.map.safety_margin_m;
  map.true_obstacles = scenario_.map.true_obstacles;
  map.planning_obstacles = scenario_.map.planning_obstacles;
  obstacle_map_.write(dds::toMessage(map));
}

void WorldNode::publishTick(bool finished) {
  const std::uint64_t tick = world_.tick();
  const std::int64_t time_ns = world_.simTime_ns();
  for (const sim::SimVessel& v : world_.vessels()) vessel_states_.write(node::toMessage(v, tick, time_ns));
  target_states_.write(node::targetToMessage(world_.target(), scenario_.target.behaviour, world_.targetEvading(),
                                             tick, time_ns));
  msg::RunStatus status;
  status.sim_time_ns(time_ns);
  status.tick(tick);
  status.outcome(node::toMessage(world_.outcome()));
  status.capture_time_s(world_.captureTime_s().value_or(-1.0));
  status.collisions(static_cast<std::uint32_t>(world_.collisions().size()));
  status.active_vessels(static_cast<std::uint16_t>(world_.countWithStatus(sim::VesselStatus::kActive)));
  status.lost_vessels(static_cast<std::uint16_t>(world_.countWithStatus(sim::VesselStatus::kLost)));
  status.rejected_commands(world_.rejectedCommands());
  status.min_vessel_target_distance_m(world_.currentMinTargetDistance_m());
  status.finished(finished);
  run_statuses_.write(status);
}

void WorldNode::takeCommands(sim::LockStepGate* gate) {
  const double now = steadySeconds();
  for (const msg::VesselCommand& m : commands_.takeAll()) {
    // In lock-step a command answers one tick; in real time the newest one applies.
    if (gate != nullptr && m.tick() != world_.tick()) {
      if (m.tick() > world_.tick()) {
        world_.countRejectedCommand();
        std::cerr << "world: refused command for tick " << m.tick() << " from vessel " << m.vessel_id()
                  << ": that tick has not been published\n";
      } else {
        ++stale_commands_;
      }
      continue;
    }
    std::string why;
    const auto command = node::commandFromMessage(m);
    sim::CommandResult result = sim::CommandResult::kInvalid;
    if (!command) {
      why = "vessel " + std::to_string(m.vessel_id()) + ": unknown command mode " + std::to_string(static_cast<unsigned>(m.mode()));
      world_.countRejectedCommand();
    } else {
      result = world_.applyCommand(m.vessel_id(), *command, &why);
    }
    if (result == sim::CommandResult::kInvalid || result == sim::CommandResult::kUnknownVessel) {
      std::cerr << "world: rejected command at tick " << world_.tick() << ": " << why << "\n";
    }
    // A refused answer is still an answer: the vessel keeps its last valid command.
    if (gate != nullptr && result != sim::CommandResult::kUnknownVessel) gate->recordAnswer(m.vessel_id(), m.tick(), now);
  }
}

void WorldNode::markLost(std::uint16_t id, const std::string& reason, sim::LockStepGate* gate) {
  const sim::SimVessel* v = world_.findVessel(id);
  if (v == nullptr || v->status == sim::VesselStatus::kLost) return;
  world_.markLost(id);
  if (gate != nullptr) gate->markLost(id);
  summary_.lost.push_back({id, world_.simTime_s(), reason});
  std::cout << "world: vessel " << id << " lost (" << reason << ") at t=" << world_.simTime_s() << " s" << std::endl;
}

void WorldNode::handleLostAgents(sim::LockStepGate* gate, double now_s) {
  std::deque<std::uint16_t> lost;
  {
    const std::lock_guard<std::mutex> lock(lost_mutex_);
    lost.swap(liveliness_lost_);
  }
  for (std::uint16_t id : lost) markLost(id, "liveliness", gate);
  if (gate != nullptr) {
    for (std::uint16_t id : gate->silentFor(scenario_.simulation.agent_silence_timeout_s, now_s)) {
      markLost(id, "silent", gate);
    }
  }
}

void WorldNode::noteHuntPhase() {
  for (const msg::HuntStatus& h : hunt_statuses_.takeAll()) {
    const std::string phase = hunt::toString(node::phaseFromMessage(h.phase()));
    if (phase != last_phase_) {
      last_phase_ = phase;
      // The coordinator's tick says when the phase began.
      summary_.phase_changes.push_back({static_cast<double>(h.tick()) * scenario_.simulation.step_s, phase});
    }
  }
}

void WorldNode::printProgress(bool force) {
  const double wall = wallSeconds();
  if (!force && wall - last_progress_wall_s_ < options_.progress_interval_s) return;
  last_progress_wall_s_ = wall;
  char line[256];
  std::snprintf(line, sizeof line,
                "t=%7.1f s  tick=%6llu  phase=%-9s  outcome=%-8s  active=%zu lost=%zu  nearest USV-target=%6.1f m  "
                "collisions=%zu  speed-up=x%.1f",
                world_.simTime_s(), static_cast<unsigned long long>(world_.tick()),
                last_phase_.empty() ? "-" : last_phase_.c_str(), sim::toString(world_.outcome()),
                world_.countWithStatus(sim::VesselStatus::kActive), world_.countWithStatus(sim::VesselStatus::kLost),
                world_.currentMinTargetDistance_m(), world_.collisions().size(),
                wall > 0 ? world_.simTime_s() / wall : 0.0);
  std::cout << line << std::endl;
}

bool WorldNode::startUp(sim::LockStepGate& gate) {
  // Every agent answers tick 0 once it has the map, the states and its assignment.
  const double deadline = steadySeconds() + scenario_.simulation.startup_timeout_s;
  double next_report = steadySeconds() + 5.0;
  while (!gate.complete(0)) {
    if (node::stopRequested()) return false;
    takeCommands(&gate);
    handleLostAgents(nullptr, steadySeconds());  // liveliness only: silence is judged after start-up
    {
      const std::lock_guard<std::mutex> lock(lost_mutex_);
      liveliness_lost_.clear();
    }
    noteHuntPhase();
    const double now = steadySeconds();
    if (now >= deadline) break;
    if (now >= next_report) {
      std::cout << "world: waiting for " << gate.waitingFor(0).size() << " agent(s) to join" << std::endl;
      next_report = now + 5.0;
    }
    commands_.waitForData(milliseconds(20));
  }
  for (std::uint16_t id : gate.waitingFor(0)) markLost(id, "never joined", &gate);
  return gate.liveCount() > 0;
}

void WorldNode::runLockStep() {
  sim::LockStepGate gate(vesselIds(scenario_), steadySeconds());
  if (!startUp(gate)) {
    summary_.failure = node::stopRequested() ? "stopped before start" : "no agent joined within simulation.startup_timeout_s";
    return;
  }
  std::cout << "world: " << gate.liveCount() << " agent(s) joined; lock-step run starts" << std::endl;
  gate.tickPublished(steadySeconds());  // the wait for stragglers at start-up is not silence
  while (world_.outcome() == sim::Outcome::kRunning && !node::stopRequested()) {
    takeCommands(&gate);
    handleLostAgents(&gate, steadySeconds());
    if (!gate.complete(world_.tick())) {
      commands_.waitForData(milliseconds(5));
      continue;
    }
    world_.step();
    trajectory_.append(world_);
    distances_.append(world_);
    noteHuntPhase();
    if (world_.outcome() == sim::Outcome::kRunning) publishTick(false);
    gate.tickPublished(steadySeconds());
    printProgress(false);
  }
}

void WorldNode::runRealTime() {
  const double step = scenario_.simulation.step_s;
  const double publish_period = 1.0 / scenario_.simulation.state_rate_hz;
  double next_step = steadySeconds();
  double next_publish = next_step;
  while (world_.outcome() == sim::Outcome::kRunning && !node::stopRequested()) {
    takeCommands(nullptr);
    handleLostAgents(nullptr, steadySeconds());
    noteHuntPhase();
    const double now = steadySeconds();
    if (now >= next_step) {
      world_.step();
      trajectory_.append(world_);
      distances_.append(world_);
      next_step += step;
      if (now >= next_publish) {
        publishTick(false);
        next_publish += publish_period;
      }
      printProgress(false);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(next_step - now, 0.005)));
  }
}

int WorldNode::run() {
  start_wall_s_ = steadySeconds();
  publishMap();
  trajectory_.append(world_);
  distances_.append(world_);
  publishTick(false);
  std::cout << "world: scenario '" << scenario_.name << "', " << scenario_.vessels.size() << " vessel(s), "
            << scenario::toString(scenario_.simulation.mode) << " mode, step " << scenario_.simulation.step_s
            << " s, limit " << scenario_.simulation.time_limit_s << " s" << std::endl;

  if (scenario_.simulation.mode == scenario::TimeMode::kLockStep) runLockStep();
  else runRealTime();

  noteHuntPhase();
  if (node::stopRequested() && world_.outcome() == sim::Outcome::kRunning && summary_.failure.empty()) {
    summary_.failure = "stopped by a signal";
  }
  publishTick(true);
  printProgress(true);
  summary_.wall_time_s = wallSeconds();
  node::writeFileAtomically(options_.out_dir + "/result.json", resultJson(world_, summary_));
  std::cout << "world: outcome " << (summary_.failure.empty() ? sim::toString(world_.outcome()) : "failed");
  if (world_.captureTime_s()) std::cout << " at t=" << *world_.captureTime_s() << " s";
  if (!summary_.failure.empty()) std::cout << " (" << summary_.failure << ")";
  std::cout << "; " << world_.collisions().size() << " collision(s); " << stale_commands_
            << " late command(s); result in " << options_.out_dir << "/result.json" << std::endl;
  // Let every reader get the final status before the participant goes away.
  run_statuses_.waitForAcknowledgments(milliseconds(2000));
  return 0;
}

}  // namespace usv::world
