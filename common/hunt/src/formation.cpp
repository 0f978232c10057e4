#include "usv/hunt/formation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace usv::hunt {

double uArrayClearance(double a_m, double b_m) {
  // Squared distance x^2 + (x^2/a - b)^2 is least at x^2 = a b - a^2 / 2 when that is >= 0.
  if (b_m >= a_m / 2.0) return std::sqrt(a_m * b_m - a_m * a_m / 4.0);
  return std::abs(b_m);
}

double smallestAllowedB(double a_m, double lambda_m) {
  const double b = lambda_m * lambda_m / a_m + a_m / 4.0;
  return b >= a_m / 2.0 ? b : lambda_m;
}

bool lambdaConditionHolds(const UArrayParams& p) { return p.b_m >= smallestAllowedB(p.a_m, p.lambda_m) - 1e-9; }

TargetFrame targetFrame(geom::Vec2 target_m, geom::Vec2 p_mid_m, double fallback_heading_rad) {
  geom::Vec2 towards_p_mid = p_mid_m - target_m;
  if (geom::norm(towards_p_mid) < 1e-6) towards_p_mid = geom::unitVector(fallback_heading_rad);
  TargetFrame f;
  f.origin_m = target_m;
  f.y_axis = -geom::normalized(towards_p_mid);
  f.x_axis = {f.y_axis.y, -f.y_axis.x};  // y turned 90 degrees clockwise
  return f;
}

double eq16Spacing(double v_ship_mps, double v_goal_mps, double eta, geom::Vec2 p_mid_m, geom::Vec2 target_m) {
  if (!(eta > 0.0) || !(v_goal_mps > 0.0)) throw std::invalid_argument("eq16Spacing: eta and v_goal must be > 0");
  const double manhattan = std::abs(p_mid_m.x - target_m.x) + std::abs(p_mid_m.y - target_m.y);
  return v_ship_mps * manhattan / (eta * v_goal_mps);
}

std::vector<double> uArraySlotOffsets(int n, double spacing_m) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const int rank = (i + 1) / 2;
    x.push_back((i % 2 == 1 ? 1.0 : -1.0) * rank * spacing_m);
  }
  return x;
}

std::vector<VirtualPoint> uArraySlots(const TargetFrame& frame, int n, const UArrayParams& params, double spacing_m,
                                      geom::Vec2 velocity_mps) {
  std::vector<VirtualPoint> slots;
  for (double x : uArraySlotOffsets(n, spacing_m)) {
    const double y = x * x / params.a_m - params.b_m;
    slots.push_back({frame.toWorld({x, y}), velocity_mps});
  }
  return slots;
}

double eq18Factor(double v_goal_mps, double w_goal_radps, const std::vector<double>& v_ships_mps,
                  const std::vector<double>& w_ships_radps) {
  if (v_ships_mps.empty() || v_ships_mps.size() != w_ships_radps.size()) {
    throw std::invalid_argument("eq18Factor: one speed and one yaw rate per vessel");
  }
  double sum_w = 0.0, sum_v = 0.0, sum_wv = 0.0;
  for (std::size_t i = 0; i < v_ships_mps.size(); ++i) {
    sum_w += w_ships_radps[i];
    sum_v += v_ships_mps[i];
    sum_wv += w_ships_radps[i] * v_ships_mps[i];
  }
  const double n = static_cast<double>(v_ships_mps.size());
  return n * (v_goal_mps * sum_w + w_goal_radps * sum_v) / sum_wv;
}

std::vector<VirtualPoint> blockSlots(const TargetSnapshot& target, int n, double radius_m, double escape_heading_rad,
                                     double step_rad) {
  std::vector<VirtualPoint> slots;
  for (int i = 0; i < n; ++i) {
    const double sign = i % 2 == 0 ? 1.0 : -1.0;  // (-1)^i
    const double angle = escape_heading_rad + sign * ((i + 1) / 2) * step_rad;
    slots.push_back({target.position_m + geom::unitVector(angle) * radius_m, target.velocity_mps});
  }
  return slots;
}

}  // namespace usv::hunt

