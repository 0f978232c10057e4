#include "usv/dynamics/current_field.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace usv::dynamics {
namespace {
// max over x of (1 - exp(-x^2)) / x, at x = 1.12091 (the Lamb-Oseen peak).
constexpr double kLambOseenPeakFactor = 0.638173;
}  // namespace

double Vortex::peakSpeed_mps() const {
  return kLambOseenPeakFactor * std::abs(circulation_m2ps) / (2.0 * geom::kPi * core_radius_m);
}

CurrentField::CurrentField(geom::Vec2 uniform_mps, std::vector<Vortex> vortices)
    : uniform_(uniform_mps), vortices_(std::move(vortices)) {}

geom::Vec2 CurrentField::at(geom::Vec2 p) const {
  geom::Vec2 v = uniform_;
  for (const Vortex& w : vortices_) {
    const geom::Vec2 r = p - w.centre_m;
    const double r2 = geom::dot(r, r);
    const double rc2 = w.core_radius_m * w.core_radius_m;
    // v_theta / r = Gamma / (2 pi r^2) (1 - exp(-r^2/rc^2)); its limit at r -> 0 is Gamma / (2 pi rc^2).
    const double over_r = r2 < 1e-12 * rc2 ? w.circulation_m2ps / (2.0 * geom::kPi * rc2)
                                           : w.circulation_m2ps / (2.0 * geom::kPi * r2) * (1.0 - std::exp(-r2 / rc2));
    v += geom::perpendicularLeft(r) * over_r;
  }
  return v;
}

geom::Vec2 currentFromSet(double speed_mps, double direction_to_deg) {
  return CurrentSet{speed_mps, direction_to_deg * geom::kPi / 180.0}.velocity_mps();
}

geom::Vec2 CurrentSet::velocity_mps() const {
  return {speed_mps * std::sin(direction_to_rad), speed_mps * std::cos(direction_to_rad)};
}

const settings::FieldTable<CurrentSet>& currentSetFields() {
  using settings::Range;
  using C = CurrentSet;
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<CurrentSet> table = {
      settings::numberField<C>("speed_mps", "m/s", Range::closed(0.0, kMaxCurrentSpeed_mps),
                               [](C& c) -> double& { return c.speed_mps; },
                               "uniform ocean current, the same everywhere"),
      settings::numberField<C>("direction_deg", "deg", Range::closed(-360.0, 360.0),
                               [](C& c) -> double& { return c.direction_to_rad; },
                               "where the water flows TO, clockwise from north: 0 flows north, 90 east",
                               settings::Conversion::kDegreesToRadians),
  };
  // clang-format on
  return table;
}

const settings::FieldTable<Vortex>& vortexFields() {
  using settings::Range;
  using V = Vortex;
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<Vortex> table = {
      settings::requiredField(settings::numberField<V>(
          "core_radius_m", "m", Range::aboveUpTo(0.0, 1.0e5), [](V& v) -> double& { return v.core_radius_m; },
          "rc: the tangential speed is Gamma / (2 pi r) (1 - exp(-r^2 / rc^2))")),
      settings::requiredField(settings::withNote(
          settings::numberField<V>("circulation_m2ps", "m^2/s", Range::closed(-1.0e7, 1.0e7),
                                   [](V& v) -> double& { return v.circulation_m2ps; },
                                   "Gamma; positive turns counter-clockwise seen from above"),
          "peak speed at most 10 m/s")),
  };
  // clang-format on
  return table;
}

double groundSpeedAlong(const CurrentField& current, geom::Vec2 from, geom::Vec2 to, double speed_mps) {
  if (current.none() || geom::distance(from, to) < 1e-9) return speed_mps;
  const geom::Vec2 c = current.at((from + to) * 0.5);
  const geom::Vec2 d = geom::normalized(to - from);
  // |g d - c| = speed: g = d.c + sqrt((d.c)^2 - |c|^2 + speed^2).
  const double along = geom::dot(d, c);
  const double discriminant = along * along - geom::dot(c, c) + speed_mps * speed_mps;
  if (discriminant < 0.0) return 0.0;
  return std::max(0.0, along + std::sqrt(discriminant));
}

VesselState stepInCurrent(const VesselState& state, const VesselCommand& command, const VesselLimits& limits,
                          double dt_s, const CurrentField& current) {
  VesselState next = step(state, command, limits, dt_s);
  if (current.none()) return next;
  const geom::Vec2 midpoint = (state.position_m + next.position_m) * 0.5;
  next.position_m += current.at(midpoint) * dt_s;
  return next;
}

}  // namespace usv::dynamics
