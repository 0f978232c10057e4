#include "usv/guidance/orca.hpp"

#include <algorithm>
#include <cmath>

namespace usv::guidance {
namespace {
constexpr double kParallel = 1e-12;

geom::Vec2 unitOr(geom::Vec2 v, geom::Vec2 fallback) {
  const double n = geom::norm(v);
  return n > 1e-12 ? v / n : fallback;
}

/// The smallest change u of the relative velocity `w_rel` that puts it on the boundary of
/// the velocity obstacle of the disc D(p, r) truncated at time `horizon_s`, and the outward
/// normal there.
void leaveVelocityObstacle(geom::Vec2 p, double r, double horizon_s, geom::Vec2 w_rel, geom::Vec2* u,
                           geom::Vec2* normal) {
  const double dist2 = geom::squaredNorm(p);
  const geom::Vec2 cutoff_centre = p / horizon_s;
  const geom::Vec2 w = w_rel - cutoff_centre;
  const double along = geom::dot(w, p);
  // The cut-off arc faces the origin: the directions from its centre within
  // (pi/2 - alpha) of -p, alpha the cone's half angle (sin alpha = r / |p|).
  if (along < 0.0 && along * along > r * r * geom::squaredNorm(w)) {
    const double w_len = geom::norm(w);
    *normal = unitOr(w, unitOr(-p, {1.0, 0.0}));
    *u = *normal * (r / horizon_s - w_len);
    return;
  }
  // Nearer a leg: the side of the axis p the relative velocity lies on picks it.
  const double leg = std::sqrt(std::max(0.0, dist2 - r * r));
  geom::Vec2 direction;
  if (geom::cross(p, w) > 0.0) {
    direction = geom::Vec2{p.x * leg - p.y * r, p.x * r + p.y * leg} / dist2;  // p turned left by alpha
    *normal = geom::perpendicularLeft(direction);
  } else {
    direction = geom::Vec2{p.x * leg + p.y * r, -p.x * r + p.y * leg} / dist2;  // p turned right by alpha
    *normal = -geom::perpendicularLeft(direction);
  }
  *u = direction * geom::dot(w_rel, direction) - w_rel;
}
}  // namespace

HalfPlane orcaHalfPlane(geom::Vec2 own_position_m, geom::Vec2 own_velocity_mps, const OrcaNeighbour& other,
                        double share, const OrcaParams& params) {
  const geom::Vec2 p = other.position_m - own_position_m;
  const geom::Vec2 w_rel = own_velocity_mps - other.velocity_mps;
  const double r = params.combined_radius_m;
  geom::Vec2 u;
  geom::Vec2 normal;
  if (geom::squaredNorm(p) > r * r) {
    leaveVelocityObstacle(p, r, params.time_horizon_s, w_rel, &u, &normal);
  } else {
    // Already too close: leave the disc of the velocities that keep the overlap one more
    // control step (the velocity obstacle truncated at the step), straight away from it.
    const geom::Vec2 w = w_rel - p / params.step_s;
    normal = unitOr(w, unitOr(-p, {1.0, 0.0}));
    u = normal * (r / params.step_s - geom::norm(w));
  }
  return HalfPlane{own_velocity_mps + u * share, normal};
}

std::optional<geom::Vec2> solveVelocityProgram(const std::vector<HalfPlane>& planes, double max_speed_mps,
                                               geom::Vec2 preferred) {
  geom::Vec2 v = preferred;
  if (geom::norm(v) > max_speed_mps) v = geom::normalized(v) * max_speed_mps;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const HalfPlane& plane = planes[i];
    if (plane.contains(v)) continue;
    // The optimum of the first i + 1 constraints lies on plane i's boundary line
    // point + t * direction: find the interval of t the disc and planes 0..i-1 allow.
    const geom::Vec2 direction{plane.normal.y, -plane.normal.x};
    const double b = geom::dot(plane.point, direction);
    const double c = geom::squaredNorm(plane.point) - max_speed_mps * max_speed_mps;
    const double discriminant = b * b - c;
    if (discriminant < 0.0) return std::nullopt;
    double t_low = -b - std::sqrt(discriminant);
    double t_high = -b + std::sqrt(discriminant);
    for (std::size_t j = 0; j < i; ++j) {
      const double denominator = geom::dot(direction, planes[j].normal);
      const double numerator = geom::dot(planes[j].point - plane.point, planes[j].normal);
      if (std::abs(denominator) < kParallel) {
        if (numerator > 1e-9) return std::nullopt;  // parallel and on the far side
        continue;
      }
      const double t = numerator / denominator;
      if (denominator > 0.0) {
        t_low = std::max(t_low, t);
      } else {
        t_high = std::min(t_high, t);
      }
      if (t_low > t_high + 1e-9) return std::nullopt;
    }
    const double t = std::clamp(geom::dot(preferred - plane.point, direction), t_low, std::max(t_low, t_high));
    v = plane.point + direction * t;
  }
  return v;
}

geom::Vec2 chooseVelocity(const VelocityChoice& choice, geom::Vec2 preferred, double tolerance_mps) {
  auto solveShifted = [&](double shift_mps) {
    std::vector<HalfPlane> planes = choice.hard;
    for (const HalfPlane& s : choice.soft) planes.push_back({s.point - s.normal * shift_mps, s.normal});
    return solveVelocityProgram(planes, choice.max_speed_mps, preferred);
  };
  if (auto v = solveShifted(0.0)) return *v;
  // Shifted back by this much every soft plane contains v = 0, which the hard ones allow.
  double feasible = 0.0;
  for (const HalfPlane& s : choice.soft) feasible = std::max(feasible, geom::dot(s.point, s.normal));
  feasible += tolerance_mps;
  double infeasible = 0.0;
  while (feasible - infeasible > tolerance_mps) {
    const double mid = 0.5 * (feasible + infeasible);
    if (solveShifted(mid)) {
      feasible = mid;
    } else {
      infeasible = mid;
    }
  }
  if (auto v = solveShifted(feasible)) return *v;
  return {};  // unreachable: v = 0 meets every plane at that shift
}

std::vector<HalfPlane> headingSector(double heading_rad, double max_turn_rad) {
  const double turn = std::clamp(max_turn_rad, 0.0, geom::kPi / 2.0);
  const geom::Vec2 left_edge = geom::unitVector(heading_rad + turn);
  const geom::Vec2 right_edge = geom::unitVector(heading_rad - turn);
  // Allowed: clockwise of the left edge and counter-clockwise of the right edge.
  return {HalfPlane{{0.0, 0.0}, -geom::perpendicularLeft(left_edge)},
          HalfPlane{{0.0, 0.0}, geom::perpendicularLeft(right_edge)}};
}

}  // namespace usv::guidance
