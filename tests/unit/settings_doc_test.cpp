// The settings tables of the libraries (planner::plannerConfigFields, dynamics::vesselLimitsFields,
// scenario::vesselModelFields, scenario::simulationFields, hunt::huntSettingsFields,
// guidance::apfParamsFields, the vessels' and the current's tables, ...)
// are what the scenario loader reads: docs/scenario.md's rows must say the same key, unit,
// range and default, and the loader must refuse every out-of-range value naming the key.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "usv/dynamics/current_field.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/guidance/apf_params.hpp"
#include "usv/hunt/hunt_settings.hpp"
#include "usv/planner/planner_config.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv {
namespace {

std::string trim(const std::string& s) {
  const std::size_t first = s.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(' ') - first + 1);
}

/// docs/scenario.md's settings rows by key ("hunt.u_array.a_m"): unit, range, default.
std::map<std::string, std::vector<std::string>> documentedRows() {
  std::ifstream in(std::string(USV_SOURCE_DIR) + "/docs/scenario.md");
  EXPECT_TRUE(in) << "cannot read docs/scenario.md";
  std::map<std::string, std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream cells_in(line.substr(1));
    std::string cell;
    while (std::getline(cells_in, cell, '|')) cells.push_back(trim(cell));
    if (cells.size() < 5) continue;
    const std::string& key = cells[0];
    if (key.size() < 2 || key.back() != '`') continue;
    rows[key.substr(1, key.size() - 2)] = {cells[1], cells[2], cells[3]};
  }
  return rows;
}

template <class Settings>
void expectDocumented(const std::string& section, const settings::FieldTable<Settings>& fields,
                      std::map<std::string, std::vector<std::string>>& rows) {
  for (const settings::Field<Settings>& f : fields) {
    const std::string key = section + "." + f.key;
    const std::vector<std::string> expected = {f.unit, f.rangeText(), f.defaultText()};
    const std::string expected_row =
        "| `" + key + "` | " + expected[0] + " | " + expected[1] + " | " + expected[2] + " |";
    const auto row = rows.find(key);
    if (row == rows.end()) {
      ADD_FAILURE() << "docs/scenario.md has no row for " << key << "; its table says: " << expected_row;
      continue;
    }
    EXPECT_EQ(row->second, expected) << "docs/scenario.md's row of " << key
                                     << " disagrees with its table, which says: " << expected_row;
    rows.erase(row);
  }
}

TEST(SettingsDoc, TheSectionsRowsOfTheDocsAreTheTables) {
  std::map<std::string, std::vector<std::string>> rows = documentedRows();
  ASSERT_FALSE(rows.empty()) << "no settings rows found in docs/scenario.md";
  expectDocumented("simulation", scenario::simulationFields(), rows);
  expectDocumented("external", scenario::externalFields(), rows);
  expectDocumented("planner", planner::plannerConfigFields(), rows);
  expectDocumented("vessel_model", dynamics::vesselLimitsFields(), rows);
  expectDocumented("vessel_model", scenario::vesselModelFields(), rows);
  expectDocumented("target", scenario::targetFields(), rows);
  expectDocumented("map", scenario::mapFields(), rows);
  expectDocumented("hunt", hunt::huntSettingsFields(), rows);
  expectDocumented("hunt.apf", guidance::apfParamsFields(), rows);
  expectDocumented("vessels[]", scenario::vesselSpecFields(), rows);
  expectDocumented("environment.current", dynamics::currentSetFields(), rows);
  expectDocumented("environment.current.vortices[]", dynamics::vortexFields(), rows);
  // What is left of these sections is documented but read by no table: the loader would refuse it.
  // Of the target's rows, only its data (start, route) and its limits (the hull's
  // table, with the target's own defaults) are not on its table.
  for (const char* data : {"target.start", "target.route", "target.limits.*"}) {
    EXPECT_EQ(rows.erase(data), 1u) << "docs/scenario.md has no row for " << data;
  }
  for (const auto& [key, cells] : rows) {
    for (const char* section : {"simulation.", "external.", "planner.", "vessel_model.", "target.", "hunt.",
                                "vessels[].", "environment.current.vortices[]."}) {
      EXPECT_NE(key.rfind(section, 0), 0u) << "docs/scenario.md documents " << key << ", which no settings table holds";
    }
  }
}

