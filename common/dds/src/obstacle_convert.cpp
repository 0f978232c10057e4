#include "usv/dds/obstacle_convert.hpp"

#include <cmath>

namespace usv::dds {
namespace {

std::string describeShape(const std::string& name) {
  return name.empty() ? std::string("obstacle (unnamed)") : "obstacle '" + name + "'";
}

[[noreturn]] void fail(const std::string& what) { throw ObstacleConversionError(what); }

bool finite(double value) { return std::isfinite(value); }

msg::Point2 toPoint(geom::Vec2 p) {
  msg::Point2 point;
  point.x_m(p.x);
  point.y_m(p.y);
  return point;
}

geom::Vec2 fromPoint(const msg::Point2& p) { return {p.x_m(), p.y_m()}; }

void checkListSize(std::size_t size, const char* list) {
  if (size > kMaxObstaclesPerList) {
    fail(std::string("obstacle map: ") + list + " has " + std::to_string(size) +
         " obstacles; the IDL bound (ObstacleMap." + list + ") is " + std::to_string(kMaxObstaclesPerList));
  }
}

void checkMapScalars(const std::string& scenario_name, geom::Vec2 bounds_min, geom::Vec2 bounds_max,
                     double expansion_coefficient, double safety_margin_m) {
  if (scenario_name.size() > kMaxScenarioNameLength) {
    fail("obstacle map: scenario name of " + std::to_string(scenario_name.size()) +
         " characters exceeds the IDL bound of " + std::to_string(kMaxScenarioNameLength));
  }
  if (!geom::isFinite(bounds_min) || !geom::isFinite(bounds_max) || !(bounds_min.x < bounds_max.x) ||
      !(bounds_min.y < bounds_max.y)) {
    fail("obstacle map: bounds must be finite with bounds_min < bounds_max on both axes");
  }
  if (!finite(expansion_coefficient) || expansion_coefficient < 0.0) {
    fail("obstacle map: expansion_coefficient must be finite and >= 0");
  }
  if (!finite(safety_margin_m) || safety_margin_m < 0.0) {
    fail("obstacle map: safety_margin_m must be finite and >= 0");
  }
}

void checkOrigin(geo::GeoPoint origin) {
  const std::string problem = geo::geoPointProblem(origin);
  if (!problem.empty()) fail("obstacle map: origin: " + problem);
}

std::vector<msg::ObstacleShape> toMessages(const std::vector<geom::Obstacle>& obstacles, const char* list) {
  checkListSize(obstacles.size(), list);
  std::vector<msg::ObstacleShape> shapes;
  shapes.reserve(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    try {
      shapes.push_back(toMessage(obstacles[i]));
    } catch (const ObstacleConversionError& error) {
      fail(std::string("obstacle map: ") + list + "[" + std::to_string(i) + "]: " + error.what());
    }
  }
  return shapes;
}

std::vector<geom::Obstacle> fromMessages(const std::vector<msg::ObstacleShape>& shapes, const char* list) {
  checkListSize(shapes.size(), list);
  std::vector<geom::Obstacle> obstacles;
  obstacles.reserve(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    try {
      obstacles.push_back(fromMessage(shapes[i]));
    } catch (const ObstacleConversionError& error) {
      fail(std::string("obstacle map: ") + list + "[" + std::to_string(i) + "]: " + error.what());
    }
  }
  return obstacles;
}

}  // namespace

msg::ObstacleShape toMessage(const geom::Obstacle& obstacle) {
  const std::string what = describeShape(obstacle.name());
  if (obstacle.name().size() > kMaxObstacleNameLength) {
    fail(what + ": name of " + std::to_string(obstacle.name().size()) + " characters exceeds the IDL bound of " +
         std::to_string(kMaxObstacleNameLength));
  }
  msg::ObstacleShape shape;
  shape.name(obstacle.name());
  shape.inflation_m(obstacle.inflation_m());
  if (const geom::Circle* circle = obstacle.circle()) {
    shape.is_circle(true);
    shape.centre(toPoint(circle->centre));
    shape.radius_m(circle->radius_m);
    return shape;
  }
  const geom::Polygon& polygon = *obstacle.polygon();
  if (polygon.size() > kMaxPolygonVertices) {
    fail(what + ": polygon has " + std::to_string(polygon.size()) +
         " vertices; the IDL bound (ObstacleShape.vertices) is " + std::to_string(kMaxPolygonVertices));
  }
  shape.is_circle(false);
  shape.vertices().reserve(polygon.size());
  for (const geom::Vec2& vertex : polygon.vertices()) shape.vertices().push_back(toPoint(vertex));
  shape.centre(toPoint(polygon.centroid()));
  shape.radius_m(0.0);
  return shape;
}

geom::Obstacle fromMessage(const msg::ObstacleShape& shape) {
  const std::string name = shape.name().to_string();
  const std::string what = describeShape(name);
  const double inflation = shape.inflation_m();
  if (!finite(inflation) || inflation < 0.0) fail(what + ": inflation_m must be finite and >= 0");

  if (shape.is_circle()) {
    const geom::Vec2 centre = fromPoint(shape.centre());
    if (!geom::isFinite(centre)) fail(what + ": circle centre must be finite");
    if (!finite(shape.radius_m()) || !(shape.radius_m() > 0.0)) {
      fail(what + ": circle radius_m must be finite and > 0");
    }
    if (!shape.vertices().empty()) fail(what + ": a circle must have no vertices");
    return geom::Obstacle(name, geom::Circle{centre, shape.radius_m()}, inflation);
  }

  const auto& vertices = shape.vertices();
  if (vertices.size() < 3) {
    fail(what + ": polygon needs at least 3 vertices, has " + std::to_string(vertices.size()));
  }
  if (vertices.size() > kMaxPolygonVertices) {
    fail(what + ": polygon has " + std::to_string(vertices.size()) +
         " vertices; the IDL bound (ObstacleShape.vertices) is " + std::to_string(kMaxPolygonVertices));
  }
  if (shape.radius_m() != 0.0) fail(what + ": polygon radius_m must be 0");
  std::vector<geom::Vec2> points;
  points.reserve(vertices.size());
  for (const msg::Point2& vertex : vertices) points.push_back(fromPoint(vertex));
  try {
    return geom::Obstacle(name, geom::Polygon(std::move(points)), inflation);
  } catch (const std::invalid_argument& error) {
    fail(what + ": invalid polygon: " + error.what());
  }
}

msg::ObstacleMap toMessage(const ObstacleMapData& map) {
  checkMapScalars(map.scenario_name, map.bounds_min, map.bounds_max, map.expansion_coefficient, map.safety_margin_m);
  msg::ObstacleMap message;
  message.scenario_name(map.scenario_name);
  message.bounds_min(toPoint(map.bounds_min));
  message.bounds_max(toPoint(map.bounds_max));
  message.expansion_coefficient(map.expansion_coefficient);
  message.safety_margin_m(map.safety_margin_m);
  message.true_obstacles(toMessages(map.true_obstacles, "true_obstacles"));
  message.planning_obstacles(toMessages(map.planning_obstacles, "planning_obstacles"));
  if (map.origin) {
    checkOrigin(*map.origin);
    message.origin().valid(true);
    message.origin().lat_deg(map.origin->lat_deg);
    message.origin().lon_deg(map.origin->lon_deg);
  }
  return message;
}

ObstacleMapData fromMessage(const msg::ObstacleMap& message) {
  ObstacleMapData map;
  map.scenario_name = message.scenario_name().to_string();
  map.bounds_min = fromPoint(message.bounds_min());
  map.bounds_max = fromPoint(message.bounds_max());
  map.expansion_coefficient = message.expansion_coefficient();
  map.safety_margin_m = message.safety_margin_m();
  checkMapScalars(map.scenario_name, map.bounds_min, map.bounds_max, map.expansion_coefficient, map.safety_margin_m);
  map.true_obstacles = fromMessages(message.true_obstacles(), "true_obstacles");
  map.planning_obstacles = fromMessages(message.planning_obstacles(), "planning_obstacles");
  if (message.origin().valid()) {
    map.origin = geo::GeoPoint{message.origin().lat_deg(), message.origin().lon_deg()};
    checkOrigin(*map.origin);
  }
  return map;
}

}  // namespace usv::dds
