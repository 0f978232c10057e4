// Obstacle message <-> domain conversion: round trips, IDL limits, malformed input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "usv/dds/obstacle_convert.hpp"

// Inside namespace usv, "dds::" means usv::dds (Fast DDS 2.9 declares a global ::dds).
namespace usv {
namespace {

using dds::ObstacleConversionError;

geom::Obstacle square(const std::string& name, geom::Vec2 centre, double half, double inflation = 0.0) {
  return geom::Obstacle(name,
                        geom::Polygon({centre + geom::Vec2{-half, -half}, centre + geom::Vec2{half, -half},
                                       centre + geom::Vec2{half, half}, centre + geom::Vec2{-half, half}}),
                        inflation);
}

geom::Obstacle regularPolygon(std::size_t vertices, double radius) {
  std::vector<geom::Vec2> points;
  for (std::size_t i = 0; i < vertices; ++i) {
    const double angle = 2.0 * geom::kPi * static_cast<double>(i) / static_cast<double>(vertices);
    points.push_back(radius * geom::unitVector(angle));
  }
  return geom::Obstacle("ring", geom::Polygon(std::move(points)));
}

msg::Point2 point(double x, double y) {
  msg::Point2 p;
  p.x_m(x);
  p.y_m(y);
  return p;
}

msg::ObstacleShape triangleShape() {
  msg::ObstacleShape shape;
  shape.name("tri");
  shape.is_circle(false);
  shape.vertices({point(0, 0), point(4, 0), point(0, 3)});
  return shape;
}

msg::ObstacleShape circleShape() {
  msg::ObstacleShape shape;
  shape.name("buoy");
  shape.is_circle(true);
  shape.centre(point(5, -2));
  shape.radius_m(1.5);
  return shape;
}

dds::ObstacleMapData smallMap() {
  dds::ObstacleMapData map;
  map.scenario_name = "harbour";
  map.bounds_min = {-100, -50};
  map.bounds_max = {100, 50};
  map.expansion_coefficient = 0.2;
  map.safety_margin_m = 3.0;
  map.true_obstacles = {square("pier", {10, 10}, 5), geom::Obstacle("rock", geom::Circle{{-20, 0}, 4})};
  map.planning_obstacles = geom::expandForPlanning(map.true_obstacles, map.expansion_coefficient, map.safety_margin_m);
  return map;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST(ObstacleConvert, PolygonRoundTripKeepsCounterClockwiseVerticesAndInflation) {
  const geom::Obstacle original = square("pier", {10, 10}, 5, 1.25);
  const msg::ObstacleShape shape = dds::toMessage(original);
  EXPECT_FALSE(shape.is_circle());
  EXPECT_EQ(shape.name().to_string(), "pier");
  ASSERT_EQ(shape.vertices().size(), 4u);
  EXPECT_DOUBLE_EQ(shape.centre().x_m(), 10.0);
  EXPECT_DOUBLE_EQ(shape.centre().y_m(), 10.0);
  EXPECT_DOUBLE_EQ(shape.radius_m(), 0.0);
  EXPECT_DOUBLE_EQ(shape.inflation_m(), 1.25);

  const geom::Obstacle back = dds::fromMessage(shape);
  ASSERT_NE(back.polygon(), nullptr);
  EXPECT_EQ(back.polygon()->vertices(), original.polygon()->vertices());
  EXPECT_GT(geom::signedArea(back.polygon()->vertices()), 0.0);
  EXPECT_DOUBLE_EQ(back.inflation_m(), 1.25);
  EXPECT_EQ(back.name(), "pier");
}

TEST(ObstacleConvert, CircleRoundTrip) {
  const geom::Obstacle original("buoy", geom::Circle{{5, -2}, 1.5}, 0.5);
  const msg::ObstacleShape shape = dds::toMessage(original);
  EXPECT_TRUE(shape.is_circle());
  EXPECT_TRUE(shape.vertices().empty());
  const geom::Obstacle back = dds::fromMessage(shape);
  ASSERT_NE(back.circle(), nullptr);
  EXPECT_EQ(back.circle()->centre, (geom::Vec2{5, -2}));
  EXPECT_DOUBLE_EQ(back.circle()->radius_m, 1.5);
  EXPECT_DOUBLE_EQ(back.inflation_m(), 0.5);
}

TEST(ObstacleConvert, ClockwisePolygonFromOutsideIsStoredCounterClockwise) {
  msg::ObstacleShape shape = triangleShape();
  shape.vertices({point(0, 0), point(0, 3), point(4, 0)});  // clockwise
  const geom::Obstacle obstacle = dds::fromMessage(shape);
  EXPECT_GT(geom::signedArea(obstacle.polygon()->vertices()), 0.0);
}

TEST(ObstacleConvert, MapRoundTrip) {
  const dds::ObstacleMapData map = smallMap();
  const dds::ObstacleMapData back = dds::fromMessage(dds::toMessage(map));
  EXPECT_EQ(back.scenario_name, "harbour");
  EXPECT_EQ(back.bounds_min, map.bounds_min);
  EXPECT_EQ(back.bounds_max, map.bounds_max);
  EXPECT_DOUBLE_EQ(back.expansion_coefficient, 0.2);
  EXPECT_DOUBLE_EQ(back.safety_margin_m, 3.0);
  ASSERT_EQ(back.true_obstacles.size(), 2u);
  ASSERT_EQ(back.planning_obstacles.size(), 2u);
  EXPECT_EQ(back.true_obstacles[0].polygon()->vertices(), map.true_obstacles[0].polygon()->vertices());
  EXPECT_TRUE(back.true_obstacles[1].isCircle());
  EXPECT_DOUBLE_EQ(back.planning_obstacles[1].inflation_m(), map.planning_obstacles[1].inflation_m());
}

TEST(ObstacleConvert, LimitsOfTheIdlAreErrorsNamingTheLimit) {
  EXPECT_NO_THROW(dds::toMessage(regularPolygon(dds::kMaxPolygonVertices, 50.0)));
  try {
    dds::toMessage(regularPolygon(dds::kMaxPolygonVertices + 1, 50.0));
    FAIL() << "257 vertices accepted";
  } catch (const ObstacleConversionError& error) {
    EXPECT_NE(std::string(error.what()).find("256"), std::string::npos) << error.what();
  }

  dds::ObstacleMapData map = smallMap();
  map.true_obstacles.assign(dds::kMaxObstaclesPerList + 1, square("box", {0, 0}, 1));
  try {
    dds::toMessage(map);
    FAIL() << "513 obstacles accepted";
  } catch (const ObstacleConversionError& error) {
    EXPECT_NE(std::string(error.what()).find("512"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("true_obstacles"), std::string::npos) << error.what();
  }

  EXPECT_THROW(dds::toMessage(square(std::string(65, 'n'), {0, 0}, 1)), ObstacleConversionError);
  EXPECT_NO_THROW(dds::toMessage(square(std::string(64, 'n'), {0, 0}, 1)));
  map = smallMap();
  map.scenario_name = std::string(129, 's');
  EXPECT_THROW(dds::toMessage(map), ObstacleConversionError);
}

TEST(ObstacleConvert, MalformedShapesFromOutsideAreErrorsNotCrashes) {
  auto expectRejected = [](const msg::ObstacleShape& shape, const std::string& expected_text) {
    try {
      dds::fromMessage(shape);
      ADD_FAILURE() << "accepted a shape that should fail with '" << expected_text << "'";
    } catch (const ObstacleConversionError& error) {
      EXPECT_NE(std::string(error.what()).find(expected_text), std::string::npos) << error.what();
    }
  };

  msg::ObstacleShape shape = triangleShape();
  shape.vertices({point(0, 0), point(1, 1)});
  expectRejected(shape, "at least 3");

  shape = triangleShape();
  shape.vertices({point(0, 0), point(kNaN, 1), point(0, 1)});
  expectRejected(shape, "invalid polygon");

  shape = triangleShape();
  shape.vertices({point(0, 0), point(2, 2), point(2, 0), point(0, 2)});  // bow tie
  expectRejected(shape, "invalid polygon");

  shape = triangleShape();
  shape.vertices({point(0, 0), point(1, 1), point(2, 2)});  // collinear: zero area
  expectRejected(shape, "invalid polygon");

  shape = triangleShape();
  shape.vertices().assign(dds::kMaxPolygonVertices + 1, point(0, 0));
  expectRejected(shape, "256");

  shape = triangleShape();
  shape.radius_m(2.0);
  expectRejected(shape, "radius_m must be 0");

  shape = triangleShape();
  shape.inflation_m(-1.0);
  expectRejected(shape, "inflation_m");

  shape = circleShape();
  shape.radius_m(0.0);
  expectRejected(shape, "radius_m must be finite and > 0");

  shape = circleShape();
  shape.radius_m(std::numeric_limits<double>::infinity());
  expectRejected(shape, "radius_m must be finite and > 0");

  shape = circleShape();
  shape.centre(point(kNaN, 0));
  expectRejected(shape, "centre must be finite");

  shape = circleShape();
  shape.vertices({point(0, 0)});
  expectRejected(shape, "no vertices");
}

TEST(ObstacleConvert, MalformedMapNamesTheListAndIndex) {
  msg::ObstacleMap message = dds::toMessage(smallMap());
  message.planning_obstacles()[1].radius_m(-3.0);
  try {
    dds::fromMessage(message);
    FAIL() << "accepted a negative circle radius";
  } catch (const ObstacleConversionError& error) {
    EXPECT_NE(std::string(error.what()).find("planning_obstacles[1]"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("rock"), std::string::npos) << error.what();
  }

  message = dds::toMessage(smallMap());
  message.bounds_max(point(-200, 0));
  EXPECT_THROW(dds::fromMessage(message), ObstacleConversionError);
  message = dds::toMessage(smallMap());
  message.expansion_coefficient(kNaN);
  EXPECT_THROW(dds::fromMessage(message), ObstacleConversionError);
  message = dds::toMessage(smallMap());
  message.safety_margin_m(-1.0);
  EXPECT_THROW(dds::fromMessage(message), ObstacleConversionError);
  message = dds::toMessage(smallMap());
  message.true_obstacles().assign(dds::kMaxObstaclesPerList + 1, triangleShape());
  EXPECT_THROW(dds::fromMessage(message), ObstacleConversionError);
}

// map.origin travels on the map (issue 12): absent stays absent, present comes back, and an
// origin that is no WGS84 position is refused both ways.
TEST(ObstacleConvert, MapOriginRoundTripsAndIsValidated) {
  dds::ObstacleMapData map;
  map.scenario_name = "chart";
  map.bounds_min = {-100, -100};
  map.bounds_max = {100, 100};
  EXPECT_FALSE(dds::toMessage(map).origin().valid());
  EXPECT_FALSE(dds::fromMessage(dds::toMessage(map)).origin.has_value());
  map.origin = geo::GeoPoint{59.33, 18.9};
  const msg::ObstacleMap message = dds::toMessage(map);
  EXPECT_TRUE(message.origin().valid());
  const dds::ObstacleMapData back = dds::fromMessage(message);
  ASSERT_TRUE(back.origin.has_value());
  EXPECT_EQ(back.origin->lat_deg, 59.33);
  EXPECT_EQ(back.origin->lon_deg, 18.9);
  msg::ObstacleMap bad = message;
  bad.origin().lat_deg(std::numeric_limits<double>::quiet_NaN());
  try {
    dds::fromMessage(bad);
    ADD_FAILURE() << "a NaN origin was accepted";
  } catch (const ObstacleConversionError& e) {
    EXPECT_NE(std::string(e.what()).find("origin: latitude is not finite"), std::string::npos) << e.what();
  }
  map.origin = geo::GeoPoint{0.0, 200.0};
  EXPECT_THROW(dds::toMessage(map), ObstacleConversionError);
}

}  // namespace usv
