// tick_bench: what one lock-step tick costs in computation alone. Plays a scenario in one
// process, without DDS, the way the processes of a lock-step run do it (the world's fleet
// state of tick k -> the coordinator's assignments of tick k -> every agent's command of
// tick k -> the world steps to k + 1, through the same message types and conversions), and
// times each part per tick: the world's step and fleet message, the coordinator's update,
// every agent's follower (planner included). Beside swarm_bench's wall per tick of a real
// run it says how much of a tick is the work and how much the transport.
// Writes JSON and a Markdown table and prints both. Not a ctest test.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_hunt.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/dds/obstacle_convert.hpp"
#include "usv/json/writer.hpp"
#include "usv/node/convert.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/sim/world_simulator.hpp"
#include "vessel_guidance.hpp"

namespace {

namespace msg = usv::msg;
using Clock = std::chrono::steady_clock;

constexpr const char* kSummary =
    "What one lock-step tick costs in computation alone: plays each scenario in one process\n"
    "without DDS (fleet state -> coordinator -> every agent's follower -> world step, through\n"
    "the messages and conversions the processes use) and times each part per tick.";

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Spread {
  double mean = NAN, median = NAN, p99 = NAN, max = NAN;
};

Spread spreadOf(std::vector<double> values) {
  Spread s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.median = values[values.size() / 2];
  s.p99 = values[std::min(values.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(values.size())))];
  s.max = values.back();
  return s;
}

struct CaseResult {
  std::string scenario_file;
  std::size_t vessels = 0;
  std::uint64_t ticks = 0;
  double step_s = 0.0;
  std::string outcome;
  std::optional<double> capture_time_s;
  Spread world_ms;                // step + the fleet message of the new tick
  Spread coordinator_ms;          // ScenarioHunt::update + the assignment messages
  Spread agent_ms;                // one agent's steer, over every agent and tick
  Spread agents_sum_ms;           // all agents of one tick
  Spread tick_ms;                 // world + coordinator + all agents: one tick on one core
  double speedup_one_core = NAN;  // sim time over the summed compute
};

msg::FleetState fleetMessage(const usv::sim::WorldSimulator& world, const usv::scenario::Scenario& scenario) {
  msg::FleetState fleet;
  usv::node::fillFleetState(world, scenario.target.behaviour, false, fleet);
  return fleet;
}

CaseResult runCase(const std::string& file, long tick_limit) {
  const usv::scenario::Scenario scenario = usv::scenario::loadScenario(file);
  // The map as the agents get it: through usv/obstacle_map's message.
  const usv::dds::ObstacleMapData agents_map =
      usv::dds::fromMessage(usv::dds::toMessage(usv::node::obstacleMapOf(scenario)));

  usv::sim::WorldSimulator world(scenario);
  usv::ScenarioHunt hunt(scenario);
  std::vector<std::unique_ptr<usv::VesselGuidance>> agents;
  for (std::size_t i = 0; i < scenario.vessels.size(); ++i)
    agents.push_back(std::make_unique<usv::VesselGuidance>(scenario, agents_map));

  const auto last_tick =
      static_cast<std::uint64_t>(std::llround(scenario.simulation.time_limit_s / scenario.simulation.step_s));
  const std::uint64_t ticks = tick_limit > 0 ? std::min<std::uint64_t>(last_tick, tick_limit) : last_tick;
  std::vector<double> world_ms, coordinator_ms, agent_ms, agents_sum_ms, tick_ms;
  Clock::time_point start = Clock::now();
  msg::FleetState fleet = fleetMessage(world, scenario);
  double world_part = millisecondsSince(start);
  std::vector<msg::Assignment> assignments;
  while (world.tick() < ticks && world.outcome() == usv::sim::Outcome::kRunning) {
    const std::uint64_t tick = world.tick();
    start = Clock::now();
    const usv::hunt::CoordinatorOutput out = hunt.update(fleet);
    assignments.clear();
    for (const usv::hunt::SlotAssignment& a : out.assignments)
      assignments.push_back(usv::node::toMessage(a, out.phase, out.epoch, tick));
    const double coordinator_part = millisecondsSince(start);

    double agents_part = 0.0;
    for (std::size_t i = 0; i < scenario.vessels.size(); ++i) {
      const std::uint16_t id = scenario.vessels[i].id;
      const auto own = std::find_if(fleet.vessels().begin(), fleet.vessels().end(),
                                    [id](const msg::VesselState& s) { return s.vessel_id() == id; });
      const auto assignment = std::find_if(assignments.begin(), assignments.end(),
                                           [id](const msg::Assignment& a) { return a.vessel_id() == id; });
      // An agent without an assignment of this tick (a vessel out of the hunt) does not answer.
      if (own == fleet.vessels().end() || assignment == assignments.end()) continue;
      start = Clock::now();
      const usv::guidance::FollowerOutput steer =
          agents[i]->steer(id, usv::node::vesselStateFromMessage(*own), static_cast<double>(own->sim_time_ns()) * 1e-9,
                           *assignment, fleet);
      const msg::VesselCommand command = usv::node::toMessage(id, tick, steer.command);
      const double one = millisecondsSince(start);
      agent_ms.push_back(one);
      agents_part += one;
      if (const auto decoded = usv::node::commandFromMessage(command)) world.applyCommand(id, *decoded);
    }

    start = Clock::now();
    world.step();
    fleet = fleetMessage(world, scenario);
    world_part += millisecondsSince(start);

    world_ms.push_back(world_part);
    coordinator_ms.push_back(coordinator_part);
    agents_sum_ms.push_back(agents_part);
    tick_ms.push_back(world_part + coordinator_part + agents_part);
    world_part = 0.0;
    if (world.tick() % 100 == 0) std::cerr << "tick_bench: " << file << ": tick " << world.tick() << "\n";
  }

  CaseResult r;
  r.scenario_file = file;
  r.vessels = scenario.vessels.size();
  r.ticks = world.tick();
  r.step_s = scenario.simulation.step_s;
  r.outcome = usv::node::outcomeName(usv::node::toMessage(world.outcome()));
  r.capture_time_s = world.captureTime_s();
  r.world_ms = spreadOf(world_ms);
  r.coordinator_ms = spreadOf(coordinator_ms);
  r.agent_ms = spreadOf(agent_ms);
  r.agents_sum_ms = spreadOf(agents_sum_ms);
  r.tick_ms = spreadOf(tick_ms);
  double total_ms = 0.0;
  for (double t : tick_ms) total_ms += t;
  if (total_ms > 0.0) r.speedup_one_core = static_cast<double>(r.ticks) * r.step_s * 1000.0 / total_ms;
  return r;
}

