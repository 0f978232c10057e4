#pragma once
// Shortest Dubins paths (forward-only, curvature <= 1/rho) between planar poses, written
// for the benchmark's OMPL baseline: Debian's OMPL 1.5.2 DubinsStateSpace aborts on an
// internal assertion for long paths (distance / radius in the hundreds), so the benchmark
// derives its own state space from SE2StateSpace on top of this.
//
// The six words LSL, RSR, LSR, RSL, RLR, LRL in the normalised frame of Shkel and
// Lumelsky ("Classification of the Dubins set", 2001): the start at the origin with
// heading alpha, the goal at (d, 0) with heading beta, lengths in units of rho.

#include <array>

namespace usv::bench {

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  // rad, from the x axis
};

struct DubinsPath {
  // Segment kinds: +1 left, 0 straight, -1 right; lengths in units of rho.
  std::array<int, 3> kind{0, 0, 0};
  std::array<double, 3> length{0.0, 0.0, 0.0};
  double rho = 1.0;
  bool valid = false;
  double total() const { return rho * (length[0] + length[1] + length[2]); }
  /// Total |heading change|, rad.
  double turning() const;
};

DubinsPath shortestDubins(const Pose& from, const Pose& to, double rho);
/// The pose at arc length s (clamped to [0, total]) along the path from `from`.
Pose dubinsPoseAt(const Pose& from, const DubinsPath& path, double s);

}  // namespace usv::bench
