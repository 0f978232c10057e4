#pragma once
// The paper's hunt (Sec. 4.2) as a state machine:
//   PRE_FORM  the U-shaped ambush array on the target's predicted path (Eq. 13-17), its
//             vertex where the USVs can be before the target (at least b ahead of it),
//             laid still on the water and re-laid every re-assignment period;
//   ENCIRCLE  once every USV holds its slot: the circle of radius Rv (Eq. 18-21), the
//             first point straight ahead of the target (the intercepting vessel);
//   CAPTURE   once the circle is formed: the circle narrows to Rc (Eq. 22-24);
//   BLOCK     while the target heads for a gap in the ring: the fan of Eq. 26 about its
//             escape heading; back to the ring once it has turned away.
// Slots go to vessels by optimal assignment (Hungarian); in PRE_FORM the cost is the
// time to reach the slot along the planner's path (supplied by the caller).
//
// Interception when behind (docs/paper-mapping.md): when the U cannot be laid in time,
// PRE_FORM holds an interception plan instead, chosen by its predicted capture time among
// the chase (every USV on the capture circle about the target) and the blocks (the USVs
// that can get there first laid still on the front of the capture circle about a point of
// the target's predicted path, the rest chasing). The chase means ENCIRCLE at once, as before.
// The way out (docs/paper-mapping.md, "Closing the way out"): once the target can reach
// the map's edge within the prediction, the circles' first point faces the edge's nearest
// point, and the USV given it heads off the target's run there until it is in front.
// Land (docs/paper-mapping.md, "Capture near land"): the circles share the open water
// about the target, and no slot is given inside an expanded obstacle or off the map.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "usv/hunt/capture.hpp"
#include "usv/hunt/coordinator.hpp"
#include "usv/hunt/formation.hpp"
#include "usv/hunt/hunt_settings.hpp"
#include "usv/geometry/polygon.hpp"
#include "usv/hunt/prediction.hpp"

namespace usv::hunt {

/// The hunt's settings (hunt_settings.hpp) and what the coordinator knows of the run.
struct PaperSettings : HuntSettings {
  double v_ship_mps = 15.0;  // the USVs' speed in Eq. 13 and 16
  /// The target escapes at the boundary: its predicted path ends there.
  geom::Aabb bounds{{-1e9, -1e9}, {1e9, 1e9}};
  /// No slot is ever given inside one of these (the planner's expanded obstacles).
  std::vector<geom::Obstacle> expanded_obstacles;
  /// Land as the target meets it: the headings it closes are left out of the circles.
  Shore shore;
  /// The target flees for the map's edge (TargetState.behaviour TARGET_ESCAPE): the rings
  /// then close its way out ("Closing the way out"). A route target is not escaping.
  bool target_flees = true;
};

/// A plan for a hunt that cannot lay the U in time (docs/paper-mapping.md).
struct InterceptPlan {
  int blockers = 0;  // 0: the chase
  /// Predicted time from now to the capture circle closed about the target, s; infinity
  /// when the target reaches the boundary first.
  double capture_s = std::numeric_limits<double>::infinity();
  double block_time_s = 0.0;  // when the target reaches the block's centre, s from now
  geom::Vec2 block_centre_m;  // a point of the predicted path
  /// slots[i] is vessel i's: blockers' slots are still, the chasers' move with the target.
  std::vector<VirtualPoint> slots;
  std::vector<bool> is_blocker;
};

/// The plan of least predicted capture time among the chase and, for every point of the
/// path (every sample_step_s) and every number of blockers 1 .. n - 1, the block there.
/// Chase: the capture circle (radius_m) about the moving target, each vessel's time its
/// intercept time of its slot; capture at the slowest. Block at path point P (time t): the
/// capture circle about P, point 0 along the path's direction; its `blockers` points
/// nearest that direction are laid still, given to vessels that reach them by t - margin_s
/// at v_ship in a straight line; the others are chased as offsets from the moving target;
/// capture at max(t, slowest chaser). A plan whose capture comes after
/// time_to_boundary_s is not taken; with none left, the chase. A block replaces the chase
/// only when it is predicted `block_gain` sooner (a share: the straight-line times flatter a
/// block raced for far ahead); among blocks ties go to the earlier point, then the fewer
/// blockers.
InterceptPlan planInterception(const std::vector<geom::Vec2>& vessels, const TargetSnapshot& target,
                               const std::vector<PredictedPoint>& path, double time_to_boundary_s, double v_ship_mps,
                               double radius_m, double margin_s, double block_gain = 0.15, double sample_step_s = 1.0);

/// Time for a vessel at `from` sailing at speed_mps to meet the (moving) slot, s; a very
/// large number when the slot outruns it.
double interceptTime(geom::Vec2 from, double speed_mps, const VirtualPoint& slot);

/// The point of the map's edge nearest to p (p inside `bounds`): a fleeing target's
/// shortest way out (docs/paper-mapping.md, "Closing the way out").
geom::Vec2 nearestExit(geom::Vec2 p, const geom::Aabb& bounds);

/// The earliest point of the target's straight run from `start` to `exit` at
/// target_speed_mps (sampled every step_s) that a vessel at `from`, sailing a straight line
/// at v_ship_mps, reaches at least margin_s before the target; none when the vessel cannot
/// get ahead of the target anywhere on the run. time_s is the target's time to the point.
std::optional<PredictedPoint> interceptOnRun(geom::Vec2 from, double v_ship_mps, geom::Vec2 start, geom::Vec2 exit,
                                             double target_speed_mps, double margin_s, double step_s = 0.5);

/// Seconds for `vessel_id`, now at `from`, to reach `to` (e.g. along the planner's path).
using TravelTime = std::function<double(std::uint16_t vessel_id, geom::Vec2 from, geom::Vec2 to)>;

class PaperCoordinator final : public HuntStrategy {
 public:
  PaperCoordinator(PaperSettings settings, TravelTime travel_time);