void writeSpread(usv::json::Writer& w, const std::string& name, const Spread& s) {
  w.key(name).beginObject();
  w.field("mean", s.mean).field("median", s.median).field("p99", s.p99).field("max", s.max);
  w.endObject();
}

std::string jsonOf(const std::vector<CaseResult>& results) {
  usv::json::Writer w;
  w.beginObject().field("benchmark", "tick_bench").field("unit", "ms per tick (agent: ms per agent and tick)");
  w.key("cases").beginArray();
  for (const CaseResult& r : results) {
    w.beginObject();
    w.field("scenario", r.scenario_file).field("vessels", r.vessels).field("ticks", r.ticks);
    w.field("step_s", r.step_s).field("outcome", r.outcome).field("capture_time_s", r.capture_time_s);
    writeSpread(w, "world_ms", r.world_ms);
    writeSpread(w, "coordinator_ms", r.coordinator_ms);
    writeSpread(w, "agent_ms", r.agent_ms);
    writeSpread(w, "agents_sum_ms", r.agents_sum_ms);
    writeSpread(w, "tick_ms", r.tick_ms);
    w.field("speedup_one_core", r.speedup_one_core);
    w.endObject();
  }
  w.endArray().endObject();
  return w.str();
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << v;
  return out.str();
}

std::string markdownOf(const std::vector<CaseResult>& results) {
  std::ostringstream md;
  md << "| scenario | vessels | ticks | outcome | world ms (median / p99) | coordinator ms | agent ms (one) "
        "| all agents ms | tick ms on one core | speed-up, compute only |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  const auto pair = [](const Spread& s) { return fixed(s.median, 3) + " / " + fixed(s.p99, 3); };
  for (const CaseResult& r : results) {
    md << "| " << r.scenario_file.substr(r.scenario_file.find_last_of('/') + 1) << " | " << r.vessels << " | "
       << r.ticks << " | " << r.outcome << " | " << pair(r.world_ms) << " | " << pair(r.coordinator_ms) << " | "
       << pair(r.agent_ms) << " | " << pair(r.agents_sum_ms) << " | " << pair(r.tick_ms) << " (mean "
       << fixed(r.tick_ms.mean, 3) << ") | x" << fixed(r.speedup_one_core, 0) << " |\n";
  }
  md << "\nOne process, no DDS, one core: each tick's work done in turn (a lock-step run spreads the "
        "agents over the cores). Median / p99 over the ticks.\n";
  return md.str();
}

}  // namespace

int main(int argc, char** argv) {
  usv::cli::CommandLine cli("tick_bench", kSummary);
  cli.option("scenario", "FILE[,FILE...]", "scenario YAML files (e.g. made by tests/bench/swarm_scenario.py)")
      .option("ticks", "N", "at most N ticks per scenario (0: the scenario's time limit)", "0")
      .option("json", "FILE", "also write the JSON here")
      .option("markdown", "FILE", "also write the Markdown table here")
      .epilogue(
          "example:\n  python3 tests/bench/swarm_scenario.py --vessels 12 --out /tmp/s12.yaml\n"
          "  build/bin/tick_bench --scenario deploy/scenarios/default.yaml,/tmp/s12.yaml");
  std::vector<std::string> files;
  long ticks = 0;
  std::string json_file, md_file;
  try {
    if (!cli.parse(usv::cli::toArgs(argc, argv))) return 0;
    std::stringstream list(cli.text("scenario"));
    for (std::string item; std::getline(list, item, ',');)
      if (!item.empty()) files.push_back(item);
    if (files.empty()) throw usv::cli::UsageError("--scenario: no file given");
    ticks = cli.integer("ticks", 0, 100000000);
    json_file = cli.maybeText("json").value_or("");
    md_file = cli.maybeText("markdown").value_or("");
  } catch (const std::exception& e) {
    std::cerr << "tick_bench: " << e.what() << "\n";
    return 2;
  }
  std::vector<CaseResult> results;
  try {
    for (const std::string& file : files) results.push_back(runCase(file, ticks));
  } catch (const std::exception& e) {
    std::cerr << "tick_bench: " << e.what() << "\n";
    return 1;
  }
  const std::string json = jsonOf(results);
  const std::string md = markdownOf(results);
  std::cout << md << "\n" << json;
  if (!json_file.empty()) std::ofstream(json_file) << json;
  if (!md_file.empty()) std::ofstream(md_file) << md;
  return 0;
}
