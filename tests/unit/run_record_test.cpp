// result.json's bookkeeping (world/simulator/run_record.cpp), no DDS: collisions by kind, the
// strategy's own collisions, and one lost_vessels entry per vessel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "run_record.hpp"
#include "usv/scenario/scenario.hpp"

using namespace usv;

namespace {
// The text of the JSON array after `"key":`, brackets included (no nested arrays in it).
std::string arrayOf(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":[");
  if (at == std::string::npos) return "";
  const std::size_t open = json.find('[', at);
  return json.substr(open, json.find(']', open) - open + 1);
}

// The JSON without its layout whitespace (and the spaces inside strings: none is compared).
std::string compact(std::string json) {
  json.erase(std::remove_if(json.begin(), json.end(), [](unsigned char c) { return std::isspace(c) != 0; }),
             json.end());
  return json;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

dynamics::VesselCommand ahead(double surge) {
  dynamics::VesselCommand c;
  c.surge_mps = surge;
  return c;
}
}  // namespace

TEST(RunRecord, CollisionsByKindAndEachLostVesselOnce) {
  // The target (turning at most 0.05 rad/s) runs onto the reef; vessel 2 sails into the rock.
  const auto s = scenario::parseScenario(R"(
name: books
map:
  bounds: {min: [-300, -300], max: [300, 300]}
  safety_margin_m: 1.0
  obstacles:
    - {name: reef, circle: {centre: [60, 0], radius_m: 10}}
    - {name: rock, circle: {centre: [-40, 100], radius_m: 10}}
vessels:
  - {id: 1, start: [-100, -100]}
  - {id: 2, start: [-100, 100]}
target:
  start: [0, 0]
  heading_deg: 0
  route: [[200, 0]]
  limits: {max_yaw_rate_radps: 0.05}
simulation: {step_s: 0.05, time_limit_s: 60}
)",
                                         "books.yaml");
  sim::WorldSimulator world(s);
  ASSERT_EQ(world.applyCommand(1, ahead(1.0)), sim::CommandResult::kAccepted);
  ASSERT_EQ(world.applyCommand(2, ahead(10.0)), sim::CommandResult::kAccepted);
  for (int i = 0; i < 400 && world.collisions().size() < 2; ++i) world.step();
  ASSERT_EQ(world.collisions().size(), 2u);
  ASSERT_EQ(world.findVessel(2)->status, sim::VesselStatus::kCollided);
  EXPECT_FALSE(world.markLost(2, "process gone"));  // collided, then its agent went
  ASSERT_TRUE(world.markLost(1, "silent"));
  world.readmit(1);
  world.step();
  ASSERT_TRUE(world.markLost(1, "process gone"));  // lost a second time

  world::RunSummary summary;
  summary.scenario_name = "books";
  summary.time_mode = "lockstep";
  const std::string json = compact(world::resultJson(world, summary));
  EXPECT_NE(json.find("\"collisions\":2,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"strategy_collisions\":1,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"collisions_by_kind\":{\"vessel-obstacle\":1,\"vessel-vessel\":0,\"vessel-target\":0,"
                      "\"target-obstacle\":1}"),
            std::string::npos)
      << json;
  const std::string events = arrayOf(json, "collision_events");
  EXPECT_NE(
      events.find("\"kind\":\"target-obstacle\",\"vessel_id\":0,\"other\":\"reef\",\"counts_against_strategy\":false"),
      std::string::npos)
      << events;
  EXPECT_NE(
      events.find("\"kind\":\"vessel-obstacle\",\"vessel_id\":2,\"other\":\"rock\",\"counts_against_strategy\":true"),
      std::string::npos)
      << events;
  const std::string lost = arrayOf(json, "lost_vessels");
  EXPECT_EQ(occurrences(lost, "\"id\":"), 1u) << lost;
  EXPECT_NE(lost.find("\"id\":1,"), std::string::npos) << lost;
  EXPECT_NE(lost.find("\"reason\":\"silent\",\"times_lost\":2,\"status\":\"lost\""), std::string::npos) << lost;
}

TEST(RunRecord, LeastVesselSeparationNamesThePairAndTheTime) {
  // Vessels 1 and 2 sail towards each other (closest at contact); vessel 3 stays far away.
  const auto s = scenario::parseScenario(R"(
name: least
map:
  bounds: {min: [-300, -300], max: [300, 300]}
vessels:
  - {id: 1, start: [-200, 200]}
  - {id: 2, start: [-150, 200], heading_deg: 180}
  - {id: 3, start: [200, -200]}
target:
  start: [0, 0]
  heading_deg: 0
  route: [[200, 0]]
simulation: {step_s: 0.05, time_limit_s: 60}
)",
                                         "least.yaml");
  sim::WorldSimulator world(s);
  world.applyCommand(1, ahead(5.0));
  world.applyCommand(2, ahead(5.0));
  world.applyCommand(3, ahead(0.0));
  for (int i = 0; i < 200; ++i) world.step();
  const sim::LeastSeparation& least = world.leastVesselSeparation();
  EXPECT_EQ(least.vessel_a, 1);
  EXPECT_EQ(least.vessel_b, 2);
  EXPECT_LT(least.distance_m, 0.5);
  // 50 m between centres, 44 m hull to hull, closed at up to 10 m/s after the surge lag.
  EXPECT_GT(least.sim_time_s, 4.0);
  EXPECT_LT(least.sim_time_s, 10.0);
  world::RunSummary summary;
  summary.scenario_name = "least";
  summary.time_mode = "lockstep";
  const std::string json = compact(world::resultJson(world, summary));
  EXPECT_NE(json.find("\"least_vessel_separation\":{\"distance_m\":"), std::string::npos) << json;
  EXPECT_NE(json.find("\"vessel_ids\":[1,2]}"), std::string::npos) << json;
}
