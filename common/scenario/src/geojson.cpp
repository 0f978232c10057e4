#include "usv/scenario/geojson.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "usv/scenario/limits.hpp"

namespace usv::scenario {
namespace {

using Json = nlohmann::json;

/// Names one feature in error messages: "feature 3 (id \"skerry\")".
std::string describeFeature(const Json& feature, std::size_t index) {
  std::string text = "feature " + std::to_string(index);
  if (feature.is_object()) {
    if (feature.contains("id") && (feature["id"].is_string() || feature["id"].is_number())) {
      text += " (id " + feature["id"].dump() + ")";
    } else if (feature.contains("properties") && feature["properties"].is_object() &&
               feature["properties"].contains("name") && feature["properties"]["name"].is_string()) {
      text += " (name " + feature["properties"]["name"].dump() + ")";
    }
  }
  return text;
}

std::string featureName(const Json& feature, std::size_t index) {
  if (feature.contains("properties") && feature["properties"].is_object()) {
    const Json& properties = feature["properties"];
    if (properties.contains("name") && properties["name"].is_string()) return properties["name"].get<std::string>();
  }
  if (feature.contains("id")) {
    if (feature["id"].is_string()) return feature["id"].get<std::string>();
    if (feature["id"].is_number_integer()) return std::to_string(feature["id"].get<long long>());
  }
  return "feature_" + std::to_string(index);
}

class FeatureReader {
 public:
  FeatureReader(std::string where, const geo::LocalFrame& frame, const geom::Aabb& bounds)
      : where_(std::move(where)), frame_(frame), bounds_(bounds) {}

  [[noreturn]] void fail(const std::string& problem) const { throw GeoJsonError(where_ + ": " + problem); }

  /// One polygon (an array of linear rings): its outer ring as local vertices.
  std::vector<geom::Vec2> outerRing(const Json& rings, const std::string& what) const {
    if (!rings.is_array() || rings.empty()) fail(what + ": a Polygon's coordinates must be a non-empty array of rings");
    const Json& ring = rings[0];
    if (!ring.is_array()) fail(what + ": the outer ring must be an array of [lon, lat] positions");
    for (std::size_t r = 1; r < rings.size(); ++r) {
      if (!rings[r].is_array()) fail(what + ": ring " + std::to_string(r) + " must be an array of positions");
    }
    // RFC 7946: a linear ring has at least 4 positions and ends where it starts.
    if (ring.size() < 4) {
      fail(what + ": the outer ring has " + std::to_string(ring.size()) +
           " positions; a closed ring needs at least 4 (the first repeated last)");
    }
    std::vector<geo::GeoPoint> points;
    points.reserve(ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) points.push_back(position(ring[i], what, i));
    const geo::GeoPoint first = points.front(), last = points.back();
    if (first.lat_deg != last.lat_deg || first.lon_deg != last.lon_deg) {
      fail(what + ": the outer ring is not closed (its last position must repeat the first)");
    }
    points.pop_back();
    if (points.size() > limits::kMaxPolygonVertices) {
      fail(what + ": the outer ring has " + std::to_string(points.size()) + " vertices; allowed 3 .. " +
           std::to_string(limits::kMaxPolygonVertices) + " (ObstacleShape.vertices is sequence<Point2, " +
           std::to_string(limits::kMaxPolygonVertices) + "> in idl/usv.idl)");
    }
    std::vector<geom::Vec2> local;
    local.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const geom::Vec2 p = frame_.toLocal(points[i]);
      if (!bounds_.contains(p)) {
        std::ostringstream out;
        out.precision(10);
        out << what << ": position " << i << " (lon " << points[i].lon_deg << ", lat " << points[i].lat_deg
            << ") is at (" << p.x << ", " << p.y << ") m in the local frame, outside map.bounds [" << bounds_.min.x
            << ", " << bounds_.max.x << "] x [" << bounds_.min.y << ", " << bounds_.max.y << "]";
        fail(out.str());
      }
      local.push_back(p);
    }
    return local;
  }