  CoordinatorOutput update(double sim_time_s, const TargetSnapshot& target,
                           const std::vector<VesselSnapshot>& vessels) override;

  Phase phase() const { return phase_; }
  /// The interception points and their mean from the last PRE_FORM update (for viewers).
  const std::vector<geom::Vec2>& interceptionPoints() const { return interception_points_; }
  geom::Vec2 pMid() const { return p_mid_; }
  /// The interception plan PRE_FORM holds while the U cannot be laid in time.
  const InterceptPlan& interceptPlan() const { return intercept_; }
  bool intercepting() const { return intercepting_; }

 private:
  void enter(Phase phase, double now_s);
  /// Lays the U on the predicted path where every USV can be in its slot in time.
  void layAmbush(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                 const std::vector<PredictedPoint>& path);
  std::vector<VirtualPoint> slotsFor(double now_s, const TargetSnapshot& target,
                                     const std::vector<VesselSnapshot>& vessels);
  void assign(double now_s, const std::vector<VesselSnapshot>& vessels, const std::vector<VirtualPoint>& slots,
              bool use_travel_time, bool force);
  /// The target with the heading the circles are laid by (their first point's direction).
  TargetSnapshot steadied(const TargetSnapshot& target) const;
  /// The nearest point of the map's edge when the target can run there within the
  /// prediction horizon at its speed and its course does not run away from it (more than
  /// 120 degrees off its bearing).
  std::optional<geom::Vec2> exitInReach(geom::Vec2 target_m) const;
  /// The ring's slot on the way out, for a vessel not yet between the target and the exit:
  /// the point of the target's run to the exit that it can reach first, laid still.
  void headOffEscape(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                     std::vector<VirtualPoint>& slots) const;
  /// The vessels given the slots beside slots[way_out] (nearest by bearing from centre, one
  /// on either side) are within ring_tolerance_m of them, and one given another slot (not
  /// the way out) is not: with three slots, never.
  bool onlyTheRestMissing(geom::Vec2 centre, const std::vector<VesselSnapshot>& vessels,
                          const std::vector<VirtualPoint>& slots, std::size_t way_out) const;
  /// The way-out slot of a USV already between the target and the exit while the ring
  /// cannot close before the target is out: it gives no ground towards the exit.
  VirtualPoint holdTheWayOut(const TargetSnapshot& target, geom::Vec2 out, geom::Vec2 usv_m,
                             const VirtualPoint& ring_point) const;
  bool everyoneOnCircle(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                        double radius_m) const;
  static std::vector<geom::Vec2> positionsOf(const std::vector<VesselSnapshot>& vessels);
  bool everyoneWithin(const std::vector<VesselSnapshot>& vessels, const std::vector<VirtualPoint>& slots,
                      double tolerance_m) const;
  /// The longest of the vessels' times to their slots (interceptTime), s.
  double slowestToRing(const std::vector<VesselSnapshot>& vessels, const std::vector<VirtualPoint>& slots) const;
  /// A fleeing target: the capture circle (same slot angles) closes sooner than the wide
  /// ring forms, so the ring only delays the capture (it holds nothing the target sees).
  bool captureCircleSooner(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                           const std::vector<VirtualPoint>& ring) const;
  /// Every vessel can be on its slot of the wide circle ring_margin_s before the target
  /// reaches the boundary.
  bool timeToFormRing(const std::vector<VesselSnapshot>& vessels, const std::vector<VirtualPoint>& slots,
                      double target_at_boundary_s) const;
  /// When the target's predicted path leaves the map, s from now; infinity within the horizon.
  double predictedTimeToBoundary() const;
  /// Width of the gap between USVs (seen from the target) that the target's heading points into.
  double gapAhead(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels) const;

  PaperSettings settings_;
  TravelTime travel_time_;
  TargetPredictor predictor_;
  Phase phase_ = Phase::kIdle;
  double phase_since_s_ = 0.0;
  double settled_since_s_ = -1.0;
  double block_heading_rad_ = 0.0;
  std::map<std::uint16_t, int> slot_of_vessel_;
  std::uint32_t epoch_ = 0;
  double last_solve_s_ = -1e300;
  std::vector<geom::Vec2> interception_points_;
  geom::Vec2 p_mid_;
  // The ambush is laid on the water, not dragged along with the target: the U computed at
  // the last re-plan stays where it is until the next.
  std::vector<VirtualPoint> u_slots_;
  double u_planned_s_ = -1e300;
  geom::Vec2 u_vertex_;
  double u_vertex_time_s_ = 0.0;  // when the target reaches the vertex, s from the laying
  TargetFrame u_frame_;           // the frame the U was laid in
  double u_entry_y_ = 0.0;        // local y of the U's outermost slots
  bool ambush_feasible_ = true;   // every USV can be on the predicted path before the target
  bool intercepting_ = false;     // PRE_FORM holds an interception plan, not the U
  InterceptPlan intercept_;
  geom::Vec2 intercept_target_m_;  // where the target was when the plan was made
  /// The plan's slots now: the chasers' offsets carried along with the target.
  std::vector<VirtualPoint> interceptSlots(const TargetSnapshot& target) const;
  /// The capture/encircling circle on the water about the target (shore-aware).
  std::vector<VirtualPoint> circleOnWater(const TargetSnapshot& target, int n, double radius_m, double horizon_m) const;
  std::vector<VirtualPoint> offLand(std::vector<VirtualPoint> slots, geom::Vec2 centre) const;
};

}  // namespace usv::hunt
