#include "usv/hunt/hunt_settings.hpp"

namespace usv::hunt {

const char* toString(Strategy strategy) {
  switch (strategy) {
    case Strategy::kPaper: return "paper";
    case Strategy::kApproaching: return "approaching";
    case Strategy::kApf: return "apf";
  }
  return "paper";
}

namespace {

using settings::Conversion;
using settings::Range;
using Field = settings::Field<HuntSettings>;

// Upper ends: far beyond any real hunt, low enough that a typo such as 1e300 is refused.
constexpr double kMaxLength_m = 1.0e5;  // radii, ranges, trigger distances: 100 km
constexpr double kMaxTolerance_m = 1.0e4;
constexpr double kMaxDuration_s = 3600.0;

Field number(const char* key, const char* unit, Range range, double& (*at)(HuntSettings&), const char* doc,
             Conversion conversion = Conversion::kNone) {
  return settings::numberField(key, unit, range, at, doc, conversion);
}

using settings::withNote;

Field derived(Field f, const char* derived_default) {
  f.derived_default = derived_default;
  return f;
}

Field strategyField() {
  // In the order of Strategy's values.
  return settings::choiceField<HuntSettings>(
      "strategy", {"paper", "approaching", "apf"},
      [](const HuntSettings& h) { return static_cast<std::size_t>(h.strategy); },
      [](HuntSettings& h, std::size_t i) { h.strategy = static_cast<Strategy>(i); },
      "coordination strategy (docs/paper-mapping.md, Hunting)");
}

settings::FieldTable<HuntSettings> makeTable() {
  const Conversion deg = Conversion::kDegreesToRadians;
  using H = HuntSettings;
  // One setting per entry, laid out as a table.
  // clang-format off
  return {
      strategyField(),
      number("u_array.a_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m), [](H& h) -> double& { return h.u_array.a_m; },
             "width factor a of the U, y = x^2 / a - b (Table 1)"),
      withNote(number("u_array.b_m", "m", Range::aboveUpTo(0.0, kMaxLength_m),
                      [](H& h) -> double& { return h.u_array.b_m; }, "distance factor b of the U (Table 1)"),
               "and >= lambda^2 / a + a / 4 (Eq. 15's condition; lambda when that is below a / 2)"),
      number("u_array.eta", "", Range::aboveUpTo(0.0, 1000.0), [](H& h) -> double& { return h.u_array.eta; },
             "compaction factor of Eq. 16"),
      number("u_array.lambda_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m),
             [](H& h) -> double& { return h.u_array.lambda_m; }, "least distance between the U and the target"),
      derived(number("radius_scale_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m),
                     [](H& h) -> double& { return h.radius_scale_m; }, "length that scales Eq. 18's number into Rv"),
              "planner.turning_radius_m"),
      derived(withNote(number("encircle_radius_m", "m", Range::aboveUpTo(0.0, kMaxLength_m),
                              [](H& h) -> double& { return h.encircle_radius_m; }, "Rv, the encircling circle"),
                       "and > capture_radius_m"),
              "Eq. 18 x radius_scale_m (61.5 for 3 USVs), at least 2.5x the safe distance"),
      derived(withNote(number("capture_radius_m", "m", Range::aboveUpTo(0.0, kMaxLength_m),
                              [](H& h) -> double& { return h.capture_radius_m; }, "Rc, the capture circle"),
                       "and in (safe distance, encircle_radius_m)"),
              "0.6 Rv, at least 1.5x the safe distance"),
      number("capture_tolerance_m", "m", Range::closed(0.0, kMaxTolerance_m),
             [](H& h) -> double& { return h.capture_tolerance_m; }, "a USV within Rc + this counts as on the circle"),
      number("capture_hold_s", "s", Range::closed(0.0, kMaxDuration_s), [](H& h) -> double& { return h.capture_hold_s; },
             "the capture condition must hold this long"),
      number("max_angular_gap_deg", "deg", Range::closed(1.0, 359.0),
             [](H& h) -> double& { return h.max_angular_gap_rad; }, "largest gap between USVs seen from the target",
             deg),
      number("min_vessel_separation_m", "m", Range::closed(0.0, 1000.0),
             [](H& h) -> double& { return h.min_vessel_separation_m; }, "agents keep this from other hulls"),
      number("reassign_period_s", "s", Range::aboveUpTo(0.0, kMaxDuration_s),
             [](H& h) -> double& { return h.reassign_period_s; }, "the coordinator re-solves the slot assignment this often"),
      number("slot_tolerance_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m),
             [](H& h) -> double& { return h.slot_tolerance_m; }, "paper: a USV holds its U slot within this"),
      number("ring_tolerance_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m),
             [](H& h) -> double& { return h.ring_tolerance_m; }, "paper: a USV is on the Rv circle within this"),
      number("settle_s", "s", Range::closed(0.0, kMaxDuration_s), [](H& h) -> double& { return h.settle_s; },
             "paper: a formation must hold this long before the next phase"),
      number("encircle_trigger_m", "m", Range::closed(0.0, kMaxLength_m),
             [](H& h) -> double& { return h.encircle_trigger_m; }, "paper: ENCIRCLE once the target comes this near a USV"),
      number("relay_tolerance_m", "m", Range::closed(0.0, kMaxTolerance_m),
             [](H& h) -> double& { return h.relay_tolerance_m; },
             "paper: the U is laid anew when the target's predicted path misses its vertex by more"),
      number("ambush_margin_s", "s", Range::closed(0.0, 600.0), [](H& h) -> double& { return h.ambush_margin_s; },
             "paper: a U slot is reachable if the USV can be there this long before the target"),
      number("ring_margin_s", "s", Range::closed(0.0, 600.0), [](H& h) -> double& { return h.ring_margin_s; },
             "paper: the Rv circle is formed only with this much time to spare before the boundary"),
      number("boundary_alert_m", "m", Range::closed(0.0, kMaxLength_m),
             [](H& h) -> double& { return h.boundary_alert_m; },
             "paper: with two USVs at hand, narrow to Rc when the target heads for the boundary this near"),
      number("pre_form_limit_s", "s", Range::aboveUpTo(0.0, 86400.0),
             [](H& h) -> double& { return h.pre_form_limit_s; }, "paper: PRE_FORM gives up after this"),
      number("prediction_horizon_s", "s", Range::closed(1.0, kMaxDuration_s),
             [](H& h) -> double& { return h.prediction_horizon_s; }, "paper: how far ahead the target's path is predicted"),
      number("block_gap_deg", "deg", Range::closed(1.0, 359.0), [](H& h) -> double& { return h.block_gap_rad; },
             "paper: a gap this wide on the target's heading triggers BLOCK", deg),
      number("block_step_deg", "deg", Range::closed(0.1, 90.0), [](H& h) -> double& { return h.block_step_rad; },
             "paper: spacing of the Eq. 26 fan", deg),
      number("block_min_s", "s", Range::closed(0.0, kMaxDuration_s), [](H& h) -> double& { return h.block_min_s; },
             "paper: shortest BLOCK"),
      withNote(number("block_max_s", "s", Range::closed(0.0, kMaxDuration_s),
                      [](H& h) -> double& { return h.block_max_s; }, "paper: longest BLOCK"),
               "and >= block_min_s"),
  };
  // clang-format on
}

}  // namespace

const settings::FieldTable<HuntSettings>& huntSettingsFields() {
  static const settings::FieldTable<HuntSettings> table = makeTable();
  return table;
}

}  // namespace usv::hunt