TEST(SettingsDoc, DegreesAreRadiansInTheStructs) {
  for (const auto& f : planner::plannerConfigFields()) EXPECT_EQ(f.conversion, settings::Conversion::kNone) << f.key;
  for (const auto& f : dynamics::vesselLimitsFields()) EXPECT_EQ(f.conversion, settings::Conversion::kNone) << f.key;
  for (const auto& f : hunt::huntSettingsFields()) {
    const std::string key = f.key;
    const bool degrees = key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0;
    EXPECT_EQ(degrees, f.conversion == settings::Conversion::kDegreesToRadians) << key;
    EXPECT_EQ(degrees, std::string(f.unit) == "deg") << key;
  }
}

const char* kBase =
    "name: t\n"
    "map: {bounds: {min: [-450, -450], max: [450, 450]}}\n"
    "vessels: [{id: 1, start: [-100, 0]}, {id: 2, start: [0, -100]}, {id: 3, start: [100, 0]}]\n"
    "target: {start: [0, 100], behaviour: escape}\n";

/// "hunt: {u_array: {a_m: VALUE}}\n" for the key "hunt.u_array.a_m".
std::string yamlSetting(const std::string& key, const std::string& value) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return key + ": " + value;
  return key.substr(0, dot) + ": {" + yamlSetting(key.substr(dot + 1), value) + "}";
}

/// kBase with the setting `key` (a full key path) at `value`.
std::string withSetting(const std::string& key, const std::string& value) {
  return std::string(kBase) + yamlSetting(key, value) + "\n";
}

/// kBase's fleet with the target's setting `key` ("target.limits.beam_m") at `value`, the target
/// an open_water one (which every target setting applies to).
std::string withTargetSetting(const std::string& key, const std::string& value) {
  const std::string base = kBase;
  return base.substr(0, base.find("target:")) + "target: {start: [0, 100], behaviour: open_water, " +
         yamlSetting(key.substr(std::string("target.").size()), value) + "}\n";
}

/// kBase with the map's setting `key` ("map.safety_margin_m") at `value`.
std::string withMapSetting(const std::string& key, const std::string& value) {
  const std::string base = kBase;
  const std::string bounds = "bounds: {min: [-450, -450], max: [450, 450]}";
  const std::size_t at = base.find(bounds) + bounds.size();
  return base.substr(0, at) + ", " + key.substr(std::string("map.").size()) + ": " + value + base.substr(at);
}

/// kBase with the first vessel's setting `key` ("vessels[].heading_deg") at `value`.
std::string withVesselSetting(const std::string& key, const std::string& value) {
  const std::string base = kBase;
  const std::string first = "{id: 1, start: [-100, 0]";
  const std::size_t at = base.find(first) + first.size();
  return base.substr(0, at) + ", " + key.substr(std::string("vessels[].").size()) + ": " + value + base.substr(at);
}

/// kBase with one vortex whose setting `key` ("environment.current.vortices[].core_radius_m")
/// is `value`, its other settings valid.
std::string withVortexSetting(const std::string& key, const std::string& value) {
  const std::string leaf = key.substr(key.rfind('.') + 1);
  std::string vortex = "{centre: [0, 0]";
  for (const char* field : {"core_radius_m", "circulation_m2ps"}) {
    vortex += std::string(", ") + field + ": " +
              (leaf == field                           ? value
               : std::string(field) == "core_radius_m" ? "50"
                                                       : "100");
  }
  return std::string(kBase) + "environment: {current: {vortices: [" + vortex + "}]}}\n";
}

template <class Settings>
void expectRangesRefused(const std::string& section, const settings::FieldTable<Settings>& fields,
                         std::string (*yaml_with)(const std::string&, const std::string&) = withSetting) {
  for (const settings::Field<Settings>& f : fields) {
    if (!f.isNumber()) continue;
    const std::string key = section + "." + f.key;
    const std::string yaml = yaml_with(key, "1e300");
    try {
      scenario::parseScenario(yaml, "x.yaml");
      ADD_FAILURE() << key << ": 1e300 was accepted";
    } catch (const scenario::ScenarioError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("x.yaml:"), std::string::npos) << message;
      // A list entry's key names its index: vessels[0].heading_deg.
      std::string named = key;
      if (const std::size_t list = named.find("[]"); list != std::string::npos) named.replace(list, 2, "[0]");
      EXPECT_NE(message.find("key '" + named + "'"), std::string::npos) << message;
      EXPECT_NE(message.find("allowed " + f.range.describe()), std::string::npos) << message;
    }
  }
}

