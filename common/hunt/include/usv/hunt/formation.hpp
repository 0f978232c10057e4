#pragma once
// Formation geometry of the paper's hunt (Sec. 4.2), as read in docs/paper-mapping.md:
// the U-shaped ambush array (Eq. 14-17), the circles (Eq. 18-24) and the blocking fan
// (Eq. 26). Points are returned in the world frame.

#include <vector>

#include "usv/geometry/obstacle.hpp"
#include "usv/hunt/approach.hpp"

namespace usv::hunt {

/// The U is y = x^2 / a - b in the target frame (see TargetFrame).
struct UArrayParams {
  double a_m = 20.0;       // width factor a (Table 1), m
  double b_m = 190.0;      // distance factor b (Table 1), m
  double eta = 8.0;        // compaction factor of Eq. 16 (larger: tighter U)
  double lambda_m = 50.0;  // least distance between the U and the target, m
};

/// Least distance from the origin to the parabola y = x^2 / a - b.
double uArrayClearance(double a_m, double b_m);
/// The condition of Eq. 15 in this reading: the U keeps at least lambda from the target,
/// i.e. b >= lambda^2 / a + a / 4 (when b >= a / 2; else b >= lambda).
bool lambdaConditionHolds(const UArrayParams& params);
/// The smallest b that satisfies the condition for a and lambda.
double smallestAllowedB(double a_m, double lambda_m);

/// Eq. 14's frame: origin at the target, y axis along the ray from P_mid to the target,
/// x axis 90 degrees clockwise of y.
struct TargetFrame {
  geom::Vec2 origin_m;
  geom::Vec2 x_axis;
  geom::Vec2 y_axis;
  geom::Vec2 toWorld(geom::Vec2 local) const { return origin_m + x_axis * local.x + y_axis * local.y; }
  geom::Vec2 toLocal(geom::Vec2 world) const {
    const geom::Vec2 d = world - origin_m;
    return {geom::dot(d, x_axis), geom::dot(d, y_axis)};
  }
};
/// When P_mid coincides with the target, the frame follows `fallback_heading_rad`
/// (the target's heading) as the direction from the target to P_mid.
TargetFrame targetFrame(geom::Vec2 target_m, geom::Vec2 p_mid_m, double fallback_heading_rad);

/// Eq. 16: spacing of successive slots along x, v_ship * D / (eta * v_goal), with D the
/// Manhattan distance from P_mid to the target.
double eq16Spacing(double v_ship_mps, double v_goal_mps, double eta, geom::Vec2 p_mid_m, geom::Vec2 target_m);
/// x of each slot: 0, +s, -s, +2s, -2s, ... (a U symmetric about x = 0).
std::vector<double> uArraySlotOffsets(int n, double spacing_m);
/// The U's slots in the world frame, each moving with `velocity_mps`.
std::vector<VirtualPoint> uArraySlots(const TargetFrame& frame, int n, const UArrayParams& params, double spacing_m,
                                      geom::Vec2 velocity_mps);

/// Eq. 18 as printed, n (v_goal sum(w_i) + w_goal sum(v_i)) / sum(w_i v_i): a number
/// without unit that docs/paper-mapping.md scales by a length to give Rv.
double eq18Factor(double v_goal_mps, double w_goal_radps, const std::vector<double>& v_ships_mps,
                  const std::vector<double>& w_ships_radps);

/// Eq. 26: the blocking fan, theta_i = theta_run + (-1)^i floor((i + 1) / 2) * step, on the
/// circle of radius_m about the target (slot 0 straight along the escape heading).
std::vector<VirtualPoint> blockSlots(const TargetSnapshot& target, int n, double radius_m, double escape_heading_rad,
                                     double step_rad);

}  // namespace usv::hunt

namespace usv::hunt {

/// The capture/encircling circle beside land (docs/paper-mapping.md, "Capture near land"):
/// with no closed heading, circlePoints (point 0 straight ahead). Otherwise the n points
/// share the widest arc of open headings between closed ones (`closed_headings_rad`, e.g.
/// from shoreClosedHeadings), evenly, with a gap of arc / (n + 1) to the land on each side:
/// the land is the rest of the ring, and no point is spent on it.
std::vector<VirtualPoint> shoreAwareCirclePoints(const TargetSnapshot& target, int n, double radius_m,
                                                 const std::vector<double>& closed_headings_rad);

/// Where a slot may be given: inside `bounds` and outside every (expanded) obstacle.
bool slotOnWater(geom::Vec2 p, const std::vector<geom::Obstacle>& expanded, const geom::Aabb& bounds);

/// Every slot that lies in an expanded obstacle or off the map is moved to the nearest
/// free point: first along its own circle about `centre` (3 degree steps, either way),
/// then on circles 20 %, 40 %, ... nearer to and farther from the centre, at least
/// separation_m from the slots already placed. Slots on water are kept as they are.
/// A slot with no free point within four times its radius keeps the nearest free point
/// found without the separation (the slots are never left on land unless no water lies
/// that near at all).
std::vector<VirtualPoint> keepSlotsOffLand(std::vector<VirtualPoint> slots, geom::Vec2 centre,
                                           const std::vector<geom::Obstacle>& expanded, const geom::Aabb& bounds,
                                           double separation_m);

}  // namespace usv::hunt
