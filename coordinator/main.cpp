// usv_coordinator: assigns every active vessel its virtual structure point.
#include <chrono>
#include <iostream>

#include "usv/dds/options.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/publisher.hpp"
#include "usv/hunt/coordinator.hpp"
#include "usv/node/cli.hpp"
#include "usv/node/convert.hpp"
#include "usv/node/shutdown.hpp"
#include "usv/node/world_view.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;

class CoordinatorNode {
 public:
  CoordinatorNode(const scenario::Scenario& scenario, dds::Participant& participant)
      : scenario_(scenario),
        view_(participant, scenario.vessels.size()),
        assignments_(participant, scenario.vessels.size()),
        hunt_status_(participant, scenario.vessels.size()),
        coordinator_(hunt::ApproachSettings{scenario.hunt.capture_radius_m, scenario.hunt.reassign_period_s, 0.1}) {
    for (const auto& v : scenario.vessels) ids_.push_back(v.id);
  }

  int run() {
    const bool lock_step = scenario_.simulation.mode == scenario::TimeMode::kLockStep;
    std::uint64_t next_tick = 0;
    while (!node::stopRequested()) {
      if (lock_step) {
        // Vessel states of tick k come in one by one: wait for all of them, so that the
        // assignment of tick k depends on tick k alone.
        if (!view_.waitForTick(next_tick, ids_, milliseconds(200), nullptr)) {
          if (view_.finished()) break;
          continue;
        }
      } else if (!view_.waitForNews(milliseconds(200))) {
        if (view_.finished()) break;
        continue;
      }
      if (view_.finished()) break;
      const std::uint64_t tick = view_.target()->tick();
      publishFor(tick);
      next_tick = tick + 1;
    }
    std::cout << "coordinator: done after tick " << (next_tick == 0 ? 0 : next_tick - 1) << ", epoch "
              << last_epoch_ << std::endl;
    return 0;
  }

 private:
  void publishFor(std::uint64_t tick) {
    const msg::TargetState& t = *view_.target();
    hunt::TargetSnapshot target;
    target.position_m = {t.x_m(), t.y_m()};
    target.heading_rad = t.heading_rad();
    target.velocity_mps = node::targetStateFromMessage(t).velocity_mps();
    std::vector<hunt::VesselSnapshot> active;
    for (std::uint16_t id : ids_) {
      const msg::VesselState* s = view_.vessel(id);
      if (s == nullptr) continue;
      if (s->status() == msg::VESSEL_ACTIVE || s->status() == msg::VESSEL_WAITING) {
        active.push_back({id, {s->x_m(), s->y_m()}});
      }
    }
    const double sim_time_s = static_cast<double>(t.sim_time_ns()) * 1e-9;
    const hunt::CoordinatorOutput out = coordinator_.update(sim_time_s, target, active);
    for (const hunt::SlotAssignment& a : out.assignments) {
      assignments_.write(node::toMessage(a, out.phase, out.epoch, tick));
    }
    if (out.epoch != last_epoch_) {
      std::cout << "coordinator: t=" << sim_time_s << " s epoch " << out.epoch << " (" << active.size()
                << " vessel(s)):";
      for (const auto& a : out.assignments) std::cout << " " << a.vessel_id << "->slot " << a.slot;
      std::cout << std::endl;
      last_epoch_ = out.epoch;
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
  node::WorldView view_;
  dds::Publisher<dds::AssignmentTopic> assignments_;
  dds::Publisher<dds::HuntStatusTopic> hunt_status_;
  hunt::ApproachCoordinator coordinator_;
  std::vector<std::uint16_t> ids_;
  std::uint32_t last_epoch_ = 0;
};

int runCoordinator(int argc, char** argv) {
  node::installStopHandlers();
  try {
    std::vector<std::string> args = node::toArgs(argc, argv);
    const dds::DdsOptions dds_options = dds::takeDdsFlags(args);
    node::CommandLine cli("usv_coordinator",
                          "Assigns each active USV a virtual structure point about the target and publishes\n"
                          "it every tick; re-solves the assignment when the fleet changes.");
    cli.option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
        .epilogue("reads:   usv/vessel_state, usv/target_state, usv/run_status\n"
                  "writes:  usv/assignment, usv/hunt_status\n\n" +
                  dds::ddsFlagsHelp());
    if (!cli.parse(args)) return 0;
    const scenario::Scenario scenario = scenario::loadScenario(cli.text("scenario"));
    dds::Participant participant(dds_options, "usv_coordinator");
    CoordinatorNode coordinator(scenario, participant);
    return coordinator.run();
  } catch (const node::UsageError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "usv_coordinator: " << e.what() << "\n";
    return 2;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "usv_coordinator: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "usv_coordinator: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runCoordinator(argc, argv); }