TEST(SettingsDoc, TheLoaderRefusesEveryOutOfRangeValueNamingKeyAndRange) {
  expectRangesRefused("simulation", scenario::simulationFields());
  expectRangesRefused("external", scenario::externalFields());
  expectRangesRefused("planner", planner::plannerConfigFields());
  expectRangesRefused("vessel_model", dynamics::vesselLimitsFields());
  expectRangesRefused("vessel_model", scenario::vesselModelFields());
  expectRangesRefused("target.limits", dynamics::vesselLimitsFields(), withTargetSetting);
  expectRangesRefused("target", scenario::targetFields(), withTargetSetting);
  expectRangesRefused("hunt", hunt::huntSettingsFields());
  expectRangesRefused("hunt.apf", guidance::apfParamsFields());
  expectRangesRefused("map", scenario::mapFields(), withMapSetting);
  expectRangesRefused("vessels[]", scenario::vesselSpecFields(), withVesselSetting);
  expectRangesRefused("environment.current", dynamics::currentSetFields());
  expectRangesRefused("environment.current.vortices[]", dynamics::vortexFields(), withVortexSetting);
}

/// Every number of the table given at its default (in the file's unit) reads back as the
/// default into the scenario's `member`.
template <class Settings>
void expectDefaultsReadBack(const std::string& section, const settings::FieldTable<Settings>& fields,
                            Settings scenario::Scenario::*member,
                            std::string (*yaml_with)(const std::string&, const std::string&) = withSetting) {
  const Settings defaults;
  for (const settings::Field<Settings>& f : fields) {
    if (!f.isNumber() || f.derived_default || f.required) continue;
    const std::string key = section + "." + f.key;
    scenario::Scenario s = scenario::parseScenario(yaml_with(key, f.valueText(defaults)), "x.yaml");
    EXPECT_NEAR(f.number(s.*member), f.number(const_cast<Settings&>(defaults)), 1e-12) << key;
  }
}

TEST(SettingsDoc, TheLoaderReadsEveryTableSettingInTheFilesUnit) {
  expectDefaultsReadBack("hunt", hunt::huntSettingsFields(), &scenario::Scenario::hunt);
  expectDefaultsReadBack("planner", planner::plannerConfigFields(), &scenario::Scenario::planner);
  expectDefaultsReadBack("simulation", scenario::simulationFields(), &scenario::Scenario::simulation);
  expectDefaultsReadBack("external", scenario::externalFields(), &scenario::Scenario::external);
  expectDefaultsReadBack("vessel_model", dynamics::vesselLimitsFields(), &scenario::Scenario::vessel_limits);
  expectDefaultsReadBack("target", scenario::targetFields(), &scenario::Scenario::target, withTargetSetting);
  expectDefaultsReadBack("map", scenario::mapFields(), &scenario::Scenario::map, withMapSetting);
  const scenario::Scenario drift =
      scenario::parseScenario(withSetting("environment.current", "{speed_mps: 1.5, direction_deg: 90}"), "x.yaml");
  EXPECT_EQ(drift.environment.uniform_current.speed_mps, 1.5);
  EXPECT_NEAR(drift.environment.current.uniform_mps().x, 1.5, 1e-12);  // 90 flows east
  EXPECT_NEAR(drift.environment.current.uniform_mps().y, 0.0, 1e-12);
  EXPECT_EQ(scenario::parseScenario(kBase, "x.yaml").environment.uniform_current.speed_mps, 0.0);
  EXPECT_TRUE(scenario::parseScenario(kBase, "x.yaml").environment.current.none());
  EXPECT_EQ(scenario::parseScenario(std::string(kBase) + "simulation: {mode: realtime}\n", "x.yaml").simulation.mode,
            scenario::TimeMode::kRealTime);
  const scenario::Scenario astar =
      scenario::parseScenario(std::string(kBase) + "planner: {method: astar, heuristic: octile}\n", "x.yaml");
  EXPECT_EQ(astar.planner.method, planner::Method::kAStar);
  EXPECT_EQ(astar.planner.heuristic, planner::Heuristic::kOctile);
  const scenario::Scenario apf =
      scenario::parseScenario(std::string(kBase) + "hunt: {strategy: apf, apf: {vessel_gain_mps: 7}}\n", "x.yaml");
  EXPECT_EQ(apf.hunt.strategy, hunt::Strategy::kApf);
  EXPECT_EQ(apf.apf.vessel_gain_mps, 7.0);
  EXPECT_NEAR(
      scenario::parseScenario(std::string(kBase) + "hunt: {block_step_deg: 30}\n", "x.yaml").hunt.block_step_rad,
      geom::kPi / 6.0, 1e-15);
}

