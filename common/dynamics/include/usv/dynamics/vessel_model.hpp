#pragma once
// 3-DOF kinematics of a surface vessel (Eq. 3 of the paper): eta' = J(psi) nu with
// eta = [x, y, psi] in the world frame and nu = [u, v, r] in the body frame, plus the
// limits and first-order lags the paper only names (max surge speed, max yaw rate,
// response time constants).

#include "usv/geometry/vec2.hpp"
#include "usv/settings/field_table.hpp"

namespace usv::dynamics {

struct VesselLimits {
  double max_surge_mps = 15.0;         // u_max, m/s (Table 1: u = 15)
  double max_yaw_rate_radps = 1.0;     // r_max, rad/s (Table 1: r = 1)
  double surge_time_constant_s = 1.0;  // first-order lag of u towards the commanded u, s
  double yaw_time_constant_s = 0.4;    // first-order lag of r towards the commanded r, s
  double heading_gain_per_s = 2.0;     // heading-hold loop: r_cmd = gain * heading error, 1/s
  double length_m = 6.0;               // hull length (footprint), m
  double beam_m = 2.5;                 // hull width (footprint), m
  /// Minimum turning radius at full speed, u_max / r_max, m.
  double minTurningRadius_m() const { return max_surge_mps / max_yaw_rate_radps; }
};

/// The hull's settings as a scenario file writes them (the `vessel_model:` section, and a
/// target's `limits:`): key, unit, range, doc line; the defaults are VesselLimits{}'s.
/// docs/scenario.md's vessel_model rows are held to it (tests/unit/settings_doc_test.cpp).
const settings::FieldTable<VesselLimits>& vesselLimitsFields();

struct VesselState {
  geom::Vec2 position_m;        // world frame
  double heading_rad = 0.0;     // psi, from the x axis, counter-clockwise
  double surge_mps = 0.0;       // u
  double sway_mps = 0.0;        // v (kept 0 by this kinematic model unless set)
  double yaw_rate_radps = 0.0;  // r

  /// World-frame velocity J(psi) [u, v].
  geom::Vec2 velocity_mps() const;
};

struct VesselCommand {
  enum class Mode { kYawRate, kHeading };
  Mode mode = Mode::kYawRate;
  double surge_mps = 0.0;
  double yaw_rate_radps = 0.0;  // used in kYawRate
  double heading_rad = 0.0;     // used in kHeading
};

/// Why a command was refused; kAccepted when it is valid for these limits.
enum class CommandCheck { kAccepted, kNotFinite, kSurgeOutOfRange, kYawRateOutOfRange, kHeadingOutOfRange };
CommandCheck checkCommand(const VesselCommand& command, const VesselLimits& limits);
const char* describe(CommandCheck check);

/// Advances the state by dt_s under the command: the commanded surge and yaw rate are
/// clamped to the limits and reached with first-order lags, then Eq. 3 is integrated
/// exactly for constant (u, v, r) over the step (arc of a circle).
VesselState step(const VesselState& state, const VesselCommand& command, const VesselLimits& limits, double dt_s);

/// Integrates Eq. 3 for constant body velocities over dt_s (exact circular-arc solution).
VesselState integratePose(const VesselState& state, double dt_s);

}  // namespace usv::dynamics
