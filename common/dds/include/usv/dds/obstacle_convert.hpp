#pragma once
// Conversion between the IDL obstacle messages (usv::msg::ObstacleShape / ObstacleMap)
// and the domain type usv::geom::Obstacle, both directions, with validation: a malformed
// shape received from outside (a bridge, another vendor's stack) is reported as an
// ObstacleConversionError naming the shape and the problem, never a crash.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "usv/geo/local_frame.hpp"
#include "usv/geometry/obstacle.hpp"
#include "usv/idl/usv.h"

namespace usv::dds {

/// Bounds of the IDL sequences and strings (idl/usv.idl). Sending more is an error: the
/// generated code would otherwise truncate names silently and fail to serialise.
inline constexpr std::size_t kMaxObstaclesPerList = 512;    // ObstacleMap.*_obstacles
inline constexpr std::size_t kMaxPolygonVertices = 256;     // ObstacleShape.vertices
inline constexpr std::size_t kMaxObstacleNameLength = 64;   // ObstacleShape.name
inline constexpr std::size_t kMaxScenarioNameLength = 128;  // ObstacleMap.scenario_name

class ObstacleConversionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The content of usv/obstacle_map in domain types.
struct ObstacleMapData {
  std::string scenario_name;
  geom::Vec2 bounds_min;               ///< south-west corner of the map boundary, m
  geom::Vec2 bounds_max;               ///< north-east corner, m
  double expansion_coefficient = 0.0;  ///< E of Eq. 4, >= 0
  double safety_margin_m = 0.0;        ///< >= 0, m
  std::vector<geom::Obstacle> true_obstacles;
  std::vector<geom::Obstacle> planning_obstacles;
  /// The scenario's map.origin: the WGS84 point of the world frame's origin (ObstacleMap
  /// origin.valid = true); empty for a purely local map. geo::LocalFrame converts.
  std::optional<geo::GeoPoint> origin;
};

/// Polygon cores are sent counter-clockwise with their area centroid as `centre` and
/// radius 0; circles with no vertices. Throws ObstacleConversionError for a polygon of
/// more than kMaxPolygonVertices vertices or a name longer than kMaxObstacleNameLength.
msg::ObstacleShape toMessage(const geom::Obstacle& obstacle);

/// Throws ObstacleConversionError for a malformed shape: circle with a non-finite centre,
/// a radius <= 0 or vertices; polygon with fewer than 3 or more than kMaxPolygonVertices
/// vertices, non-finite or self-intersecting or zero-area vertices, or a radius != 0;
/// negative or non-finite inflation. Polygons in either winding are accepted (stored
/// counter-clockwise); `centre` of a polygon is ignored (recomputed).
geom::Obstacle fromMessage(const msg::ObstacleShape& shape);

/// Throws ObstacleConversionError for more than kMaxObstaclesPerList obstacles in a list
/// (naming the limit), a scenario name over kMaxScenarioNameLength, non-finite bounds or
/// bounds with min >= max, a negative or non-finite E or margin, an origin that is not a
/// WGS84 position (geo::geoPointProblem), or any bad obstacle.
msg::ObstacleMap toMessage(const ObstacleMapData& map);

/// Validates as toMessage does, plus every shape as fromMessage(ObstacleShape) does; the
/// error names the list and index of the offending shape.
ObstacleMapData fromMessage(const msg::ObstacleMap& map);

}  // namespace usv::dds
