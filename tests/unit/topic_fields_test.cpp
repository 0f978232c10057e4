// The field lists of the topic types (usv/dds/topic_fields.hpp) against idl/usv.idl and
// docs/topics.md, and against the run-log rows' lists (usv/record/row_fields.hpp) that the
// recorder and the world copy messages into. No DDS. Both are generated from the IDL
// (idl/generate_fields.py); the IDL is read here independently of the generator.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "usv/dds/topic_fields.hpp"
#include "usv/record/enum_names.hpp"
#include "usv/record/row_fields.hpp"

namespace usv {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The names declared in `<keyword> <type> { ... };` of idl/usv.idl, in order: the last
/// word before ';' of a struct's field, the first word of an enum's value.
std::vector<std::string> idlNames(const std::string& keyword, const std::string& type) {
  const std::string idl = readFile(std::string(USV_SOURCE_DIR) + "/idl/usv.idl");
  const std::size_t start = idl.find(keyword + " " + type + " {");
  if (start == std::string::npos) return {};
  const std::size_t end = idl.find("};", start);
  std::istringstream body(idl.substr(start, end - start));
  const std::regex name(keyword == "struct" ? R"(\s(\w+);)" : R"((\w+))");
  std::vector<std::string> names;
  std::string line;
  std::getline(body, line);  // the line that opens the block
  while (std::getline(body, line)) {
    line = line.substr(0, line.find("//"));
    std::smatch m;
    if (std::regex_search(line, m, name)) names.push_back(m[1]);
  }
  return names;
}

template <class Msg>
std::vector<std::string> listed() {
  std::vector<std::string> names;
  dds::visitFields(Msg{}, [&](const char* name, const auto&) { names.emplace_back(name); });
  return names;
}

template <class Msg>
void expectListedAsInIdl(const std::string& type) {
  const std::vector<std::string> in_idl = idlNames("struct", type);
  ASSERT_FALSE(in_idl.empty()) << "no struct " << type << " in idl/usv.idl";
  EXPECT_EQ(listed<Msg>(), in_idl) << "usv/dds/topic_fields.hpp lists " << type << " unlike idl/usv.idl";
  const std::string doc = readFile(std::string(USV_SOURCE_DIR) + "/docs/topics.md");
  for (const std::string& name : in_idl) {
    EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << type << "." << name << " is not in docs/topics.md";
  }
}

TEST(TopicFields, EveryTypeListsTheFieldsOfItsIdlStructInOrder) {
  expectListedAsInIdl<msg::Point2>("Point2");
  expectListedAsInIdl<msg::GeoOrigin>("GeoOrigin");
  expectListedAsInIdl<msg::VesselState>("VesselState");
  expectListedAsInIdl<msg::TargetState>("TargetState");
  expectListedAsInIdl<msg::ObstacleShape>("ObstacleShape");
  expectListedAsInIdl<msg::ObstacleMap>("ObstacleMap");
  expectListedAsInIdl<msg::RunStatus>("RunStatus");
  expectListedAsInIdl<msg::VesselCommand>("VesselCommand");
  expectListedAsInIdl<msg::PlannedPath>("PlannedPath");
  expectListedAsInIdl<msg::Assignment>("Assignment");
  expectListedAsInIdl<msg::HuntStatus>("HuntStatus");
  expectListedAsInIdl<msg::FleetState>("FleetState");
  expectListedAsInIdl<msg::FleetAssignment>("FleetAssignment");
  expectListedAsInIdl<msg::VesselReport>("VesselReport");
}

TEST(TopicFields, EnumNamesAreThoseOfTheIdl) {
  for (const record::IdlEnum& e : record::kIdlEnums) {
    const std::vector<std::string> in_idl = idlNames("enum", e.name);
    ASSERT_FALSE(in_idl.empty()) << "no enum " << e.name << " in idl/usv.idl";
    EXPECT_EQ(std::vector<std::string>(e.values.begin(), e.values.end()), in_idl) << e.name;
  }
}

TEST(TopicFields, MessagesCopyIntoTheirRowsFieldForField) {
  msg::VesselState state;
  state.vessel_id(3);
  state.sim_time_ns(-5);
  state.tick(7);
  state.sway_mps(0.25);
  state.status(msg::VESSEL_LOST);
  record::VesselStateRow state_row;
  dds::copyFields(state, state_row);
  EXPECT_EQ(state_row.vessel_id, 3);
  EXPECT_EQ(state_row.sim_time_ns, -5);
  EXPECT_EQ(state_row.tick, 7u);
  EXPECT_EQ(state_row.sway_mps, 0.25);
  EXPECT_EQ(state_row.status, static_cast<int>(msg::VESSEL_LOST));

  msg::Assignment assignment;
  assignment.point().x_m(4.5);
  assignment.point().y_m(-1.5);
  assignment.arrival_speed_mps(2.0);
  record::AssignmentRow assignment_row;
  dds::copyFields(assignment, assignment_row);
  EXPECT_EQ(assignment_row.point.x_m, 4.5);
  EXPECT_EQ(assignment_row.point.y_m, -1.5);
  EXPECT_EQ(assignment_row.arrival_speed_mps, 2.0);

  msg::HuntStatus hunt;
  hunt.strategy("paper");
  hunt.formation_centre().y_m(9.0);
  record::HuntStatusRow hunt_row;
  dds::copyFields(hunt, hunt_row);
  EXPECT_EQ(hunt_row.strategy, "paper");
  EXPECT_EQ(hunt_row.formation_centre.y_m, 9.0);

  msg::VesselReport report;
  report.fix_quality(static_cast<msg::FixQuality>(99));  // kept raw, for the world to refuse
  report.yaw_rate_valid(true);
  report.yaw_rate_radps(0.125);
  record::VesselReportRow report_row;
  report_row.tick = 42;  // the row's own field, after the report's
  dds::copyFields(report, report_row);
  EXPECT_EQ(report_row.fix_quality, 99u);
  EXPECT_TRUE(report_row.yaw_rate_valid);
  EXPECT_EQ(report_row.yaw_rate_radps, 0.125);
  EXPECT_EQ(report_row.tick, 42u);

  msg::PlannedPath path;
  path.waypoints({msg::Point2{}, msg::Point2{}});
  path.waypoints()[1].x_m(3.0);
  record::PlannedPathRow path_row;
  dds::copyFields(path, path_row);
  ASSERT_EQ(path_row.waypoints.size(), 2u);
  EXPECT_EQ(path_row.waypoints[1].x_m, 3.0);

  msg::ObstacleShape shape;
  shape.name("reef");
  shape.vertices({msg::Point2{}});
  shape.vertices()[0].y_m(-2.0);
  shape.inflation_m(1.5);
  msg::ObstacleMap map;
  map.scenario_name("bay");
  map.bounds_max().x_m(450.0);
  map.planning_obstacles({shape});
  map.origin().valid(true);  // not logged: the row ends before it
  record::ObstacleMapRow map_row;
  dds::copyFields(map, map_row);
  EXPECT_EQ(map_row.scenario_name, "bay");
  EXPECT_EQ(map_row.bounds_max.x_m, 450.0);
  EXPECT_TRUE(map_row.true_obstacles.empty());
  ASSERT_EQ(map_row.planning_obstacles.size(), 1u);
  EXPECT_EQ(map_row.planning_obstacles[0].name, "reef");
  EXPECT_EQ(map_row.planning_obstacles[0].inflation_m, 1.5);
  ASSERT_EQ(map_row.planning_obstacles[0].vertices.size(), 1u);
  EXPECT_EQ(map_row.planning_obstacles[0].vertices[0].y_m, -2.0);

  // The other rows pair up too (a disagreement throws).
  record::TargetStateRow target_row;
  record::RunStatusRow status_row;
  record::VesselCommandRow command_row;
  EXPECT_NO_THROW(dds::copyFields(msg::TargetState{}, target_row));
  EXPECT_NO_THROW(dds::copyFields(msg::RunStatus{}, status_row));
  EXPECT_NO_THROW(dds::copyFields(msg::VesselCommand{}, command_row));
}

struct Misnamed {
  double x_m = 0.0;
  double z_m = 0.0;
};

template <class F>
void visitFields(Misnamed& r, F&& f) {
  f("x_m", r.x_m);
  f("z_m", r.z_m);
}

TEST(TopicFields, ListsThatDisagreeAreRefused) {
  Misnamed plain;
  EXPECT_THROW(dds::copyFields(msg::Point2{}, plain), std::logic_error);
}

}  // namespace
}  // namespace usv
