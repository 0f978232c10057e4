#include "usv/dynamics/vessel_model.hpp"

#include <algorithm>
#include <cmath>

namespace usv::dynamics {

const settings::FieldTable<VesselLimits>& vesselLimitsFields() {
  using settings::Range;
  using L = VesselLimits;
  const auto field = [](auto... args) { return settings::numberField<L>(args...); };
  // Upper ends far beyond any real vessel, low enough that a typo such as 1e300 is refused
  // instead of overflowing the geometry or the simulation: 100 m/s is ~194 knots, 10 rad/s
  // a full turn in 0.6 s; the largest ships are ~460 m long; a side under 0.1 m is no boat
  // (and no usable footprint).
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<VesselLimits> table = {
      field("max_surge_mps", "m/s", Range::aboveUpTo(0.0, 100.0), [](L& l) -> double& { return l.max_surge_mps; },
            "u of Table 1"),
      field("max_yaw_rate_radps", "rad/s", Range::aboveUpTo(0.0, 10.0),
            [](L& l) -> double& { return l.max_yaw_rate_radps; }, "r of Table 1"),
      field("surge_time_constant_s", "s", Range::aboveUpTo(0.0, 600.0),
            [](L& l) -> double& { return l.surge_time_constant_s; }, "first-order lag of the surge speed"),
      field("yaw_time_constant_s", "s", Range::aboveUpTo(0.0, 600.0),
            [](L& l) -> double& { return l.yaw_time_constant_s; }, "first-order lag of the yaw rate"),
      field("heading_gain_per_s", "1/s", Range::aboveUpTo(0.0, 100.0),
            [](L& l) -> double& { return l.heading_gain_per_s; },
            "yaw rate per radian of heading error (heading commands, agents' steering)"),
      field("length_m", "m", Range::closed(0.1, 500.0), [](L& l) -> double& { return l.length_m; },
            "hull length along the heading (footprint: a rectangle centred on the position, used for collisions)"),
      field("beam_m", "m", Range::closed(0.1, 100.0), [](L& l) -> double& { return l.beam_m; },
            "hull width across the heading (footprint)"),
  };
  // clang-format on
  return table;
}

geom::Vec2 VesselState::velocity_mps() const { return geom::rotated({surge_mps, sway_mps}, heading_rad); }

CommandCheck checkCommand(const VesselCommand& command, const VesselLimits& limits) {
  if (!std::isfinite(command.surge_mps) || !std::isfinite(command.yaw_rate_radps) ||
      !std::isfinite(command.heading_rad)) {
    return CommandCheck::kNotFinite;
  }
  if (command.surge_mps < 0.0 || command.surge_mps > limits.max_surge_mps) {
    return CommandCheck::kSurgeOutOfRange;
  }
  if (command.mode == VesselCommand::Mode::kYawRate && std::abs(command.yaw_rate_radps) > limits.max_yaw_rate_radps) {
    return CommandCheck::kYawRateOutOfRange;
  }
  if (command.mode == VesselCommand::Mode::kHeading && std::abs(command.heading_rad) > geom::kPi + 1e-9) {
    return CommandCheck::kHeadingOutOfRange;
  }
  return CommandCheck::kAccepted;
}

const char* describe(CommandCheck check) {
  switch (check) {
    case CommandCheck::kAccepted: return "accepted";
    case CommandCheck::kNotFinite: return "non-finite value";
    case CommandCheck::kSurgeOutOfRange: return "surge outside [0, max_surge_mps]";
    case CommandCheck::kYawRateOutOfRange: return "yaw rate outside [-max_yaw_rate, max_yaw_rate]";
    case CommandCheck::kHeadingOutOfRange: return "heading outside [-pi, pi]";
  }
  return "unknown";
}

VesselState integratePose(const VesselState& state, double dt_s) {
  VesselState next = state;
  const double r = state.yaw_rate_radps;
  const geom::Vec2 body_velocity{state.surge_mps, state.sway_mps};
  geom::Vec2 displacement_body;
  if (std::abs(r * dt_s) < 1e-9) {
    displacement_body = body_velocity * dt_s;
  } else {
    // Exact integral of R(psi0 + r t) [u, v] dt over [0, dt], expressed in the initial body frame.
    const double s = std::sin(r * dt_s) / r;
    const double c = (1.0 - std::cos(r * dt_s)) / r;
    displacement_body = {s * body_velocity.x - c * body_velocity.y, c * body_velocity.x + s * body_velocity.y};
  }
  next.position_m = state.position_m + geom::rotated(displacement_body, state.heading_rad);
  next.heading_rad = geom::wrapAngle(state.heading_rad + r * dt_s);
  return next;
}

VesselState step(const VesselState& state, const VesselCommand& command, const VesselLimits& limits, double dt_s) {
  const double surge_target = std::clamp(command.surge_mps, 0.0, limits.max_surge_mps);
  double yaw_target = command.yaw_rate_radps;
  if (command.mode == VesselCommand::Mode::kHeading) {
    yaw_target = limits.heading_gain_per_s * geom::angleDifference(command.heading_rad, state.heading_rad);
  }
  yaw_target = std::clamp(yaw_target, -limits.max_yaw_rate_radps, limits.max_yaw_rate_radps);

  // First-order lags, discretised exactly for the step so large steps cannot overshoot.
  const double surge_blend = 1.0 - std::exp(-dt_s / limits.surge_time_constant_s);
  const double yaw_blend = 1.0 - std::exp(-dt_s / limits.yaw_time_constant_s);
  VesselState responded = state;
  responded.surge_mps = state.surge_mps + (surge_target - state.surge_mps) * surge_blend;
  responded.yaw_rate_radps = state.yaw_rate_radps + (yaw_target - state.yaw_rate_radps) * yaw_blend;
  responded.sway_mps = 0.0;

  // Midpoint velocities over the step keep the pose integration second-order accurate.
  VesselState mid = responded;
  mid.surge_mps = 0.5 * (state.surge_mps + responded.surge_mps);
  mid.yaw_rate_radps = 0.5 * (state.yaw_rate_radps + responded.yaw_rate_radps);
  mid.sway_mps = 0.5 * state.sway_mps;
  VesselState next = integratePose(mid, dt_s);
  next.surge_mps = responded.surge_mps;
  next.yaw_rate_radps = responded.yaw_rate_radps;
  next.sway_mps = 0.0;
  return next;
}

}  // namespace usv::dynamics
