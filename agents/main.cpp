// usv_agent: one USV. Plans to its assigned virtual structure point and steers there.
#include <chrono>
#include <iostream>
#include <memory>

#include "planner_path_source.hpp"
#include "usv/dds/obstacle_convert.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/guidance/apf_follower.hpp"
#include "usv/guidance/formation_follower.hpp"
#include "usv/node/cli.hpp"
#include "usv/node/convert.hpp"
#include "usv/node/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/world_view.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxPublishedWaypoints = 2048;  // PlannedPath.waypoints bound

guidance::FollowerConfig followerConfig(const scenario::Scenario& s) {
  guidance::FollowerConfig c;
  c.cruise_speed_mps = s.cruise_speed_mps;
  c.limits = s.vessel_limits;
  c.turning_radius_m = s.planner.turning_radius_m;
  c.look_ahead_m = std::max(2.0 * s.planner.resolution_m, 1.2 * s.planner.turning_radius_m);
  c.station_radius_m = 3.0 * s.planner.turning_radius_m;
  c.heading_gain_per_s = s.vessel_limits.heading_gain_per_s;
  c.min_separation_m = s.hunt.min_vessel_separation_m;
  return c;
}

class AgentNode {
 public:
  AgentNode(const scenario::Scenario& scenario, std::uint16_t id, dds::Participant& participant)
      : scenario_(scenario),
        id_(id),
        view_(participant, scenario.vessels.size()),
        assignments_(participant, scenario.vessels.size()),
        obstacle_map_(participant, scenario.vessels.size()),
        commands_(participant, scenario.vessels.size()),
        paths_(participant, scenario.vessels.size()) {
    for (const auto& v : scenario.vessels) ids_.push_back(v.id);
  }

  int run() {
    commands_.assertLiveliness();
    if (!receiveMap()) return node::stopRequested() ? 0 : 1;
    const bool lock_step = scenario_.simulation.mode == scenario::TimeMode::kLockStep;
    std::uint64_t next_tick = 0;
    while (!node::stopRequested()) {
      const bool ready = lock_step ? view_.waitForTick(next_tick, ids_, milliseconds(200), keepAlive())
                                   : view_.waitForNews(milliseconds(200));
      if (view_.finished()) break;
      if (!ready) {
        keepCommandAlive();
        continue;
      }
      const std::uint64_t tick = view_.target()->tick();
      answer(tick, lock_step);
      next_tick = tick + 1;
    }
    std::cout << "agent " << id_ << ": done; " << follower_->plansMade() << " plan(s), " << commands_sent_
              << " command(s)" << std::endl;
    return 0;
  }

 private:
  std::function<void()> keepAlive() {
    return [this] { keepCommandAlive(); };
  }

  /// While waiting for the next tick: repeat the last answer (a command written before the
  /// world's reader had matched ours is lost for good, being volatile; the world ignores a
  /// repeat of an answered tick), which also keeps the writer's liveliness.
  void keepCommandAlive() {
    if (last_command_) commands_.write(*last_command_);
    else commands_.assertLiveliness();
  }

  bool receiveMap() {
    const auto deadline = Clock::now() + std::chrono::duration<double>(scenario_.simulation.startup_timeout_s);
    while (!node::stopRequested() && Clock::now() < deadline) {
      for (const msg::ObstacleMap& m : obstacle_map_.takeAll()) {
        const dds::ObstacleMapData map = dds::fromMessage(m);
        planning_world_ = std::make_unique<collision::CollisionWorld>(map.planning_obstacles);
        planner_ = makePathSource(scenario_, map);
        follower_ = std::make_unique<guidance::FormationFollower>(followerConfig(scenario_), *planner_, *planning_world_);
        if (scenario_.hunt.strategy == scenario::Strategy::kApf) {
          const scenario::ApfConfig& a = scenario_.hunt.apf;
          apf_ = std::make_unique<guidance::ApfFollower>(
              guidance::ApfParams{a.attraction_gain_per_s, a.obstacle_influence_m, a.obstacle_gain_mps, a.vessel_gain_mps},
              followerConfig(scenario_), *planning_world_);
        }
        std::cout << "agent " << id_ << ": map '" << map.scenario_name << "' with " << map.planning_obstacles.size()
                  << " planning obstacle(s)" << std::endl;
        return true;
      }
      commands_.assertLiveliness();
      obstacle_map_.waitForData(milliseconds(100));
    }
    if (!node::stopRequested()) std::cerr << "agent " << id_ << ": no obstacle map within the start-up timeout\n";
    return false;
  }

