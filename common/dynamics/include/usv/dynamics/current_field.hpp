#pragma once
// Ocean current (the paper's future work, Sec. 6): a uniform current plus optional
// Lamb-Oseen vortices. The world adds the current at a hull's position to its
// water-relative velocity J(psi) [u, v]: velocity over ground = through water + current.
// Frame: world x east, y north, m/s (docs/scenario.md, environment.current).

#include <vector>

#include "usv/dynamics/vessel_model.hpp"
#include "usv/geometry/vec2.hpp"

namespace usv::dynamics {

/// A Lamb-Oseen vortex: tangential speed Gamma / (2 pi r) (1 - exp(-r^2 / rc^2)), finite at
/// the centre, decaying as 1 / r far out. Positive circulation turns counter-clockwise seen
/// from above.
struct Vortex {
  geom::Vec2 centre_m;
  double core_radius_m = 50.0;    // rc
  double circulation_m2ps = 0.0;  // Gamma
  /// Largest tangential speed, reached at r = 1.1209 rc: 0.63817 Gamma / (2 pi rc), m/s.
  double peakSpeed_mps() const;
};

class CurrentField {
 public:
  CurrentField() = default;
  CurrentField(geom::Vec2 uniform_mps, std::vector<Vortex> vortices);

  /// Water velocity over ground at p, world frame, m/s.
  geom::Vec2 at(geom::Vec2 p) const;
  /// No current anywhere: the world then integrates exactly as without one.
  bool none() const { return uniform_.x == 0.0 && uniform_.y == 0.0 && vortices_.empty(); }
  geom::Vec2 uniform_mps() const { return uniform_; }
  const std::vector<Vortex>& vortices() const { return vortices_; }

 private:
  geom::Vec2 uniform_;
  std::vector<Vortex> vortices_;
};

/// The uniform part from the nautical "set and drift": the direction the water flows TO,
/// degrees clockwise from north, and its speed.
geom::Vec2 currentFromSet(double speed_mps, double direction_to_deg);

/// The uniform current as a scenario sets it (`environment.current`): the drift and the set,
/// the direction the water flows TO, clockwise from north (radians here, degrees in the file).
struct CurrentSet {
  double speed_mps = 0.0;
  double direction_to_rad = 0.0;
  /// World frame (x east, y north), m/s.
  geom::Vec2 velocity_mps() const;
};

/// The strongest tidal races run at about 5 m/s; this leaves room and refuses typos.
constexpr double kMaxCurrentSpeed_mps = 10.0;

/// `environment.current`'s uniform part as a file writes it; docs/scenario.md's rows are held
/// to it (tests/unit/settings_doc_test.cpp).
const settings::FieldTable<CurrentSet>& currentSetFields();
/// One entry of `environment.current.vortices` but its centre (a point, read by the loader);
/// both settings are required. The peak speed's bound (kMaxCurrentSpeed_mps) is the loader's.
const settings::FieldTable<Vortex>& vortexFields();

/// Ground speed of a hull sailing through the water at speed_mps that holds the course
/// from -> to in the current at the leg's midpoint (the crab-angle solution); 0 when the
/// current is too strong to hold that course. speed_mps itself with no current.
double groundSpeedAlong(const CurrentField& current, geom::Vec2 from, geom::Vec2 to, double speed_mps);

/// dynamics::step through the water, then the drift: the hull is carried by the current
/// at the midpoint of its water-relative displacement. With no current it is exactly step().
VesselState stepInCurrent(const VesselState& state, const VesselCommand& command, const VesselLimits& limits,
                          double dt_s, const CurrentField& current);

}  // namespace usv::dynamics