/// vessel_model and target.limits share the hull's table; each keeps its own defaults, a
/// setting given lands in its own section only, and cruise_speed_mps follows max_surge_mps.
TEST(SettingsDoc, TheHullTableReadsBothTheFleetAndTheTarget) {
  const scenario::Scenario plain = scenario::parseScenario(kBase, "x.yaml");
  EXPECT_EQ(plain.vessel_limits.max_surge_mps, dynamics::VesselLimits{}.max_surge_mps);
  EXPECT_EQ(plain.cruise_speed_mps, plain.vessel_limits.max_surge_mps);
  EXPECT_EQ(plain.target.limits.max_surge_mps, plain.target.speed_mps);
  EXPECT_EQ(plain.target.limits.max_yaw_rate_radps, 0.7);
  EXPECT_EQ(plain.target.limits.length_m, dynamics::VesselLimits{}.length_m);

  const scenario::Scenario given = scenario::parseScenario(
      std::string("name: t\n"
                  "map: {bounds: {min: [-450, -450], max: [450, 450]}}\n"
                  "vessels: [{id: 1, start: [-100, 0]}, {id: 2, start: [0, -100]}, {id: 3, start: [100, 0]}]\n"
                  "target: {start: [0, 100], behaviour: escape, limits: {beam_m: 3.5, max_surge_mps: 12}}\n"
                  "vessel_model: {max_surge_mps: 14, length_m: 7}\n"),
      "x.yaml");
  EXPECT_EQ(given.vessel_limits.max_surge_mps, 14.0);
  EXPECT_EQ(given.cruise_speed_mps, 14.0);
  EXPECT_EQ(given.vessel_limits.length_m, 7.0);
  EXPECT_EQ(given.vessel_limits.beam_m, dynamics::VesselLimits{}.beam_m);
  EXPECT_EQ(given.target.limits.beam_m, 3.5);
  EXPECT_EQ(given.target.limits.max_surge_mps, 12.0);
  EXPECT_EQ(given.target.limits.length_m, dynamics::VesselLimits{}.length_m);

  EXPECT_EQ(
      scenario::parseScenario(std::string(kBase) + "vessel_model: {cruise_speed_mps: 9}\n", "x.yaml").cruise_speed_mps,
      9.0);
  try {
    scenario::parseScenario(std::string(kBase) + "vessel_model: {max_surge_mps: 8, cruise_speed_mps: 9}\n", "x.yaml");
    ADD_FAILURE() << "a cruise speed above max_surge_mps was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'vessel_model.cruise_speed_mps'"), std::string::npos) << e.what();
  }
}

/// A misspelt key in the target's limits is refused as in every other section (it was
/// ignored before the limits were read from the table).
TEST(SettingsDoc, AnUnknownKeyInTheTargetsLimitsIsRefused) {
  const std::string yaml = std::string(
      "name: t\n"
      "map: {bounds: {min: [-450, -450], max: [450, 450]}}\n"
      "vessels: [{id: 1, start: [-100, 0]}]\n"
      "target: {start: [0, 100], behaviour: escape, limits: {max_srge_mps: 5}}\n");
  try {
    scenario::parseScenario(yaml, "x.yaml");
    ADD_FAILURE() << "target.limits.max_srge_mps was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml:4: key 'target.limits.max_srge_mps' is not a known setting"),
              std::string::npos)
        << e.what();
  }
}

