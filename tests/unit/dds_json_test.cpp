// JSON text of the topic types (usv_topic echo), no DDS.
#include <gtest/gtest.h>

#include <limits>

#include "usv/dds/json.hpp"

namespace usv {
namespace {

TEST(DdsJson, VesselStateFieldsInOrderWithEnumNames) {
  msg::VesselState s;
  s.vessel_id(3);
  s.tick(12);
  s.x_m(1.5);
  s.status(msg::VESSEL_LOST);
  EXPECT_EQ(dds::toJson(s),
            "{\"vessel_id\":3,\"sim_time_ns\":0,\"tick\":12,\"x_m\":1.5,\"y_m\":0,\"heading_rad\":0,"
            "\"surge_mps\":0,\"sway_mps\":0,\"yaw_rate_radps\":0,\"status\":\"VESSEL_LOST\"}");
}

TEST(DdsJson, NonFiniteValuesAndUnknownEnumsStayVisible) {
  msg::VesselCommand c;
  c.surge_mps(std::numeric_limits<double>::quiet_NaN());
  c.heading_rad(-std::numeric_limits<double>::infinity());
  c.mode(static_cast<msg::CommandMode>(7));
  const std::string json = dds::toJson(c);
  EXPECT_NE(json.find("\"surge_mps\":\"NaN\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"heading_rad\":\"-Infinity\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"mode\":7"), std::string::npos) << json;
}

TEST(DdsJson, StringsAreEscapedAndSequencesAreArrays) {
  msg::ObstacleShape shape;
  shape.name("a\"b\\c");
  msg::Point2 p;
  p.x_m(1);
  p.y_m(2);
  shape.vertices({p, p});
  const std::string json = dds::toJson(shape);
  EXPECT_NE(json.find("\"name\":\"a\\\"b\\\\c\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"vertices\":[{\"x_m\":1,\"y_m\":2},{\"x_m\":1,\"y_m\":2}]"), std::string::npos) << json;
}

}  // namespace
}  // namespace usv