 private:
  geo::GeoPoint position(const Json& p, const std::string& what, std::size_t i) const {
    const std::string at = what + ": position " + std::to_string(i);
    if (!p.is_array() || p.size() < 2 || p.size() > 3) fail(at + " must be [lon, lat] or [lon, lat, altitude]");
    for (const Json& value : p) {
      if (!value.is_number()) fail(at + " must hold numbers, got " + p.dump());
    }
    const geo::GeoPoint point{p[1].get<double>(), p[0].get<double>()};
    const std::string problem = geo::geoPointProblem(point);
    if (!problem.empty()) fail(at + " " + p.dump() + ": " + problem + " (GeoJSON positions are [lon, lat])");
    return point;
  }

  std::string where_;
  const geo::LocalFrame& frame_;
  geom::Aabb bounds_;
};

}  // namespace

std::vector<geom::Obstacle> parseGeoJsonObstacles(const std::string& text, const std::string& origin,
                                                  const geo::LocalFrame& frame, const geom::Aabb& bounds) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw GeoJsonError(origin + ": not valid JSON: " + e.what());
  }
  if (!root.is_object() || !root.contains("type") || root["type"] != "FeatureCollection") {
    throw GeoJsonError(origin +
                       ": the top level must be a GeoJSON FeatureCollection ({\"type\": \"FeatureCollection\", ...})");
  }
  if (!root.contains("features") || !root["features"].is_array()) {
    throw GeoJsonError(origin + ": 'features' must be an array");
  }
  std::vector<geom::Obstacle> obstacles;
  const Json& features = root["features"];
  for (std::size_t index = 0; index < features.size(); ++index) {
    const Json& feature = features[index];
    const FeatureReader reader(origin + ": " + describeFeature(feature, index), frame, bounds);
    if (!feature.is_object() || !feature.contains("type") || feature["type"] != "Feature") {
      reader.fail("must be an object with \"type\": \"Feature\"");
    }
    if (!feature.contains("geometry") || !feature["geometry"].is_object()) reader.fail("has no geometry object");
    const Json& geometry = feature["geometry"];
    if (!geometry.contains("type") || !geometry["type"].is_string()) reader.fail("geometry has no type");
    if (!geometry.contains("coordinates")) reader.fail("geometry has no coordinates");
    const std::string type = geometry["type"].get<std::string>();
    const Json& coordinates = geometry["coordinates"];
    std::vector<Json> polygons;
    if (type == "Polygon") {
      polygons.push_back(coordinates);
    } else if (type == "MultiPolygon") {
      if (!coordinates.is_array() || coordinates.empty()) {
        reader.fail("a MultiPolygon's coordinates must be a non-empty array of polygons");
      }
      for (const Json& polygon : coordinates) polygons.push_back(polygon);
    } else {
      reader.fail("geometry type '" + type + "' is not an island; allowed: Polygon, MultiPolygon");
    }
    const std::string name = featureName(feature, index);
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      const std::string part = polygons.size() > 1 ? "polygon " + std::to_string(k) : "polygon";
      const std::string obstacle_name = polygons.size() > 1 ? name + "_" + std::to_string(k + 1) : name;
      if (obstacle_name.empty() || obstacle_name.size() > limits::kMaxObstacleNameLength) {
        reader.fail("name '" + obstacle_name + "' is " + std::to_string(obstacle_name.size()) +
                    " bytes long; allowed 1 .. " + std::to_string(limits::kMaxObstacleNameLength) +
                    " (ObstacleShape.name is string<64>)");
      }
      std::vector<geom::Vec2> ring = reader.outerRing(polygons[k], part);
      try {
        obstacles.emplace_back(obstacle_name, geom::Polygon(std::move(ring)));
      } catch (const std::invalid_argument& e) {
        reader.fail(part + ": not a usable polygon in the local frame: " + e.what());
      }
    }
  }
  return obstacles;
}

std::vector<geom::Obstacle> loadGeoJsonObstacles(const std::string& path, const geo::LocalFrame& frame,
                                                 const geom::Aabb& bounds) {
  std::ifstream in(path);
  if (!in) throw GeoJsonError(path + ": cannot open the GeoJSON file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseGeoJsonObstacles(buffer.str(), path, frame, bounds);
}

}  // namespace usv::scenario
