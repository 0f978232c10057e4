#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "usv/scenario/limits.hpp"
#include "usv/scenario/scenario.hpp"

using namespace usv;

namespace {
const char* kMinimal = R"(
name: t
map:
  bounds: {min: [-100, -100], max: [100, 100]}
  obstacles:
    - {name: rock, circle: {centre: [0, 0], radius_m: 5}}
vessels:
  - {id: 1, start: [-50, -50]}
target:
  start: [50, 50]
  route: [[60, 60]]
)";

std::string errorOf(const std::string& yaml) {
  try {
    scenario::parseScenario(yaml, "test.yaml");
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string withLine(const std::string& anchor, const std::string& replacement) {
  std::string text = kMinimal;
  const auto at = text.find(anchor);
  EXPECT_NE(at, std::string::npos) << anchor;
  text.replace(at, anchor.size(), replacement);
  return text;
}
}  // namespace

TEST(Scenario, MinimalFileTakesDefaults) {
  const scenario::Scenario s = scenario::parseScenario(kMinimal, "test.yaml");
  EXPECT_EQ(s.name, "t");
  ASSERT_EQ(s.vessels.size(), 1u);
  EXPECT_DOUBLE_EQ(s.vessels[0].start_m.x, -50.0);
  ASSERT_EQ(s.map.planning_obstacles.size(), 1u);
  // Eq. 4 with E = 1.5, then the 2 m default margin: 5 * 2.5 + 2 = 14.5 m.
  EXPECT_NEAR(s.map.planning_obstacles[0].distanceTo({20, 0}), 20 - 14.5, 1e-9);
  EXPECT_DOUBLE_EQ(s.target.speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(s.target.limits.max_yaw_rate_radps, 0.7);
  EXPECT_EQ(s.simulation.mode, scenario::TimeMode::kLockStep);
}

TEST(Scenario, ShippedScenariosLoad) {
  const scenario::Scenario s = scenario::loadScenario("deploy/scenarios/default.yaml");
  EXPECT_EQ(s.vessels.size(), 3u);
  EXPECT_GE(s.planner.turning_radius_m, s.vessel_limits.minTurningRadius_m());
}

TEST(Scenario, UnknownKeyIsNamedWithItsPath) {
  const std::string e = errorOf(withLine("  start: [50, 50]", "  start: [50, 50]\n  sped_mps: 3"));
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'target.sped_mps'"), std::string::npos) << e;
}

TEST(Scenario, MissingRequiredKeyIsNamed) {
  const std::string e = errorOf(withLine("  route: [[60, 60]]\n", ""));
  EXPECT_NE(e.find("'target.route'"), std::string::npos) << e;
  EXPECT_NE(e.find("required"), std::string::npos) << e;
}

TEST(Scenario, OutOfRangeValueGivesTheAllowedRange) {
  const std::string e = errorOf(withLine("radius_m: 5", "radius_m: -5"));
  EXPECT_NE(e.find("'map.obstacles[0].circle.radius_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed (0, 1000000]"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:6"), std::string::npos) << e;  // the line of the bad value
}

TEST(Scenario, NotANumberIsRefused) {
  const std::string e = errorOf(withLine("radius_m: 5", "radius_m: .nan"));
  EXPECT_NE(e.find("finite"), std::string::npos) << e;
  EXPECT_NE(errorOf(withLine("radius_m: 5", "radius_m: five")).find("not a number"), std::string::npos);
}

TEST(Scenario, StartInsideAnExpandedObstacleIsRefused) {
  const std::string e = errorOf(withLine("start: [-50, -50]", "start: [10, 0]"));
  EXPECT_NE(e.find("'vessels[0].start'"), std::string::npos) << e;
  EXPECT_NE(e.find("rock"), std::string::npos) << e;
}

TEST(Scenario, TurningRadiusBelowUOverRIsRefused) {
  const std::string e = errorOf(std::string(kMinimal) + "planner: {turning_radius_m: 3}\n");
  EXPECT_NE(e.find("'planner.turning_radius_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("[15, +inf)"), std::string::npos) << e;
}

TEST(Scenario, DuplicateVesselIdsAndBadChoicesAreRefused) {
  EXPECT_NE(errorOf(withLine("  - {id: 1, start: [-50, -50]}",
                             "  - {id: 1, start: [-50, -50]}\n  - {id: 1, start: [-60, -50]}"))
                .find("used by another vessel"),
            std::string::npos);
  const std::string e = errorOf(std::string(kMinimal) + "simulation: {mode: fast}\n");
  EXPECT_NE(e.find("allowed: lockstep, realtime"), std::string::npos) << e;
}

TEST(Scenario, MalformedYamlIsAnErrorNotACrash) {
  EXPECT_NE(errorOf("name: [unclosed").find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("- just\n- a list\n").find("mapping"), std::string::npos);
  EXPECT_NE(errorOf(withLine("bounds: {min: [-100, -100], max: [100, 100]}", "bounds: 7")).find("'map.bounds'"),
            std::string::npos);
}

// ---- what cannot run is refused at load ---------------------------------------------------

namespace {
bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A regular polygon of n vertices, as a YAML flow list.
std::string polygonOf(std::size_t n, double cx, double cy, double radius) {
  std::string list = "[";
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n);
    list += (i ? ", [" : "[") + std::to_string(cx + radius * std::cos(a)) + ", " +
            std::to_string(cy + radius * std::sin(a)) + "]";
  }
  return list + "]";
}

// n circles well outside the map (the count is what matters here).
std::string circlesOutsideTheMap(std::size_t n) {
  std::string list;
  for (std::size_t i = 0; i < n; ++i) {
    list += "    - {circle: {centre: [" + std::to_string(1000 + 10 * i) + ", 1000], radius_m: 1}}\n";
  }
  return list;
}
}  // namespace

TEST(ScenarioBounds, TheLimitsMatchTheIdl) {
  std::ifstream in("idl/usv.idl");
  ASSERT_TRUE(in) << "run from the source tree";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string idl = buffer.str();
  const auto bound = [&](const std::string& pattern) -> std::size_t {
    std::smatch m;
    if (!std::regex_search(idl, m, std::regex(pattern))) {
      ADD_FAILURE() << "idl/usv.idl has no match for " << pattern;
      return 0;
    }
    return std::stoul(m[1].str());
  };
  EXPECT_EQ(bound(R"(sequence<Point2,\s*(\d+)>\s+vertices;)"), scenario::limits::kMaxPolygonVertices);
  EXPECT_EQ(bound(R"(sequence<ObstacleShape,\s*(\d+)>\s+true_obstacles;)"), scenario::limits::kMaxObstacles);
  EXPECT_EQ(bound(R"(sequence<ObstacleShape,\s*(\d+)>\s+planning_obstacles;)"), scenario::limits::kMaxObstacles);
  EXPECT_EQ(bound(R"(string<(\d+)>\s+name;)"), scenario::limits::kMaxObstacleNameLength);
  EXPECT_EQ(bound(R"(string<(\d+)>\s+scenario_name;)"), scenario::limits::kMaxScenarioNameLength);
}

TEST(ScenarioBounds, PolygonVerticesUpToTheIdlBound) {
  const std::string at_bound = withLine("{name: rock, circle: {centre: [0, 0], radius_m: 5}}",
                                        "{name: rock, polygon: " + polygonOf(256, 0, 0, 5) + "}");
  EXPECT_EQ(errorOf(at_bound), "");
  const std::string e = errorOf(withLine("{name: rock, circle: {centre: [0, 0], radius_m: 5}}",
                                         "{name: rock, polygon: " + polygonOf(257, 0, 0, 5) + "}"));
  EXPECT_TRUE(mentions(e, "test.yaml:6")) << e;
  EXPECT_TRUE(mentions(e, "'map.obstacles[0].polygon'")) << e;
  EXPECT_TRUE(mentions(e, "has 257 points; allowed 3 .. 256")) << e;
  EXPECT_TRUE(mentions(e, "ObstacleShape.vertices")) << e;
}

TEST(ScenarioBounds, ObstaclesUpToTheIdlBound) {
  const std::string rock = "    - {name: rock, circle: {centre: [0, 0], radius_m: 5}}\n";
  EXPECT_EQ(errorOf(withLine(rock, rock + circlesOutsideTheMap(511))), "");
  const std::string e = errorOf(withLine(rock, rock + circlesOutsideTheMap(512)));
  EXPECT_TRUE(mentions(e, "'map.obstacles'")) << e;
  EXPECT_TRUE(mentions(e, "has 513 entries; allowed 0 .. 512")) << e;
  EXPECT_TRUE(mentions(e, "ObstacleMap.true_obstacles")) << e;
}

TEST(ScenarioBounds, NamesUpToTheIdlStringBounds) {
  EXPECT_EQ(errorOf(withLine("name: t", "name: " + std::string(128, 'n'))), "");
  std::string e = errorOf(withLine("name: t", "name: " + std::string(129, 'n')));
  EXPECT_TRUE(mentions(e, "test.yaml:2: key 'name': is 129 bytes long; allowed 1 .. 128 bytes")) << e;
  e = errorOf(withLine("name: t", "name: ''"));
  EXPECT_TRUE(mentions(e, "key 'name': is 0 bytes long")) << e;

  EXPECT_EQ(errorOf(withLine("name: rock", "name: " + std::string(64, 'r'))), "");
  e = errorOf(withLine("name: rock", "name: " + std::string(65, 'r')));
  EXPECT_TRUE(mentions(e, "'map.obstacles[0].name': is 65 bytes long; allowed 1 .. 64 bytes")) << e;
}

TEST(ScenarioBounds, FleetUpToSixtyFourVessels) {
  const auto fleet = [](std::size_t n) {
    std::string list;
    for (std::size_t i = 0; i < n; ++i) {
      list += "  - {id: " + std::to_string(i + 1) + ", start: [" + std::to_string(-95 + 10 * static_cast<int>(i % 8)) +
              ", " + std::to_string(-95 + 5 * static_cast<int>(i / 8)) + "]}\n";
    }
    return list;
  };
  EXPECT_EQ(errorOf(withLine("  - {id: 1, start: [-50, -50]}\n", fleet(64))), "");
  const std::string e = errorOf(withLine("  - {id: 1, start: [-50, -50]}\n", fleet(65)));
  EXPECT_TRUE(mentions(e, "'vessels': has 65 entries; allowed 1 .. 64")) << e;
}

TEST(ScenarioBounds, PlannerGridTooLargeForThePlannersIsRefused) {
  // 2 km x 2 km at 0.1 m cells: 4e8 cells.
  const std::string big =
      withLine("bounds: {min: [-100, -100], max: [100, 100]}", "bounds: {min: [-1000, -1000], max: [1000, 1000]}");
  const std::string e = errorOf(big + "planner: {resolution_m: 0.1}\n");
  EXPECT_TRUE(mentions(e, "'planner.resolution_m'")) << e;
  EXPECT_TRUE(mentions(e, "20000 x 20000 = 400000000 cells")) << e;
  EXPECT_TRUE(mentions(e, "allowed at most 134217728 (2^27)")) << e;
  EXPECT_TRUE(mentions(e, "allowed resolution_m for this map: [0.18, 50]")) << e;
  // The resolution the message offers loads; a hair finer does not.
  EXPECT_EQ(errorOf(big + "planner: {resolution_m: 0.18}\n"), "");
  EXPECT_NE(errorOf(big + "planner: {resolution_m: 0.17}\n"), "");
  // A map narrower than one cell has no grid at all.
  const std::string e_thin = errorOf(withLine("max: [100, 100]", "max: [100, -99.5]"));
  EXPECT_TRUE(mentions(e_thin, "'map.bounds': 200 m x 0.5 m is narrower than one planner cell")) << e_thin;
  // A map too large for any allowed resolution says so.
  const std::string e_huge =
      errorOf(withLine("bounds: {min: [-100, -100], max: [100, 100]}", "bounds: {min: [-1e6, -1e6], max: [1e6, 1e6]}"));
  EXPECT_TRUE(mentions(e_huge, "1600000000 cells even at the coarsest planner.resolution_m of 50 m")) << e_huge;
  // Exactly 2^27 cells (16384 x 8192 at 1 m) is still allowed, one more row is not.
  EXPECT_EQ(errorOf(withLine("bounds: {min: [-100, -100], max: [100, 100]}",
                             "bounds: {min: [-100, -100], max: [16284, 8092]}")),
            "");
  EXPECT_NE(errorOf(withLine("bounds: {min: [-100, -100], max: [100, 100]}",
                             "bounds: {min: [-100, -100], max: [16284, 8093]}")),
            "");
}

TEST(ScenarioBounds, EveryPhysicalQuantityHasASaneUpperEnd) {
  // Each is refused at 1e300 with its key and its range named.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"vessel_model: {length_m: 1e300}\n", "'vessel_model.length_m': 1e+300 is out of range; allowed [0.1, 500]"},
      {"vessel_model: {beam_m: 1e300}\n", "'vessel_model.beam_m'"},
      {"vessel_model: {beam_m: 1e-9}\n", "'vessel_model.beam_m': 1e-09 is out of range; allowed [0.1, 100]"},
      {"vessel_model: {max_surge_mps: 1e300}\n",
       "'vessel_model.max_surge_mps': 1e+300 is out of range; allowed (0, 100]"},
      {"vessel_model: {max_yaw_rate_radps: 1e300}\n", "'vessel_model.max_yaw_rate_radps'"},
      {"vessel_model: {surge_time_constant_s: 1e300}\n", "'vessel_model.surge_time_constant_s'"},
      {"vessel_model: {yaw_time_constant_s: 1e300}\n", "'vessel_model.yaw_time_constant_s'"},
      {"vessel_model: {heading_gain_per_s: 1e300}\n", "'vessel_model.heading_gain_per_s'"},
      {"vessel_model: {cruise_speed_mps: 1e300}\n", "'vessel_model.cruise_speed_mps'"},
      {"planner: {turning_radius_m: 1e300}\n", "'planner.turning_radius_m'"},
      {"planner: {smoothing_square_half_side_m: 1e300}\n", "'planner.smoothing_square_half_side_m'"},
      {"simulation: {boundary_margin_m: 1e300}\n", "'simulation.boundary_margin_m'"},
      {"hunt: {encircle_radius_m: 1e300}\n", "'hunt.encircle_radius_m'"},
      {"hunt: {capture_radius_m: 1e300}\n", "'hunt.capture_radius_m'"},
      {"hunt: {radius_scale_m: 1e300}\n", "'hunt.radius_scale_m'"},
      {"hunt: {min_vessel_separation_m: 1e300}\n", "'hunt.min_vessel_separation_m'"},
      {"hunt: {capture_tolerance_m: 1e300}\n", "'hunt.capture_tolerance_m'"},
      {"hunt: {capture_hold_s: 1e300}\n", "'hunt.capture_hold_s'"},
      {"hunt: {reassign_period_s: 1e300}\n", "'hunt.reassign_period_s'"},
      {"hunt: {slot_tolerance_m: 1e300}\n", "'hunt.slot_tolerance_m'"},
      {"hunt: {ring_tolerance_m: 1e300}\n", "'hunt.ring_tolerance_m'"},
      {"hunt: {settle_s: 1e300}\n", "'hunt.settle_s'"},
      {"hunt: {encircle_trigger_m: 1e300}\n", "'hunt.encircle_trigger_m'"},
      {"hunt: {boundary_alert_m: 1e300}\n", "'hunt.boundary_alert_m'"},
      {"hunt: {pre_form_limit_s: 1e300}\n", "'hunt.pre_form_limit_s'"},
      {"hunt: {block_min_s: 1e300}\n", "'hunt.block_min_s'"},
      {"hunt: {block_max_s: 1e300}\n", "'hunt.block_max_s'"},
      {"hunt: {u_array: {a_m: 1e300}}\n", "'hunt.u_array.a_m'"},
      {"hunt: {u_array: {b_m: 1e300}}\n", "'hunt.u_array.b_m'"},
      {"hunt: {u_array: {eta: 1e300}}\n", "'hunt.u_array.eta'"},
      {"hunt: {u_array: {lambda_m: 1e300}}\n", "'hunt.u_array.lambda_m'"},
      {"hunt: {apf: {attraction_gain_per_s: 1e300}}\n", "'hunt.apf.attraction_gain_per_s'"},
      {"hunt: {apf: {obstacle_influence_m: 1e300}}\n", "'hunt.apf.obstacle_influence_m'"},
      {"hunt: {apf: {obstacle_gain_mps: 1e300}}\n", "'hunt.apf.obstacle_gain_mps'"},
      {"hunt: {apf: {vessel_gain_mps: 1e300}}\n", "'hunt.apf.vessel_gain_mps'"},
  };
  for (const auto& [section, expected] : cases) {
    const std::string e = errorOf(std::string(kMinimal) + section);
    EXPECT_TRUE(mentions(e, expected)) << section << " gave: " << e;
    EXPECT_TRUE(mentions(e, "allowed")) << section << " gave: " << e;
  }
  const std::vector<std::pair<std::string, std::string>> target_cases = {
      {"  speed_mps: 1e300\n", "'target.speed_mps'"},
      {"  waypoint_radius_m: 1e300\n", "'target.waypoint_radius_m'"},
      {"  detection_range_m: 1e300\n", "'target.detection_range_m'"},
      {"  limits: {length_m: 1e300}\n", "'target.limits.length_m'"},
  };
  for (const auto& [line, expected] : target_cases) {
    const std::string e = errorOf(withLine("  start: [50, 50]\n", "  start: [50, 50]\n" + line));
    EXPECT_TRUE(mentions(e, expected)) << line << " gave: " << e;
  }
  const std::string e = errorOf(withLine("radius_m: 5", "radius_m: 1e300"));
  EXPECT_TRUE(mentions(e, "'map.obstacles[0].circle.radius_m'")) << e;
}

TEST(ScenarioBounds, CoordinatesStayOnTheLocalPlane) {
  std::string e = errorOf(withLine("max: [100, 100]", "max: [1e300, 100]"));
  EXPECT_TRUE(mentions(e, "'map.bounds.max': (1e+300, 100) is out of range; allowed [-1000000, 1000000]")) << e;
  e = errorOf(withLine("centre: [0, 0]", "centre: [0, -2e6]"));
  EXPECT_TRUE(mentions(e, "'map.obstacles[0].circle.centre'")) << e;
}

TEST(ScenarioBounds, BoundaryMarginThatLeavesNoWaterIsRefused) {
  std::string e = errorOf(std::string(kMinimal) + "simulation: {boundary_margin_m: 100}\n");
  EXPECT_TRUE(mentions(e, "'simulation.boundary_margin_m': 100 m leaves no water inside the map")) << e;
  EXPECT_TRUE(mentions(e, "allowed [0, 100)")) << e;
  // A margin the map can hold, but the target (50 m from the edge) starts inside it.
  e = errorOf(std::string(kMinimal) + "simulation: {boundary_margin_m: 50}\n");
  EXPECT_TRUE(mentions(e, "'target.start': (50, 50) is 50 m from the map boundary")) << e;
  EXPECT_TRUE(mentions(e, "escaped")) << e;
  EXPECT_EQ(errorOf(std::string(kMinimal) + "simulation: {boundary_margin_m: 49}\n"), "");
}

TEST(ScenarioBounds, OverlappingHullsAtTheStartAreRefused) {
  const std::string two = "  - {id: 1, start: [-50, -50]}\n  - {id: 2, start: [-50, -50]}\n";
  std::string e = errorOf(withLine("  - {id: 1, start: [-50, -50]}\n", two));
  EXPECT_TRUE(mentions(e, "'vessels[1].start': the hull of vessel 2 overlaps the hull of vessel 1")) << e;
  // Side by side, 2 m apart centre to centre with a 2.5 m beam: the hulls overlap.
  e = errorOf(
      withLine("  - {id: 1, start: [-50, -50]}\n", "  - {id: 1, start: [-50, -50]}\n  - {id: 2, start: [-50, -48]}\n"));
  EXPECT_TRUE(mentions(e, "overlaps the hull of vessel 1")) << e;
  // 3 m apart: clear.
  EXPECT_EQ(errorOf(withLine("  - {id: 1, start: [-50, -50]}\n",
                             "  - {id: 1, start: [-50, -50]}\n  - {id: 2, start: [-50, -47]}\n")),
            "");
  // A vessel on the target.
  e = errorOf(withLine("start: [-50, -50]", "start: [52, 50]"));
  EXPECT_TRUE(mentions(e, "'target.start': the hull of the target overlaps the hull of vessel 1")) << e;
}

TEST(ScenarioBounds, HullTouchingAnObstacleAtTheStartIsRefused) {
  // No expansion and no margin: the centre (7, 0) is outside the rock of radius 5, but the
  // 6 m hull along x reaches 4 m.
  const std::string tight = withLine("  obstacles:", "  expansion_coefficient: 0\n  safety_margin_m: 0\n  obstacles:");
  std::string text = tight;
  text.replace(text.find("start: [-50, -50]"), 17, "start: [7, 0]");
  const std::string e = errorOf(text);
  EXPECT_TRUE(mentions(e, "'vessels[0].start': the hull of vessel 1 touches the obstacle 'rock'")) << e;
  text.replace(text.find("start: [7, 0]"), 13, "start: [7, 0], heading_deg: 90");
  EXPECT_EQ(errorOf(text), "");  // across the heading the hull is 1.25 m wide: clear
}

TEST(ScenarioBounds, DuplicateKeysAreRefusedWithBothLines) {
  std::string e = errorOf(std::string(kMinimal) + "name: again\n");
  EXPECT_TRUE(mentions(e, "test.yaml:12: key 'name' appears twice in one mapping, at lines 2 and 12")) << e;
  e = errorOf(withLine("  bounds:", "  safety_margin_m: 2\n  safety_margin_m: 3\n  bounds:"));
  EXPECT_TRUE(mentions(e, "key 'map.safety_margin_m' appears twice in one mapping, at lines 4 and 5")) << e;
  // Inside a flow mapping inside a list.
  e = errorOf(withLine("{id: 1, start: [-50, -50]}", "{id: 1, start: [-50, -50], id: 2}"));
  EXPECT_TRUE(mentions(e, "key 'vessels[0].id' appears twice")) << e;
  // The same key in two different mappings is fine; so are anchors and aliases.
  EXPECT_EQ(errorOf(withLine("  route: [[60, 60]]", "  route: [&p [60, 60], *p]")), "");
  // A list used as a key.
  e = errorOf(std::string(kMinimal) + "? [a, b]\n: 1\n");
  EXPECT_TRUE(mentions(e, "not a plain name")) << e;
}

TEST(ScenarioBounds, NestedAliasesAreCheckedInLinearTime) {
  // 40 levels of two aliases each: a walk that followed every alias would visit 2^40 nodes.
  std::string bomb = "junk:\n  l0: &l0 [1]\n";
  for (int i = 1; i < 40; ++i) {
    bomb += "  l" + std::to_string(i) + ": &l" + std::to_string(i) + " [*l" + std::to_string(i - 1) + ", *l" +
            std::to_string(i - 1) + "]\n";
  }
  const std::string e = errorOf(std::string(kMinimal) + bomb);
  EXPECT_TRUE(mentions(e, "'junk' is not a known setting")) << e;
}

// environment.current (issue 13): a uniform set-and-drift plus Lamb-Oseen vortices.
TEST(ScenarioEnvironment, NoEnvironmentIsStillWater) {
  const scenario::Scenario s = scenario::parseScenario(kMinimal, "test.yaml");
  EXPECT_TRUE(s.environment.current.none());
}

TEST(ScenarioEnvironment, CurrentDirectionIsWhereTheWaterFlowsToClockwiseFromNorth) {
  const scenario::Scenario s = scenario::parseScenario(
      std::string(kMinimal) + "environment:\n  current: {speed_mps: 2, direction_deg: 90}\n", "test.yaml");
  const geom::Vec2 c = s.environment.current.at({10, 10});
  EXPECT_NEAR(c.x, 2.0, 1e-12);  // flows to the east
  EXPECT_NEAR(c.y, 0.0, 1e-12);
}

TEST(ScenarioEnvironment, BadCurrentValuesAreNamedWithTheirRange) {
  std::string e = errorOf(std::string(kMinimal) + "environment:\n  current: {speed_mps: 12}\n");
  EXPECT_NE(e.find("'environment.current.speed_mps'"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed [0, 10]"), std::string::npos) << e;
  e = errorOf(std::string(kMinimal) + "environment:\n  current: {speed: 1}\n");
  EXPECT_NE(e.find("'environment.current.speed'"), std::string::npos) << e;
  e = errorOf(
      std::string(kMinimal) +
      "environment:\n  current:\n    vortices:\n      - {centre: [0, 0], core_radius_m: 10, circulation_m2ps: 5000}\n");
  EXPECT_NE(e.find("'environment.current.vortices[0].circulation_m2ps'"), std::string::npos) << e;
  EXPECT_NE(e.find("peak speed"), std::string::npos) << e;
  e = errorOf(std::string(kMinimal) +
              "environment:\n  current:\n    vortices:\n      - {centre: [0, 0], circulation_m2ps: 50}\n");
  EXPECT_NE(e.find("'environment.current.vortices[0].core_radius_m'"), std::string::npos) << e;
}

TEST(ScenarioTarget, OpenWaterEvaderAndItsHorizon) {
  const std::string open_water =
      withLine("  route: [[60, 60]]\n", "  behaviour: open_water\n  open_water_horizon_s: 12\n");
  const scenario::Scenario s = scenario::parseScenario(open_water, "test.yaml");
  EXPECT_EQ(s.target.behaviour, scenario::TargetBehaviour::kOpenWater);
  EXPECT_DOUBLE_EQ(s.target.open_water_horizon_s, 12.0);
  EXPECT_STREQ(scenario::toString(s.target.behaviour), "open_water");
  std::string e = errorOf(withLine("  route: [[60, 60]]\n", "  behaviour: escape\n  open_water_horizon_s: 12\n"));
  EXPECT_NE(e.find("'target.open_water_horizon_s'"), std::string::npos) << e;
  e = errorOf(withLine("  route: [[60, 60]]\n", "  behaviour: open_water\n  open_water_horizon_s: 0\n"));
  EXPECT_NE(e.find("allowed (0, 600]"), std::string::npos) << e;
  e = errorOf(withLine("  route: [[60, 60]]\n", "  behaviour: fastest\n"));
  EXPECT_NE(e.find("open_water"), std::string::npos) << e;  // the error lists the choices
}
