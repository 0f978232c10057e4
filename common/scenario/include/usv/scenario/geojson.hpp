#pragma once
// Obstacles from a GeoJSON file (RFC 7946): a FeatureCollection whose features are
// Polygons or MultiPolygons of (lon, lat) positions in WGS84, e.g. islands drawn in a GIS
// tool. Each polygon's outer ring becomes one true obstacle in the scenario's local frame
// (geo::LocalFrame of map.origin); inner rings (lakes, lagoons enclosed by the land) are
// land to a hull that cannot reach them and are filled. Malformed geometry, a position
// outside [-180, 180] x [-90, 90], a vertex outside the map bounds or an unusable polygon
// (self-intersecting, fewer than 3 or more than 256 distinct vertices) is a GeoJsonError
// naming the file, the feature (index, and its "id" or "name" when it has one) and the
// problem.

#include <stdexcept>
#include <string>
#include <vector>

#include "usv/geo/local_frame.hpp"
#include "usv/geometry/obstacle.hpp"

namespace usv::scenario {

class GeoJsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses GeoJSON text; `origin` names it in errors (the file path). Obstacle names are the
/// feature's properties.name, else its id, else "feature_N" (N its index); the polygons of a
/// MultiPolygon get "_1", "_2", ... appended. Names longer than the IDL's 64 bytes are
/// errors.
std::vector<geom::Obstacle> parseGeoJsonObstacles(const std::string& text, const std::string& origin,
                                                  const geo::LocalFrame& frame, const geom::Aabb& bounds);

/// Reads the file and parses it as parseGeoJsonObstacles does.
std::vector<geom::Obstacle> loadGeoJsonObstacles(const std::string& path, const geo::LocalFrame& frame,
                                                 const geom::Aabb& bounds);

}  // namespace usv::scenario
