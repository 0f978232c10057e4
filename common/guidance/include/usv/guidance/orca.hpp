#pragma once
// Optimal reciprocal collision avoidance between USVs (van den Berg, Guy, Lin, Manocha,
// "Reciprocal n-body collision avoidance", ISRR 2009 / Springer 2011), written from the
// published method: every pair of vessels within reach gives each of them a half-plane of
// velocities (ORCA) that keeps them apart for a time horizon if both pick from it, each
// taking its share of the avoidance; a 2-D linear program picks the velocity nearest the
// preferred one inside every half-plane and inside the vessel's own velocity set (no
// reverse, its speed limit, the headings it can turn to soon, and no approach into an
// expanded obstacle faster than it could stop short of it).

#include <optional>
#include <vector>

#include "usv/geometry/vec2.hpp"

namespace usv::guidance {

/// Velocities v with dot(v - point, normal) >= 0 (normal: unit, pointing into the allowed side).
struct HalfPlane {
  geom::Vec2 point;
  geom::Vec2 normal;
  bool contains(geom::Vec2 v, double tolerance = 1e-9) const { return geom::dot(v - point, normal) >= -tolerance; }
};

/// The other vessel as seen by one vessel's avoidance.
struct OrcaNeighbour {
  geom::Vec2 position_m;
  geom::Vec2 velocity_mps;
  /// True when the other vessel runs the same avoidance (an active USV): each takes half
  /// of the avoidance. False for a hull that will not move aside (lost or collided): this
  /// vessel takes all of it.
  bool reciprocates = true;
};

struct OrcaParams {
  double combined_radius_m = 18.5;  // centre-to-centre distance kept between the two vessels, m
  double time_horizon_s = 5.0;      // avoid collisions this far ahead, s
  double step_s = 0.05;             // control step: an overlap is resolved within one step, s
};

/// The ORCA half-plane of velocities for vessel A against B (both given in the world frame).
/// Outside overlap: the truncated velocity obstacle of B for the horizon, u the smallest
/// change of the relative velocity that leaves it, A takes `share` of u. In overlap (already
/// closer than the combined radius): the same with the cut-off disc of one control step.
HalfPlane orcaHalfPlane(geom::Vec2 own_position_m, geom::Vec2 own_velocity_mps, const OrcaNeighbour& other,
                        double share, const OrcaParams& params);

/// Velocity nearest `preferred` inside the disc |v| <= max_speed and every half-plane, or
/// nothing when they have no common point. Half-planes are added one at a time (the
/// incremental 2-D linear program); the order is the input order, so the result is
/// deterministic.
std::optional<geom::Vec2> solveVelocityProgram(const std::vector<HalfPlane>& planes, double max_speed_mps,
                                               geom::Vec2 preferred);

/// The vessel's velocity set and its avoidance constraints.
struct VelocityChoice {
  std::vector<HalfPlane> hard;  // the vessel's own limits: always hold (each contains v = 0)
  std::vector<HalfPlane> soft;  // the ORCA half-planes: may be relaxed when they conflict
  double max_speed_mps = 0.0;
};

/// Velocity nearest `preferred` within the hard constraints and the speed disc that
/// satisfies every soft half-plane; when no velocity does, the one that violates the worst
/// soft half-plane least (all soft half-planes shifted back by the same smallest distance,
/// found by bisection to `tolerance_mps`). v = 0 satisfies every hard constraint, so there
/// is always an answer.
geom::Vec2 chooseVelocity(const VelocityChoice& choice, geom::Vec2 preferred, double tolerance_mps = 1e-3);

/// The hard half-planes of a vessel that cannot reverse and turns at most
/// `max_turn_rad` (<= pi/2) from `heading_rad` over the avoidance's planning step: the
/// sector between heading - max_turn and heading + max_turn.
std::vector<HalfPlane> headingSector(double heading_rad, double max_turn_rad);

}  // namespace usv::guidance
