#pragma once
// The scenario's local frame on the Earth. A scenario with `map.origin: {lat_deg, lon_deg}`
// places its world frame (x east, y north, metres) as GeographicLib's LocalCartesian
// east-north plane tangent to the WGS84 ellipsoid at that point, height 0. Every
// conversion between a position in degrees and one in metres goes through here; nothing
// in the project uses a flat-earth formula of its own.

#include <memory>
#include <string>

#include "usv/geometry/vec2.hpp"

namespace usv::geo {

/// A WGS84 position: latitude in degrees north [-90, 90], longitude in degrees east
/// [-180, 180], on the ellipsoid (height 0).
struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// Empty when the point is a valid WGS84 position, otherwise what is wrong with it
/// ("latitude 91 is outside [-90, 90]", "longitude is not finite", ...).
std::string geoPointProblem(GeoPoint point);

class LocalFrame {
 public:
  /// Throws std::invalid_argument naming the problem when `origin` is not a valid position
  /// (geoPointProblem) or lies at a pole (|lat| = 90: east and north are undefined there).
  explicit LocalFrame(GeoPoint origin);
  ~LocalFrame();
  LocalFrame(const LocalFrame& other);
  LocalFrame& operator=(const LocalFrame& other);

  GeoPoint origin() const { return origin_; }

  /// The local position (x east, y north, m) of a WGS84 point, projected onto the tangent
  /// plane (the up component, a few metres per km, is dropped).
  geom::Vec2 toLocal(GeoPoint point) const;

  /// The WGS84 point (on the ellipsoid, height 0) whose toLocal is `local`: the exact
  /// inverse of toLocal.
  GeoPoint toGeodetic(geom::Vec2 local) const;

 private:
  struct Impl;
  GeoPoint origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usv::geo