  /// The assignment computed from `tick`; in real time (or when the coordinator is
  /// late beyond reason) the newest one.
  std::optional<msg::Assignment> assignmentFor(std::uint64_t tick, bool lock_step) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(0.5 * scenario_.simulation.agent_silence_timeout_s);
    auto next_keep_alive = Clock::now() + milliseconds(100);
    for (;;) {
      assignments_.takeAll();  // the latest-per-vessel table is what we read; keep the queue empty
      const auto latest = assignments_.latest(id_);
      if (latest && (!lock_step || latest->tick() >= tick)) return latest;
      if (node::stopRequested() || Clock::now() >= deadline) return latest;
      if (Clock::now() >= next_keep_alive) {
        keepCommandAlive();
        next_keep_alive = Clock::now() + milliseconds(100);
        view_.poll();
        if (view_.finished()) return latest;
      }
      assignments_.waitForData(milliseconds(2));
    }
  }

  void answer(std::uint64_t tick, bool lock_step) {
    const msg::VesselState* own = view_.vessel(id_);
    guidance::FollowerOutput out = follower_->idle();
    const bool in_hunt = own != nullptr && (own->status() == msg::VESSEL_ACTIVE || own->status() == msg::VESSEL_WAITING);
    // Nothing may escape a control tick: a planning failure stops the vessel, logged.
    if (in_hunt) {
      try {
      if (const auto assignment = assignmentFor(tick, lock_step)) {
        guidance::FollowerInput input;
        input.sim_time_s = static_cast<double>(own->sim_time_ns()) * 1e-9;
        input.own = node::vesselStateFromMessage(*own);
        input.point_m = {assignment->point().x_m(), assignment->point().y_m()};
        input.point_velocity_mps = {assignment->point_vx_mps(), assignment->point_vy_mps()};
        for (const auto& [other_id, state] : view_.vessels()) {
          if (other_id == id_) continue;
          const dynamics::VesselState s = node::vesselStateFromMessage(state);
          input.neighbours.push_back({s.position_m, s.velocity_mps()});
        }
        const dynamics::VesselState target = node::targetStateFromMessage(*view_.target());
        input.neighbours.push_back({target.position_m, target.velocity_mps()});
        // Every formation of the approaching method is centred on the target.
        input.formation_centre = guidance::Neighbour{target.position_m, target.velocity_mps()};
        out = apf_ ? apf_->update(input) : follower_->update(input);
        if (out.replanned) publishPath(tick, assignment->epoch());
      }
    } catch (const std::exception& e) {
      std::cerr << "agent " << id_ << ": tick " << tick << ": " << e.what() << "; holding still\n";
      out = follower_->idle();
    }
    }
    last_command_ = node::toMessage(id_, tick, out.command);
    commands_.write(*last_command_);
    ++commands_sent_;
  }

  void publishPath(std::uint64_t tick, std::uint32_t epoch) {
    const guidance::PlannedPath& path = follower_->path();
    msg::PlannedPath m;
    m.vessel_id(id_);
    m.tick(tick);
    m.assignment_epoch(epoch);
    m.status(toMessage(path.status));
    m.length_m(path.length_m);
    const std::size_t stride = path.points.size() / kMaxPublishedWaypoints + 1;
    std::vector<msg::Point2> waypoints;
    for (std::size_t i = 0; i < path.points.size(); i += stride) waypoints.push_back(point(path.points[i]));
    if (!path.points.empty() && (path.points.size() - 1) % stride != 0 && waypoints.size() < kMaxPublishedWaypoints) {
      waypoints.push_back(point(path.points.back()));
    }
    m.waypoints(std::move(waypoints));
    paths_.write(m);
  }

  static msg::Point2 point(geom::Vec2 p) {
    msg::Point2 m;
    m.x_m(p.x);
    m.y_m(p.y);
    return m;
  }

  static msg::PlanStatus toMessage(guidance::PathStatus status) {
    switch (status) {
      case guidance::PathStatus::kFound: return msg::PLAN_FOUND;
      case guidance::PathStatus::kDirect: return msg::PLAN_DIRECT;
      case guidance::PathStatus::kStartBlocked: return msg::PLAN_START_BLOCKED;
      case guidance::PathStatus::kGoalBlocked: return msg::PLAN_GOAL_BLOCKED;
      case guidance::PathStatus::kUnreachable: return msg::PLAN_UNREACHABLE;
      case guidance::PathStatus::kBudgetExhausted: return msg::PLAN_BUDGET_EXHAUSTED;
    }
    return msg::PLAN_NONE;
  }

  const scenario::Scenario& scenario_;
  std::uint16_t id_;
  std::vector<std::uint16_t> ids_;
  node::WorldView view_;
  dds::Subscriber<dds::AssignmentTopic> assignments_;
  dds::Subscriber<dds::ObstacleMapTopic> obstacle_map_;
  dds::Publisher<dds::VesselCommandTopic> commands_;
  dds::Publisher<dds::PlannedPathTopic> paths_;
  std::unique_ptr<collision::CollisionWorld> planning_world_;
  std::unique_ptr<guidance::PathSource> planner_;
  std::unique_ptr<guidance::FormationFollower> follower_;
  std::unique_ptr<guidance::ApfFollower> apf_;  // the apf baseline steers by the field alone
  std::uint64_t commands_sent_ = 0;
  std::optional<msg::VesselCommand> last_command_;
};

int runAgent(int argc, char** argv) {
  node::installStopHandlers();
  return node::runProcess("usv_agent", [&] {
    std::vector<std::string> args = node::toArgs(argc, argv);
    const dds::DdsOptions dds_options = dds::takeDdsFlags(args);
    node::CommandLine cli("usv_agent",
                          "One USV: plans a path (grid A* with the turning-radius smoother) to the virtual\n"
                          "structure point the coordinator assigns it, and steers along it within the\n"
                          "vessel's limits, keeping clear of the other USVs and the target.");
    cli.option("id", "N", "vessel id, as listed in the scenario")
        .option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
        .epilogue("reads:   usv/vessel_state, usv/target_state, usv/run_status, usv/assignment, usv/obstacle_map\n"
                  "writes:  usv/vessel_command, usv/planned_path\n\n" +
                  dds::ddsFlagsHelp());
    if (!cli.parse(args)) return 0;
    const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
    const auto id = static_cast<std::uint16_t>(cli.integer("id", 1, 65535));
    if (scenario.findVessel(id) == nullptr) {
      throw node::UsageError("usv_agent: --id " + std::to_string(id) + " is not a vessel of " + scenario.source_file);
    }
    dds::Participant participant(dds_options, "usv_agent_" + std::to_string(id));
    AgentNode agent(scenario, id, participant);
    const int status = agent.run();
    node::exitIfTeardownHangs(status);
    return status;
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runAgent(argc, argv); }
