// usv_coordinator: assigns every active vessel its virtual structure point.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>

#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/hunt/coordinator.hpp"
#include "usv/hunt/paper_coordinator.hpp"
#include "usv/node/json.hpp"
#include "usv/planner/planner.hpp"
#include "usv/node/cli.hpp"
#include "usv/node/convert.hpp"
#include "usv/node/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;

class CoordinatorNode {
 public:
  CoordinatorNode(const scenario::Scenario& scenario, dds::Participant& participant, const std::string& out_dir)
      : scenario_(scenario),
        client_(participant, clientOptions(scenario)),
        assignments_(participant, scenario.vessels.size()),
        hunt_status_(participant, scenario.vessels.size()),
        strategy_(makeStrategy()) {
    for (const auto& v : scenario.vessels) ids_.push_back(v.id);
    if (!out_dir.empty()) {
      // A coordinator restarted mid-run carries the log on.
      const std::string path = out_dir + "/assignments.csv";
      const bool resumed = std::ifstream(path).peek() != std::ifstream::traits_type::eof();
      assignment_log_.open(path, std::ios::app);
      if (!assignment_log_) throw std::runtime_error("cannot write " + path);
      if (!resumed) assignment_log_ << "tick,sim_time_s,epoch,phase,vessel_id,slot,point_x_m,point_y_m\n";
    }
  }

  /// Exit code: 0 when the run finished or a stop was asked for, 3 when the world vanished.
  int run() {
    std::uint64_t next_tick = 0;
    std::uint64_t ticks = 0;
    node::TickWait wait;
    // In lock-step each assignment is computed from the states of one tick alone; a
    // coordinator started mid-run picks the hunt up at the newest tick.
    while ((wait = client_.waitForTick(next_tick)) == node::TickWait::kReady) {
      publishFor(client_.tick());
      next_tick = client_.tick() + 1;
      ++ticks;
    }
    std::cout << "coordinator: " << node::toString(wait) << " after tick " << (next_tick == 0 ? 0 : next_tick - 1)
              << " (" << ticks << " tick(s) processed), epoch " << last_epoch_ << std::endl;
    std::cout << "usv-stats: samples_received=" << client_.samplesReceived() << std::endl;
    if (const std::string refused = client_.refusalSummary(); !refused.empty()) {
      std::cout << "coordinator: trust: " << refused << std::endl;
    }
    if (wait == node::TickWait::kWorldGone) {
      std::cerr << "coordinator: the world left without a final status; stopping\n";
      return 3;
    }
    return 0;
  }

 private:
  static node::TickClientOptions clientOptions(const scenario::Scenario& s) {
    node::TickClientOptions o;
    for (const auto& v : s.vessels) o.vessel_ids.push_back(v.id);
    o.lock_step = s.simulation.mode == scenario::TimeMode::kLockStep;
    o.last_tick = node::lastPossibleTick(s);
    return o;
  }

  std::unique_ptr<hunt::HuntStrategy> makeStrategy() {
    const scenario::HuntConfig& h = scenario_.hunt;
    if (h.strategy != scenario::Strategy::kPaper) {
      // The baselines share the approaching method's points; apf differs in how agents steer.
      return std::make_unique<hunt::ApproachCoordinator>(hunt::ApproachSettings{h.capture_radius_m, h.reassign_period_s, 0.1});
    }
    hunt::PaperSettings p;
    p.u_array = {h.u_array.a_m, h.u_array.b_m, h.u_array.eta, h.u_array.lambda_m};
    p.v_ship_mps = scenario_.cruise_speed_mps;
    p.encircle_radius_m = h.encircle_radius_m;
    p.capture_radius_m = h.capture_radius_m;
    p.slot_tolerance_m = h.slot_tolerance_m;
    p.ring_tolerance_m = h.ring_tolerance_m;
    p.settle_s = h.settle_s;
    p.encircle_trigger_m = h.encircle_trigger_m;
    p.ambush_margin_s = h.ambush_margin_s;
    p.ring_margin_s = h.ring_margin_s;
    p.boundary_alert_m = h.boundary_alert_m;
    p.pre_form_limit_s = h.pre_form_limit_s;
    p.prediction_horizon_s = h.prediction_horizon_s;
    p.reassign_period_s = h.reassign_period_s;
    p.block_gap_rad = h.block_gap_deg * geom::kPi / 180.0;
    p.block_step_rad = h.block_step_deg * geom::kPi / 180.0;
    p.block_min_s = h.block_min_s;
    p.block_max_s = h.block_max_s;
    p.bounds = scenario_.map.bounds;
    p.expanded_obstacles = scenario_.map.planning_obstacles;
    p.slot_separation_m = h.min_vessel_separation_m;
    // Land as the world's capture test sees it (the target's half-beam plus the safety margin).
    p.shore = {scenario_.map.true_obstacles, 0.5 * scenario_.target.limits.beam_m + scenario_.map.safety_margin_m};
    // Time to a slot along the planner's path; the same planner as the agents', planning
    // to completion so that lock-step runs repeat exactly.
    planner::PlannerOptions options;
    options.now_ms = [] { return 0.0; };
    options.validate_with_fcl = false;
    planner_ = std::make_unique<planner::Planner>(scenario_.map.bounds, scenario_.map.true_obstacles,
                                                  scenario_.map.planning_obstacles, scenario_.planner, options);
    return std::make_unique<hunt::PaperCoordinator>(p, [this](std::uint16_t, geom::Vec2 from, geom::Vec2 to) {
      return travelTime(from, to);
    });
  }