namespace usv::hunt {

std::vector<VirtualPoint> shoreAwareCirclePoints(const TargetSnapshot& target, int n, double radius_m,
                                                 const std::vector<double>& closed_headings_rad) {
  if (closed_headings_rad.empty()) return circlePoints(target, n, radius_m);
  if (n < 1) throw std::invalid_argument("shoreAwareCirclePoints: n must be >= 1");
  std::vector<double> closed;
  for (const double h : closed_headings_rad) {
    const double wrapped = std::fmod(h, 2.0 * geom::kPi);
    closed.push_back(wrapped < 0.0 ? wrapped + 2.0 * geom::kPi : wrapped);
  }
  std::sort(closed.begin(), closed.end());
  // The widest open arc runs from closed[k] counter-clockwise to the next closed heading.
  double widest = closed.front() + 2.0 * geom::kPi - closed.back();
  double start = closed.back();
  for (std::size_t i = 1; i < closed.size(); ++i) {
    if (closed[i] - closed[i - 1] > widest) {
      widest = closed[i] - closed[i - 1];
      start = closed[i - 1];
    }
  }
  std::vector<VirtualPoint> points;
  for (int i = 0; i < n; ++i) {
    const double angle = start + widest * (i + 1) / (n + 1);
    points.push_back({target.position_m + geom::unitVector(angle) * radius_m, target.velocity_mps});
  }
  return points;
}

bool slotOnWater(geom::Vec2 p, const std::vector<geom::Obstacle>& expanded, const geom::Aabb& bounds) {
  if (!bounds.contains(p)) return false;
  for (const geom::Obstacle& o : expanded) {
    if (o.contains(p)) return false;
  }
  return true;
}

std::vector<VirtualPoint> keepSlotsOffLand(std::vector<VirtualPoint> slots, geom::Vec2 centre,
                                           const std::vector<geom::Obstacle>& expanded, const geom::Aabb& bounds,
                                           double separation_m) {
  std::vector<geom::Vec2> placed;
  for (const VirtualPoint& s : slots) {
    if (slotOnWater(s.position_m, expanded, bounds)) placed.push_back(s.position_m);
  }
  constexpr double kStep_rad = 3.0 * geom::kPi / 180.0;
  for (VirtualPoint& slot : slots) {
    if (slotOnWater(slot.position_m, expanded, bounds)) continue;
    const geom::Vec2 offset = slot.position_m - centre;
    const double radius = std::max(geom::norm(offset), 5.0);
    const double angle = geom::headingOf(offset);
    std::optional<geom::Vec2> best, best_crowded;
    double best_d = 1e300, best_crowded_d = 1e300;
    for (const double scale : {1.0, 0.8, 1.2, 0.6, 1.4, 0.4, 1.6, 2.0, 3.0, 4.0}) {
      for (int k = 0; k <= 60; ++k) {
        for (const double sign : {1.0, -1.0}) {
          const geom::Vec2 p = centre + geom::unitVector(angle + sign * k * kStep_rad) * (radius * scale);
          if (!slotOnWater(p, expanded, bounds)) continue;
          const double d = geom::distance(p, slot.position_m);
          bool crowded = false;
          for (const geom::Vec2& q : placed) crowded = crowded || geom::distance(p, q) < separation_m;
          if (!crowded && d < best_d) best_d = d, best = p;
          if (d < best_crowded_d) best_crowded_d = d, best_crowded = p;
        }
      }
      if (best) break;  // the nearest circle with room wins
    }
    if (!best) best = best_crowded;
    if (best) {
      slot.position_m = *best;
      placed.push_back(*best);
    }
  }
  return slots;
}

}  // namespace usv::hunt
