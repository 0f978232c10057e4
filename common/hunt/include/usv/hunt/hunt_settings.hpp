#pragma once
// The hunt's settings, declared once: every tunable of the strategies and the capture test.
// huntSettingsFields() lists those a scenario's `hunt:` section sets (docs/scenario.md);
// the rest keep the defaults below. Angles are radians here (degrees in the file).

#include "usv/geometry/vec2.hpp"
#include "usv/hunt/formation.hpp"
#include "usv/settings/field_table.hpp"

namespace usv::hunt {

/// The coordination strategy (docs/paper-mapping.md, Hunting): the paper's hunt, or the
/// approaching method's circle points, steered by the planner (approaching) or by APF.
enum class Strategy { kPaper, kApproaching, kApf };
const char* toString(Strategy strategy);

struct HuntSettings {
  Strategy strategy = Strategy::kPaper;
  UArrayParams u_array;
  /// Length that scales Eq. 18's number into Rv (docs/paper-mapping.md), m.
  double radius_scale_m = 15.0;
  double encircle_radius_m = 60.0;                         // Rv, m
  double capture_radius_m = 36.0;                          // Rc, m
  double capture_tolerance_m = 15.0;                       // a USV within Rc + this counts as on the circle, m
  double capture_hold_s = 3.0;                             // the capture condition must hold this long, s
  double max_angular_gap_rad = 150.0 * geom::kPi / 180.0;  // largest gap between USVs seen from the target
  /// Agents keep at least this from other hulls; slots moved off land keep it from each other, m.
  double min_vessel_separation_m = 12.0;
  double reassign_period_s = 2.0;  // the coordinator re-solves the assignment this often, s
  double reassign_gain = 0.1;      // a new assignment must cut the cost by this share

  // The paper's hunt (PaperCoordinator).
  double slot_tolerance_m = 20.0;                    // "holds its slot": within this of the U slot, m
  double ring_tolerance_m = 15.0;                    // "circle formed": within this of the ring slot, m
  double settle_s = 0.5;                             // a formation must hold this long before the next phase, s
  double pre_form_limit_s = 120.0;                   // give up waiting for the U after this, s
  double prediction_horizon_s = 90.0;                // the target's path is predicted this far ahead, s
  double prediction_step_s = 0.5;                    // spacing of the predicted path's points, s
  double block_gap_rad = 150.0 * geom::kPi / 180.0;  // a gap this wide on the target's heading triggers BLOCK
  double block_step_rad = 15.0 * geom::kPi / 180.0;  // between fan points (Eq. 26)
  double block_min_s = 2.0;                          // shortest BLOCK, s
  double block_max_s = 8.0;                          // longest BLOCK, s
  /// ENCIRCLE starts once the target comes this near a USV (it has run into the ambush), m.
  double encircle_trigger_m = 120.0;
  /// The U is laid anew when the target's predicted path misses its vertex by more, m:
  /// smaller follows a weaving target's every turn (the USVs chase a moving ambush),
  /// larger holds the U where it was laid (the target may pass it by).
  double relay_tolerance_m = 30.0;
  /// A slot counts as reachable in time if the USV can be there this much before the target
  /// (straight line at v_ship), s. Measured: 0 s captures as often as 5 s, and sooner.
  double ambush_margin_s = 0.0;
  /// The wide circle is only worth forming if every USV can be on it this long before the
  /// target, on its predicted path, reaches the boundary; otherwise the circle narrows to Rc
  /// at once (a fleeing target is only turned by a USV close ahead of it). Large, because
  /// the straight-line intercept time is optimistic for a slot on the far side of the target, s.
  double ring_margin_s = 30.0;
  /// ENCIRCLE narrows to the capture circle at once when the target, with two USVs or more
  /// at hand, heads for the boundary this near (along its heading), m. (It no longer starts
  /// BLOCK: the circles' first point already closes the nearest way out.)
  double boundary_alert_m = 150.0;
  /// Interception: a blocker must be on its still slot this long before the target
  /// reaches the block's centre, s.
  double intercept_margin_s = 3.0;
  /// A block is taken over the chase only when predicted this share sooner.
  double intercept_block_gain = 0.15;
};

/// The settings of the `hunt:` section, in docs/scenario.md's order.
const settings::FieldTable<HuntSettings>& huntSettingsFields();

}  // namespace usv::hunt
