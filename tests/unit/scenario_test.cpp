#include <gtest/gtest.h>

#include <string>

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
  EXPECT_NE(errorOf(withLine("  - {id: 1, start: [-50, -50]}", "  - {id: 1, start: [-50, -50]}\n  - {id: 1, start: [-60, -50]}"))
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
