#include "usv/hunt/approach.hpp"

#include <stdexcept>

namespace usv::hunt {

std::vector<VirtualPoint> circlePoints(const TargetSnapshot& target, int n, double radius_m) {
  if (n < 1) throw std::invalid_argument("circlePoints: n must be >= 1");
  std::vector<VirtualPoint> points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double angle = target.heading_rad + 2.0 * geom::kPi * i / n;
    points.push_back({target.position_m + geom::unitVector(angle) * radius_m, target.velocity_mps});
  }
  return points;
}

}  // namespace usv::hunt