  double travelTime(geom::Vec2 from, geom::Vec2 to) {
    const double v = scenario_.cruise_speed_mps;
    const double straight = geom::distance(from, to);
    planner::PlanRequest request;
    request.start = from;
    request.goal = to;
    request.method = planner::Method::kAStar;  // the length is what counts here
    planner_->plan(request, plan_);
    // Unplannable slots (inside an island, out of the map) cost as a long detour.
    return plan_.ok() ? plan_.path.length() / v : 3.0 * straight / v + 60.0;
  }

  void publishFor(std::uint64_t tick) {
    const msg::TargetState& t = client_.fleet().target();
    hunt::TargetSnapshot target;
    target.position_m = {t.x_m(), t.y_m()};
    target.heading_rad = t.heading_rad();
    target.velocity_mps = node::targetStateFromMessage(t).velocity_mps();
    std::vector<hunt::VesselSnapshot> active;
    for (std::uint16_t id : ids_) {
      const msg::VesselState* s = client_.vessel(id);
      if (s == nullptr) continue;
      if (s->status() == msg::VESSEL_ACTIVE || s->status() == msg::VESSEL_WAITING) {
        active.push_back({id, {s->x_m(), s->y_m()}});
      }
    }
    const double sim_time_s = static_cast<double>(t.sim_time_ns()) * 1e-9;
    const hunt::CoordinatorOutput out = strategy_->update(sim_time_s, target, active);
    for (const hunt::SlotAssignment& a : out.assignments) {
      assignments_.write(node::toMessage(a, out.phase, out.epoch, tick));
    }
    if (out.epoch != last_epoch_ || out.phase != last_phase_) {
      std::cout << "coordinator: t=" << sim_time_s << " s phase " << hunt::toString(out.phase) << " epoch "
                << out.epoch << " (" << active.size() << " vessel(s)):";
      for (const auto& a : out.assignments) std::cout << " " << a.vessel_id << "->slot " << a.slot;
      std::cout << std::endl;
      if (assignment_log_) {
        for (const auto& a : out.assignments) {
          assignment_log_ << tick << "," << sim_time_s << "," << out.epoch << "," << hunt::toString(out.phase) << ","
                          << a.vessel_id << "," << a.slot << "," << a.point.position_m.x << "," << a.point.position_m.y
                          << "\n";
        }
        assignment_log_.flush();
      }
      last_epoch_ = out.epoch;
      last_phase_ = out.phase;
    }
    msg::HuntStatus status;
    status.tick(tick);
    status.phase(node::toMessage(out.phase));
    status.epoch(out.epoch);
    status.strategy(scenario::toString(scenario_.hunt.strategy));
    status.formation_radius_m(out.formation_radius_m);
    msg::Point2 centre;
    centre.x_m(out.formation_centre_m.x);
    centre.y_m(out.formation_centre_m.y);
    status.formation_centre(centre);
    status.assigned_vessels(static_cast<std::uint16_t>(out.assignments.size()));
    hunt_status_.write(status);
  }

  const scenario::Scenario& scenario_;
  node::TickClient client_;
  dds::Publisher<dds::AssignmentTopic> assignments_;
  dds::Publisher<dds::HuntStatusTopic> hunt_status_;
  std::unique_ptr<planner::Planner> planner_;
  planner::PlanResult plan_;
  std::unique_ptr<hunt::HuntStrategy> strategy_;
  std::vector<std::uint16_t> ids_;
  std::uint32_t last_epoch_ = 0;
  hunt::Phase last_phase_ = hunt::Phase::kIdle;
  std::ofstream assignment_log_;
};

int runCoordinator(int argc, char** argv) {
  node::installStopHandlers();
  return node::runProcess("usv_coordinator", [&] {
    std::vector<std::string> args = node::toArgs(argc, argv);
    const dds::DdsOptions dds_options = dds::takeDdsFlags(args);
    node::CommandLine cli("usv_coordinator",
                          "Assigns each active USV its virtual structure point every tick: the paper's hunt\n"
                          "(U-shaped ambush, encircling and capture circles, blocking fan) or a baseline's\n"
                          "ring; re-solves the assignment (Hungarian) when the fleet or the phase changes.");
    cli.option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
        .option("out", "DIR", "run folder for assignments.csv (none when empty)", "")
        .epilogue("reads:   usv/fleet_state\n"
                  "writes:  usv/assignment, usv/hunt_status\n\n" +
                  dds::ddsFlagsHelp());
    if (!cli.parse(args)) return 0;
    const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
    dds::Participant participant(node::forTimeMode(dds_options, scenario.simulation.mode), "usv_coordinator");
    CoordinatorNode coordinator(scenario, participant, cli.text("out"));
    const int status = coordinator.run();
    node::exitIfTeardownHangs(status);
    return status;
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runCoordinator(argc, argv); }
