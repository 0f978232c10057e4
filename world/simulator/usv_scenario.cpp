// usv_scenario: checks a scenario file and prints what it holds (launchers use --vessel-ids).
#include <iostream>

#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using namespace usv;
  return cli::runProcess("usv_scenario", [&] {
    cli::CommandLine cli("usv_scenario",
                         "Loads a scenario strictly (as every process does) and prints a summary, or the\n"
                         "vessel ids only. Exit status 2 and a message naming the key when it is invalid.");
    cli.option("scenario", "FILE", "scenario YAML (see docs/scenario.md)")
        .flag("vessel-ids", "print only the vessel ids, space-separated")
        .flag("external-ids", "print only the ids of the vessels with source: external, space-separated")
        .flag("time-limit", "print only simulation.time_limit_s");
    if (!cli.parse(cli::toArgs(argc, argv))) return 0;
    const scenario::Scenario s = scenario::loadScenario(cli.text("scenario"));
    if (cli.has("vessel-ids")) {
      for (std::size_t i = 0; i < s.vessels.size(); ++i) std::cout << (i ? " " : "") << s.vessels[i].id;
      std::cout << "\n";
      return 0;
    }
    if (cli.has("external-ids")) {
      const char* separator = "";
      for (const scenario::VesselSpec& v : s.vessels) {
        if (v.source != scenario::VesselSource::kExternal) continue;
        std::cout << separator << v.id;
        separator = " ";
      }
      std::cout << "\n";
      return 0;
    }
    if (cli.has("time-limit")) {
      std::cout << s.simulation.time_limit_s << "\n";
      return 0;
    }
    std::cout << "scenario " << s.name << " (seed " << s.seed << ")\n"
              << "  map: " << s.map.true_obstacles.size() << " obstacle(s), bounds [" << s.map.bounds.min.x << ", "
              << s.map.bounds.max.x << "] x [" << s.map.bounds.min.y << ", " << s.map.bounds.max.y
              << "] m, E = " << s.map.expansion_coefficient << ", margin " << s.map.safety_margin_m << " m\n"
              << "  map origin: "
              << (s.map.origin
                      ? std::to_string(s.map.origin->lat_deg) + " N, " + std::to_string(s.map.origin->lon_deg) + " E"
                      : std::string("none (local map)"))
              << (s.map.obstacles_geojson.empty() ? "" : ", islands from " + s.map.obstacles_geojson_path) << "\n"
              << "  vessels: " << s.vessels.size() << ", max " << s.vessel_limits.max_surge_mps << " m/s, "
              << s.vessel_limits.max_yaw_rate_radps << " rad/s, R = " << s.planner.turning_radius_m << " m\n"
              << "  target: " << scenario::toString(s.target.behaviour) << " at " << s.target.speed_mps << " m/s\n"
              << "  simulation: " << scenario::toString(s.simulation.mode) << ", step " << s.simulation.step_s
              << " s, limit " << s.simulation.time_limit_s << " s\n"
              << "  settings (docs/scenario.md; defaults derived at load filled in):\n";
    settings::printSettings(std::cout, "map", scenario::mapFields(), s.map);
    settings::printSettings(std::cout, "simulation", scenario::simulationFields(), s.simulation);
    settings::printSettings(std::cout, "external", scenario::externalFields(), s.external);
    settings::printSettings(std::cout, "planner", planner::plannerConfigFields(), s.planner);
    settings::printSettings(std::cout, "vessel_model", dynamics::vesselLimitsFields(), s.vessel_limits);
    settings::printSettings(std::cout, "vessel_model", scenario::vesselModelFields(), s);
    for (std::size_t i = 0; i < s.vessels.size(); ++i) {
      settings::printSettings(std::cout, "vessels[" + std::to_string(i) + "]", scenario::vesselSpecFields(),
                              s.vessels[i]);
    }
    settings::printSettings(std::cout, "target", scenario::targetFields(), s.target);
    settings::printSettings(std::cout, "target.limits", dynamics::vesselLimitsFields(), s.target.limits);
    settings::printSettings(std::cout, "hunt", hunt::huntSettingsFields(), s.hunt);
    settings::printSettings(std::cout, "hunt.apf", guidance::apfParamsFields(), s.apf);
    settings::printSettings(std::cout, "environment.current", dynamics::currentSetFields(),
                            s.environment.uniform_current);
    for (std::size_t i = 0; i < s.environment.current.vortices().size(); ++i) {
      settings::printSettings(std::cout, "environment.current.vortices[" + std::to_string(i) + "]",
                              dynamics::vortexFields(), s.environment.current.vortices()[i]);
    }
    return 0;
  });
}
