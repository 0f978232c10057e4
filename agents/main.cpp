// usv_agent: one USV. Plans to its assigned virtual structure point and steers there.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include "vessel_guidance.hpp"
#include "usv/dds/obstacle_convert.hpp"
#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/node/convert.hpp"
#include "usv/cli/process.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/tick_client.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/node/dds_main.hpp"

namespace usv {
namespace {

constexpr std::size_t kMaxPublishedWaypoints = 2048;  // PlannedPath.waypoints bound

class AgentNode {
 public:
  AgentNode(const scenario::Scenario& scenario, std::uint16_t id, dds::Participant& participant, bool expect_recorder)
      : participant_(participant),
        scenario_(scenario),
        id_(id),
        client_(participant, clientOptions(scenario, id, expect_recorder)),
        paths_(participant, scenario.vessels.size()) {}

  /// Exit code: 0 when the run finished or a stop was asked for, 3 when the world
  /// vanished, 1 when no map came.
  int run() {
    node::TickWait wait = client_.waitForMap();
    if (wait == node::TickWait::kReady) {
      buildPlanner(dds::fromMessage(*client_.map()));
      std::uint64_t next_tick = 0;
      // Lock-step: tick k is complete once the own state and the assignment of tick k are
      // here; real time: the newest state.
      while ((wait = client_.waitForTick(next_tick)) == node::TickWait::kReady) {
        answer(client_.tick());
        next_tick = client_.tick() + 1;
      }
    }
    // The process leaves without a DDS teardown: readers still owed the last samples get
    // them repaired first.
    if (wait == node::TickWait::kFinished) {
      participant_.withdrawReaders();  // the final status is here: nothing more to read
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(2000);
      client_.waitForAcknowledgmentsUntil(deadline);
      paths_.waitForAcknowledgmentsUntil(deadline);
    }
    std::cout << "agent " << id_ << ": " << node::toString(wait) << "; " << (guidance_ ? guidance_->plansMade() : 0)
              << " plan(s), " << commands_sent_ << " command(s)" << std::endl;
    std::cout << "usv-stats: samples_received=" << client_.samplesReceived() << std::endl;
    if (const std::string refused = client_.refusalSummary(); !refused.empty()) {
      std::cout << "agent " << id_ << ": trust: " << refused << std::endl;
    }
    if (wait == node::TickWait::kWorldGone) {
      std::cerr << "agent " << id_ << ": the world left without a final status; stopping: " << client_.worldGoneReason()
                << "\n";
      return 3;
    }
    if (!guidance_ && wait != node::TickWait::kStopped) {
      std::cerr << "agent " << id_ << ": the run ended before the obstacle map arrived\n";
      return 1;
    }
    return 0;
  }

 private:
  /// The states on the bus carry velocities through the water (docs/topics.md); the
  /// follower works over ground: add the scenario's current at the hull.
  geom::Vec2 overGround(const dynamics::VesselState& s) const {
    const dynamics::CurrentField& current = scenario_.environment.current;
    return current.none() ? s.velocity_mps() : s.velocity_mps() + current.at(s.position_m);
  }

  static node::TickClientOptions clientOptions(const scenario::Scenario& s, std::uint16_t id, bool expect_recorder) {
    node::TickClientOptions o;
    o.first_answer_readers = expect_recorder ? 2 : 1;  // the world's command reader, and the recorder's
    for (const auto& v : s.vessels) o.vessel_ids.push_back(v.id);
    o.lock_step = s.simulation.mode == scenario::TimeMode::kLockStep;
    o.own_vessel = id;
    o.wait_for_assignment = true;
    o.want_map = true;
    o.last_tick = node::lastPossibleTick(s);
    return o;
  }

  void buildPlanner(const dds::ObstacleMapData& map) {
    guidance_ = std::make_unique<VesselGuidance>(scenario_, map);
    std::cout << "agent " << id_ << ": map '" << map.scenario_name << "' with " << map.planning_obstacles.size()
              << " planning obstacle(s)" << std::endl;
  }

  void answer(std::uint64_t tick) {
    const msg::VesselState* own = client_.vessel(id_);
    guidance::FollowerOutput out = guidance_->idle();
    const bool in_hunt =
        own != nullptr && (own->status() == msg::VESSEL_ACTIVE || own->status() == msg::VESSEL_WAITING);
    // Nothing may escape a control tick: a planning failure stops the vessel, logged.
    if (in_hunt) {
      try {
        if (const auto& assignment = client_.assignment()) {
          out = guidance_->steer(id_, node::vesselStateFromMessage(*own),
                                 static_cast<double>(own->sim_time_ns()) * 1e-9, *assignment, client_.fleet());
          if (out.replanned) publishPath(tick, assignment->epoch());
        }
      } catch (const std::exception& e) {
        std::cerr << "agent " << id_ << ": tick " << tick << ": " << e.what() << "; holding still\n";
        out = guidance_->idle();
      }
    }
    client_.answer(node::toMessage(id_, tick, out.command));
    ++commands_sent_;
  }

  void publishPath(std::uint64_t tick, std::uint32_t epoch) {
    const guidance::PlannedPath& path = guidance_->path();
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

  dds::Participant participant_;
  const scenario::Scenario& scenario_;
  std::uint16_t id_;
  node::TickClient client_;
  dds::Publisher<dds::PlannedPathTopic> paths_;
  std::unique_ptr<VesselGuidance> guidance_;
  std::uint64_t commands_sent_ = 0;
};

int runAgent(int argc, char** argv) {
  return node::runDdsProcess(
      "usv_agent", argc, argv, [&](std::vector<std::string>& args, const dds::DdsOptions& dds_options) {
        cli::CommandLine cli("usv_agent",
                             "One USV: plans a path (grid A* with the turning-radius smoother) to the virtual\n"
                             "structure point the coordinator assigns it, and steers along it within the\n"
                             "vessel's limits, keeping clear of the other USVs and the target.");
        cli.option("id", "N", "vessel id, as listed in the scenario")
            .option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
            .flag("expect-recorder",
                  "lock-step: the first command waits until the recorder's command reader has matched too\n"
                  "(commands are volatile: one matched later misses them; run.sh passes it when recording)")
            .epilogue(
                "reads:   usv/fleet_state, usv/fleet_assignment (its own entry), usv/obstacle_map\n"
                "writes:  usv/vessel_command, usv/planned_path\n\n" +
                dds::ddsFlagsHelp());
        if (!cli.parse(args)) return 0;
        const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
        const auto id = static_cast<std::uint16_t>(cli.integer("id", 1, 65535));
        if (scenario.findVessel(id) == nullptr) {
          throw cli::UsageError("usv_agent: --id " + std::to_string(id) + " is not a vessel of " +
                                scenario.source_file);
        }
        dds::Participant participant(
            node::forTimeMode(dds::withDefaultIdentity(dds_options, "agent-" + std::to_string(id)),
                              scenario.simulation.mode),
            "usv_agent_" + std::to_string(id));
        AgentNode agent(scenario, id, participant, cli.has("expect-recorder"));
        dds::endProcessWithoutTeardown(agent.run());
      });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runAgent(argc, argv); }
