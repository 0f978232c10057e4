#include "usv/guidance/current_compensation.hpp"

#include <cmath>

namespace usv::guidance {

geom::Vec2 throughWater(geom::Vec2 over_ground_mps, geom::Vec2 current_mps, double max_speed_mps) {
  if (current_mps.x == 0.0 && current_mps.y == 0.0) return over_ground_mps;
  const geom::Vec2 wanted = over_ground_mps - current_mps;
  const double ground_speed = geom::norm(over_ground_mps);
  if (geom::norm(wanted) <= max_speed_mps || ground_speed < 1e-9) {
    if (geom::norm(wanted) <= max_speed_mps) return wanted;
    return geom::normalized(wanted) * max_speed_mps;  // hold station against a current too strong
  }
  // Largest g with |g d - c| = max: g^2 - 2 g (d.c) + |c|^2 - max^2 = 0.
  const geom::Vec2 d = over_ground_mps / ground_speed;
  const double along = geom::dot(d, current_mps);
  const double discriminant = along * along - geom::dot(current_mps, current_mps) + max_speed_mps * max_speed_mps;
  if (discriminant >= 0.0) {
    const double g = along + std::sqrt(discriminant);
    if (g > 0.0) return d * g - current_mps;
  }
  // No ground speed holds the course: fight the cross-course drift with all the hull has.
  const geom::Vec2 cross = current_mps - d * along;
  return geom::normalized(cross) * -max_speed_mps;
}

}  // namespace usv::guidance