/// The target's table: behaviour by name, a setting given lands in its field, and the
/// conditions beyond the ranges (speed within the target's limits, the horizon only for an
/// open_water target) are still refused, naming the key.
TEST(SettingsDoc, TheTargetTableReadsBehaviourAndChecksItsConditions) {
  const std::string base = kBase;
  const std::string fleet = base.substr(0, base.find("target:"));
  const scenario::Scenario open = scenario::parseScenario(
      fleet + "target: {start: [0, 100], behaviour: open_water, open_water_horizon_s: 12, detection_range_m: 95}\n",
      "x.yaml");
  EXPECT_EQ(open.target.behaviour, scenario::TargetBehaviour::kOpenWater);
  EXPECT_EQ(open.target.open_water_horizon_s, 12.0);
  EXPECT_EQ(open.target.detection_range_m, 95.0);
  EXPECT_EQ(open.target.waypoint_radius_m, scenario::TargetSpec{}.waypoint_radius_m);
  const scenario::Scenario route =
      scenario::parseScenario(fleet + "target: {start: [0, 100], route: [[0, 300]], speed_mps: 8}\n", "x.yaml");
  EXPECT_EQ(route.target.behaviour, scenario::TargetBehaviour::kRoute);
  EXPECT_EQ(route.target.speed_mps, 8.0);
  EXPECT_EQ(route.target.limits.max_surge_mps, 8.0);
  const auto refusal = [&](const std::string& target) {
    try {
      scenario::parseScenario(fleet + target + "\n", "x.yaml");
    } catch (const scenario::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("target: {start: [0, 100], behaviour: escape, open_water_horizon_s: 12}")
                .find("'target.open_water_horizon_s': only an 'open_water' target"),
            std::string::npos);
  EXPECT_NE(refusal("target: {start: [0, 100], behaviour: escape, speed_mps: 9, limits: {max_surge_mps: 8}}")
                .find("'target.speed_mps': must not exceed target.limits.max_surge_mps"),
            std::string::npos);
  EXPECT_NE(refusal("target: {start: [0, 100], behaviour: flee}").find("'target.behaviour'"), std::string::npos);
  // loop_route, the table's yes-or-no setting: read as given, its default the struct's, a
  // word that is not a YAML boolean refused with its key.
  EXPECT_FALSE(route.target.loop_route);
  EXPECT_TRUE(
      scenario::parseScenario(fleet + "target: {start: [0, 100], route: [[0, 300]], loop_route: true}\n", "x.yaml")
          .target.loop_route);
  EXPECT_NE(refusal("target: {start: [0, 100], route: [[0, 300]], loop_route: often}").find("'target.loop_route'"),
            std::string::npos);
  // heading_deg, converted by the table's own functions: wrapped to (-pi, pi] as before.
  const scenario::Scenario turned =
      scenario::parseScenario(fleet + "target: {start: [0, 100], route: [[0, 300]], heading_deg: 270}\n", "x.yaml");
  EXPECT_DOUBLE_EQ(turned.target.start_heading_rad, -geom::kPi / 2.0);
}

/// The vessels' table: heading wrapped to (-pi, pi] as the target's, source by name; the
/// id and start stay the loader's own (unique, in free water).
TEST(SettingsDoc, TheVesselTableReadsHeadingAndSource) {
  const scenario::Scenario turned =
      scenario::parseScenario(withVesselSetting("vessels[].heading_deg", "270"), "x.yaml");
  EXPECT_DOUBLE_EQ(turned.vessels.front().start_heading_rad, -geom::kPi / 2.0);
  EXPECT_EQ(turned.vessels.at(1).start_heading_rad, 0.0);
  try {
    scenario::parseScenario(withVesselSetting("vessels[].source", "remote"), "x.yaml");
    ADD_FAILURE() << "source: remote was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'vessels[0].source'"), std::string::npos) << e.what();
  }
}

/// A vortex's two settings are required: the table's "required" is the loader's refusal.
TEST(SettingsDoc, AVortexWithoutItsRadiusIsRefused) {
  try {
    scenario::parseScenario(
        std::string(kBase) + "environment: {current: {vortices: [{centre: [0, 0], circulation_m2ps: 100}]}}\n",
        "x.yaml");
    ADD_FAILURE() << "a vortex without core_radius_m was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'environment.current.vortices[0].core_radius_m'"), std::string::npos)
        << e.what();
  }
  const scenario::Scenario swirl =
      scenario::parseScenario(withVortexSetting("environment.current.vortices[].circulation_m2ps", "-200"), "x.yaml");
  ASSERT_EQ(swirl.environment.current.vortices().size(), 1u);
  EXPECT_EQ(swirl.environment.current.vortices().front().core_radius_m, 50.0);
  EXPECT_EQ(swirl.environment.current.vortices().front().circulation_m2ps, -200.0);
}

}  // namespace
}  // namespace usv
