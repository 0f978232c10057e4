#include "usv/geo/local_frame.hpp"

#include <cmath>
#include <stdexcept>

#include <GeographicLib/LocalCartesian.hpp>

namespace usv::geo {

std::string geoPointProblem(GeoPoint point) {
  if (!std::isfinite(point.lat_deg)) return "latitude is not finite";
  if (!std::isfinite(point.lon_deg)) return "longitude is not finite";
  if (point.lat_deg < -90.0 || point.lat_deg > 90.0) {
    return "latitude " + std::to_string(point.lat_deg) + " is outside [-90, 90]";
  }
  if (point.lon_deg < -180.0 || point.lon_deg > 180.0) {
    return "longitude " + std::to_string(point.lon_deg) + " is outside [-180, 180]";
  }
  return {};
}

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian cartesian;
};

LocalFrame::LocalFrame(GeoPoint origin) : origin_(origin) {
  const std::string problem = geoPointProblem(origin);
  if (!problem.empty()) throw std::invalid_argument("map origin: " + problem);
  if (std::abs(origin.lat_deg) == 90.0) {
    throw std::invalid_argument("map origin: a pole has no east and north directions");
  }
  impl_ = std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.lat_deg, origin.lon_deg, 0.0)});
}

LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(const LocalFrame& other) : origin_(other.origin_), impl_(std::make_unique<Impl>(*other.impl_)) {}
LocalFrame& LocalFrame::operator=(const LocalFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}

geom::Vec2 LocalFrame::toLocal(GeoPoint point) const {
  double east = 0.0, north = 0.0, up = 0.0;
  impl_->cartesian.Forward(point.lat_deg, point.lon_deg, 0.0, east, north, up);
  return {east, north};
}

GeoPoint LocalFrame::toGeodetic(geom::Vec2 local) const {
  // The point of the ellipsoid (height 0) straight below or above (x, y) along the frame's
  // up axis, so that toLocal(toGeodetic(p)) gives p back: (x, y, 0) itself lies d^2 / 2R
  // above the ellipsoid (0.5 m at 2.5 km) and would come back displaced sideways.
  double lat = 0.0, lon = 0.0, height = 0.0, up = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    impl_->cartesian.Reverse(local.x, local.y, up, lat, lon, height);
    if (std::abs(height) < 1e-6) break;
    up -= height;
  }
  return {lat, lon};
}

}  // namespace usv::geo
