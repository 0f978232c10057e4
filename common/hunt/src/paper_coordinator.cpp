#include "usv/hunt/paper_coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "usv/hunt/assignment.hpp"
#include "usv/hunt/capture.hpp"

namespace usv::hunt {
namespace {
constexpr double kUnreachable_s = 1e6;  // a slot that outruns the vessel
/// A course more than 120 degrees off the nearest exit's bearing runs away from it.
constexpr double kAwayFromExitCos = -0.5;

/// max over rows of the row's least cost and over columns of the column's least cost: a
/// lower bound of the largest cost of any perfect assignment of a square matrix.
double cheapestCoverBound(const std::vector<std::vector<double>>& cost) {
  const std::size_t n = cost.size();
  double bound = 0.0;
  std::vector<double> column_least(n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    double row_least = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      row_least = std::min(row_least, cost[i][j]);
      column_least[j] = std::min(column_least[j], cost[i][j]);
    }
    bound = std::max(bound, row_least);
  }
  for (double least : column_least) bound = std::max(bound, least);
  return bound;
}
}  // namespace

double interceptTime(geom::Vec2 from, double speed_mps, const VirtualPoint& slot) {
  // Earliest t with |slot + v t - from| = speed t: a slot running away from a vessel
  // behind it costs far more than its distance says.
  const geom::Vec2 d = slot.position_m - from;
  const geom::Vec2 v = slot.velocity_mps;
  const double a = geom::dot(v, v) - speed_mps * speed_mps;
  const double b = 2.0 * geom::dot(d, v);
  const double c = geom::dot(d, d);
  if (c < 1e-12) return 0.0;
  if (std::abs(a) < 1e-9) return b < 0.0 ? c / -b : kUnreachable_s;
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return kUnreachable_s;
  const double root = std::sqrt(discriminant);
  double best = kUnreachable_s;
  for (const double t : {(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)}) {
    if (t > 0.0) best = std::min(best, t);
  }
  return best;
}

geom::Vec2 nearestExit(geom::Vec2 p, const geom::Aabb& bounds) {
  const double to_west = p.x - bounds.min.x, to_east = bounds.max.x - p.x;
  const double to_south = p.y - bounds.min.y, to_north = bounds.max.y - p.y;
  const double nearest = std::min({to_west, to_east, to_south, to_north});
  if (nearest == to_east) return {bounds.max.x, p.y};
  if (nearest == to_west) return {bounds.min.x, p.y};
  if (nearest == to_north) return {p.x, bounds.max.y};
  return {p.x, bounds.min.y};
}

std::optional<PredictedPoint> interceptOnRun(geom::Vec2 from, double v_ship_mps, geom::Vec2 start, geom::Vec2 exit,
                                             double target_speed_mps, double margin_s, double step_s) {
  if (!(v_ship_mps > 0.0) || !(target_speed_mps > 0.0) || !(step_s > 0.0)) return std::nullopt;
  const double length_m = geom::distance(start, exit);
  const double run_s = length_m / target_speed_mps;
  const geom::Vec2 along = length_m > 1e-9 ? (exit - start) / length_m : geom::Vec2{};
  for (double t = 0.0;; t = std::min(t + step_s, run_s)) {
    const geom::Vec2 p = start + along * (target_speed_mps * t);
    if (geom::distance(from, p) / v_ship_mps + margin_s <= t) return PredictedPoint{t, p};
    if (t >= run_s) break;
  }
  return std::nullopt;
}

InterceptPlan planInterception(const std::vector<geom::Vec2>& vessels, const TargetSnapshot& target,
                               const std::vector<PredictedPoint>& path, double time_to_boundary_s, double v_ship_mps,
                               double radius_m, double margin_s, double block_gain, double sample_step_s) {
  const int n = static_cast<int>(vessels.size());
  InterceptPlan best;
  if (n == 0) return best;
  const auto n_size = static_cast<std::size_t>(n);
  // The chase: the capture circle about the moving target.
  {
    const std::vector<VirtualPoint> circle = circlePoints(target, n, radius_m);
    std::vector<std::vector<double>> cost(n_size, std::vector<double>(n_size));
    for (std::size_t i = 0; i < n_size; ++i) {
      for (std::size_t j = 0; j < n_size; ++j) cost[i][j] = interceptTime(vessels[i], v_ship_mps, circle[j]);
    }
    const std::vector<int> slot = solveAssignment(cost);
    best.block_centre_m = target.position_m;
    best.is_blocker.assign(n_size, false);
    double slowest = 0.0;
    for (std::size_t i = 0; i < n_size; ++i) {
      best.slots.push_back(circle[static_cast<std::size_t>(slot[i])]);
      slowest = std::max(slowest, cost[i][static_cast<std::size_t>(slot[i])]);
    }
    if (slowest < time_to_boundary_s && slowest < kUnreachable_s) best.capture_s = slowest;
  }
  if (n < 2 || path.size() < 2 || !(sample_step_s > 0.0)) return best;
  const double chase_s = best.capture_s;
  // A block must be sooner than this (and than the best block so far).
  double bar_s = std::isinf(chase_s) ? chase_s : (1.0 - block_gain) * chase_s;
  double next_sample_s = sample_step_s;
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (path[k].time_s < next_sample_s - 1e-9) continue;
    next_sample_s = path[k].time_s + sample_step_s;
    const double t = path[k].time_s;
    if (t >= time_to_boundary_s || t >= bar_s) break;  // later blocks cannot be sooner
    const geom::Vec2 centre = path[k].position_m;
    const geom::Vec2 along = centre - path[k - 1].position_m;
    const double direction = geom::norm(along) > 1e-6 ? geom::headingOf(along) : target.heading_rad;
    const std::vector<VirtualPoint> circle = circlePoints({centre, direction, {}}, n, radius_m);
    // The circle's points from the front (along the path) backwards.
    std::vector<std::size_t> front_first(n_size);
    for (std::size_t j = 0; j < n_size; ++j) front_first[j] = j;
    std::stable_sort(front_first.begin(), front_first.end(), [&](std::size_t a, std::size_t b) {
      return std::cos(2.0 * geom::kPi * static_cast<double>(a) / n) >
             std::cos(2.0 * geom::kPi * static_cast<double>(b) / n) + 1e-9;
    });
    std::vector<std::vector<double>> travel_s(n_size, std::vector<double>(n_size));
    for (std::size_t i = 0; i < n_size; ++i) {
      for (std::size_t j = 0; j < n_size; ++j)
        travel_s[i][j] = geom::distance(vessels[i], circle[j].position_m) / v_ship_mps;
    }
    std::vector<std::vector<double>> cost(n_size, std::vector<double>(n_size));
    std::vector<bool> still(n_size, false);
    for (int blockers = 1; blockers < n; ++blockers) {
      still[front_first[static_cast<std::size_t>(blockers - 1)]] = true;
      // A blocker's cost is its time to its still point, out of reach if not there by
      // t - margin; a chaser's, its time to its point behind the blocked target.
      for (std::size_t i = 0; i < n_size; ++i) {
        for (std::size_t j = 0; j < n_size; ++j)
          cost[i][j] = still[j] && travel_s[i][j] + margin_s > t ? kUnreachable_s : travel_s[i][j];
      }
      // Every vessel gets a point and every point a vessel, so no assignment can capture
      // sooner than the worst of the rows' and the columns' cheapest entries: when that
      // already misses the bar, the solve is skipped (its plan would be refused below).
      if (const double soonest_s = std::max(t, cheapestCoverBound(cost));
          soonest_s >= kUnreachable_s || soonest_s >= time_to_boundary_s || soonest_s >= bar_s - 1e-9)
        continue;
      const std::vector<int> slot = solveAssignment(cost);
      double capture_s = t;
      for (std::size_t i = 0; i < n_size; ++i)
        capture_s = std::max(capture_s, cost[i][static_cast<std::size_t>(slot[i])]);
      if (capture_s >= kUnreachable_s || capture_s >= time_to_boundary_s || capture_s >= bar_s - 1e-9) continue;
      bar_s = capture_s;
      best.blockers = blockers;
      best.capture_s = capture_s;
      best.block_time_s = t;
      best.block_centre_m = centre;
      best.slots.clear();
      best.is_blocker.assign(n_size, false);
      for (std::size_t i = 0; i < n_size; ++i) {
        const auto j = static_cast<std::size_t>(slot[i]);
        best.is_blocker[i] = still[j];
        // Still on the water for a blocker; for a chaser the same offset about the target now.
        best.slots.push_back(
            still[j] ? VirtualPoint{circle[j].position_m, {}}
                     : VirtualPoint{target.position_m + (circle[j].position_m - centre), target.velocity_mps});
      }
    }
  }
  return best;
}

PaperCoordinator::PaperCoordinator(PaperSettings settings, TravelTime travel_time)
    : settings_(settings), travel_time_(std::move(travel_time)) {}

void PaperCoordinator::enter(Phase phase, double now_s) {
  if (phase == Phase::kPreForm) u_slots_.clear();
  if (phase != Phase::kPreForm) intercepting_ = false;
  phase_ = phase;
  phase_since_s_ = now_s;
  settled_since_s_ = -1.0;
}

std::vector<VirtualPoint> PaperCoordinator::slotsFor(double now_s, const TargetSnapshot& target,
                                                     const std::vector<VesselSnapshot>& vessels) {
  (void)now_s;
  const int n = static_cast<int>(vessels.size());
  switch (phase_) {
    case Phase::kPreForm: {
      auto path = predictor_.predict(settings_.prediction_horizon_s, settings_.prediction_step_s);
      if (intercepting_ && intercept_.slots.size() == vessels.size() &&
          now_s - u_planned_s_ < settings_.reassign_period_s) {
        return interceptSlots(target);
      }
      // The U stays where it was laid while the target's predicted path still runs into
      // its vertex; it is laid anew when the fleet changes or the target changes course.
      if (!intercepting_ && u_slots_.size() == vessels.size()) {
        if (now_s - u_planned_s_ < settings_.reassign_period_s) return u_slots_;
        double miss = 1e300;
        for (const PredictedPoint& p : path) miss = std::min(miss, geom::distance(p.position_m, u_vertex_));
        u_planned_s_ = now_s;
        if (miss <= settings_.relay_tolerance_m) return u_slots_;
      }
      u_planned_s_ = now_s;
      // Past the boundary the target has escaped: no ambush can be laid there.
      const auto outside = std::find_if(path.begin(), path.end(), [this](const PredictedPoint& p) {
        return !settings_.bounds.contains(p.position_m);
      });
      const double to_boundary_s = outside == path.end() ? std::numeric_limits<double>::infinity() : outside->time_s;
      if (outside != path.begin()) path.erase(outside, path.end());
      layAmbush(target, vessels, path);
      intercepting_ = false;
      // Behind, or against a target that flees: the plan of least predicted capture time, the
      // U's being when the target reaches its vertex; the chase is ENCIRCLE. A route target
      // keeps to its route whatever it sees, and the paper lays the U across it whenever it can.
      if (!ambush_feasible_ || settings_.target_flees) {
        intercept_ =
            planInterception(positionsOf(vessels), target, path, to_boundary_s, settings_.v_ship_mps,
                             settings_.capture_radius_m, settings_.intercept_margin_s, settings_.intercept_block_gain);
        if (ambush_feasible_ && intercept_.capture_s < u_vertex_time_s_) ambush_feasible_ = false;
      }
      if (!ambush_feasible_) {
        intercept_target_m_ = target.position_m;
        intercepting_ = intercept_.blockers > 0;
        if (intercepting_) return interceptSlots(target);
      }
      u_slots_ = offLand(u_slots_, target.position_m);
      return u_slots_;
    }
    case Phase::kEncircle:
      return circleOnWater(steadied(target), n, settings_.encircle_radius_m,
                           settings_.encircle_radius_m + settings_.ring_tolerance_m);
    case Phase::kBlock:
      return offLand(blockSlots(target, n, settings_.capture_radius_m, block_heading_rad_, settings_.block_step_rad),
                     target.position_m);
    case Phase::kCapture:
    default:
      return circleOnWater(steadied(target), n, settings_.capture_radius_m,
                           settings_.capture_radius_m + settings_.ring_tolerance_m);
  }
}

void PaperCoordinator::assign(double now_s, const std::vector<VesselSnapshot>& vessels,
                              const std::vector<VirtualPoint>& slots, bool use_travel_time, bool force) {
  std::vector<int> current;
  for (const VesselSnapshot& v : vessels) {
    const auto it = slot_of_vessel_.find(v.id);
    if (it == slot_of_vessel_.end() || it->second >= static_cast<int>(slots.size())) {
      force = true;
      break;
    }
    current.push_back(it->second);
  }
  if (!force && now_s - last_solve_s_ < settings_.reassign_period_s) return;
  last_solve_s_ = now_s;
  // The costs (each a planned path with travel times) only once a solve is due.
  std::vector<std::vector<double>> cost(vessels.size(), std::vector<double>(slots.size()));
  for (std::size_t i = 0; i < vessels.size(); ++i) {
    for (std::size_t j = 0; j < slots.size(); ++j) {
      cost[i][j] = use_travel_time && travel_time_
                       ? travel_time_(vessels[i].id, vessels[i].position_m, slots[j].position_m)
                       : interceptTime(vessels[i].position_m, settings_.v_ship_mps, slots[j]);
    }
  }
  const std::vector<int> best = solveAssignment(cost);
  if (!force && !(assignmentCost(cost, best) < (1.0 - settings_.reassign_gain) * assignmentCost(cost, current))) return;
  if (!force && best == current) return;
  slot_of_vessel_.clear();
  for (std::size_t i = 0; i < vessels.size(); ++i) slot_of_vessel_[vessels[i].id] = best[i];
  ++epoch_;
}

std::vector<VirtualPoint> PaperCoordinator::offLand(std::vector<VirtualPoint> slots, geom::Vec2 centre) const {
  return keepSlotsOffLand(std::move(slots), centre, settings_.expanded_obstacles, settings_.bounds,
                          settings_.min_vessel_separation_m);
}

std::vector<VirtualPoint> PaperCoordinator::circleOnWater(const TargetSnapshot& target, int n, double radius_m,
                                                          double horizon_m) const {
  const std::vector<double> closed = shoreClosedHeadings(target.position_m, settings_.shore, horizon_m);
  return offLand(shoreAwareCirclePoints(target, n, radius_m, closed), target.position_m);
}

std::vector<VirtualPoint> PaperCoordinator::interceptSlots(const TargetSnapshot& target) const {
  std::vector<VirtualPoint> slots;
  for (std::size_t i = 0; i < intercept_.slots.size(); ++i) {
    slots.push_back(intercept_.is_blocker[i]
                        ? intercept_.slots[i]
                        : VirtualPoint{intercept_.slots[i].position_m + (target.position_m - intercept_target_m_),
                                       target.velocity_mps});
  }
  return offLand(std::move(slots), target.position_m);
}

std::optional<geom::Vec2> PaperCoordinator::exitInReach(geom::Vec2 target_m) const {
  if (!settings_.target_flees || !settings_.bounds.contains(target_m)) return std::nullopt;
  const geom::Vec2 exit = nearestExit(target_m, settings_.bounds);
  const double distance_m = geom::distance(exit, target_m);
  if (distance_m < 1e-6 || distance_m > predictor_.speed_mps() * settings_.prediction_horizon_s) return std::nullopt;
  // A target whose course runs away from the exit (a route leaving the edge it started
  // by) is not escaping there; one turned along the edge by a USV still is.
  if (geom::dot(geom::unitVector(predictor_.course_rad()), (exit - target_m) / distance_m) < kAwayFromExitCos)
    return std::nullopt;
  return exit;
}

TargetSnapshot PaperCoordinator::steadied(const TargetSnapshot& target) const {
  // The ring's first point closes the target's shortest way out, the nearest point of the
  // map's edge, once the target can run there within the prediction; before, it lies
  // ahead along the target's course (not its weaving heading).
  TargetSnapshot steady = target;
  const std::optional<geom::Vec2> exit = exitInReach(target.position_m);
  steady.heading_rad = exit ? geom::headingOf(*exit - target.position_m) : predictor_.course_rad();
  return steady;
}

void PaperCoordinator::headOffEscape(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                                     std::vector<VirtualPoint>& slots) const {
  const geom::Vec2 p = target.position_m;
  const std::optional<geom::Vec2> exit = exitInReach(p);
  if (!exit || slots.empty()) return;
  const geom::Vec2 out = geom::normalized(*exit - p);
  // The slot on the way out: the one whose bearing lies nearest the exit's, within half the
  // spacing of a full circle's slots (beside land the slots may all lie elsewhere).
  std::size_t way_out = slots.size();
  double best_cos = std::cos(geom::kPi / static_cast<double>(slots.size()));
  for (std::size_t j = 0; j < slots.size(); ++j) {
    const geom::Vec2 offset = slots[j].position_m - p;
    if (geom::norm(offset) < 1e-6) continue;
    const double c = geom::dot(geom::normalized(offset), out);
    if (c > best_cos) best_cos = c, way_out = j;
  }
  if (way_out == slots.size()) return;
  // The points beside the way out are held and a USV elsewhere on the ring is not on its
  // point: a way-out USV that keeps its moving place on the ring then only escorts the
  // target away from the one still missing, at the target's speed (and to the edge when the
  // ring cannot close in time).
  const bool hold = onlyTheRestMissing(p, vessels, slots, way_out);
  for (const VesselSnapshot& v : vessels) {
    if (slot_of_vessel_.at(v.id) != static_cast<int>(way_out)) continue;
    const geom::Vec2 from_target = v.position_m - p;
    // Already between the target and the exit, and close: it keeps its place on the ring,
    // or, when the ring cannot close in time, holds its ground on the way out.
    if (geom::dot(from_target, out) > 0.0 &&
        geom::norm(from_target) <= settings_.encircle_radius_m + settings_.ring_tolerance_m) {
      if (hold) slots[way_out] = holdTheWayOut(target, out, v.position_m, slots[way_out]);
      return;
    }
    // Else the point of the target's run to the exit it can be at first, laid still: a point
    // moving ahead of a target nearly as fast as the USV is never caught from behind it.
    const std::optional<PredictedPoint> meet =
        interceptOnRun(v.position_m, settings_.v_ship_mps, p, *exit, predictor_.speed_mps(),
                       settings_.intercept_margin_s, settings_.prediction_step_s);
    if (meet && slotOnWater(meet->position_m, settings_.expanded_obstacles, settings_.bounds))
      slots[way_out] = VirtualPoint{meet->position_m, {}};
    return;
  }
}

bool PaperCoordinator::onlyTheRestMissing(geom::Vec2 centre, const std::vector<VesselSnapshot>& vessels,
                                          const std::vector<VirtualPoint>& slots, std::size_t way_out) const {
  // The nearest slot by bearing on either side of the way-out slot (the ring's neighbours).
  const double out_rad = geom::headingOf(slots[way_out].position_m - centre);
  std::size_t left = way_out, right = way_out;
  double left_rad = 2.0 * geom::kPi, right_rad = 2.0 * geom::kPi;
  for (std::size_t j = 0; j < slots.size(); ++j) {
    if (j == way_out || geom::distance(slots[j].position_m, centre) < 1e-6) continue;
    double ccw = std::fmod(geom::headingOf(slots[j].position_m - centre) - out_rad, 2.0 * geom::kPi);
    if (ccw < 0.0) ccw += 2.0 * geom::kPi;
    if (ccw > 0.0 && ccw < left_rad) left_rad = ccw, left = j;
    if (2.0 * geom::kPi - ccw < right_rad) right_rad = 2.0 * geom::kPi - ccw, right = j;
  }
  if (left == way_out || right == way_out || left == right) return false;
  bool rest_missing = false;
  for (const VesselSnapshot& v : vessels) {
    const auto j = static_cast<std::size_t>(slot_of_vessel_.at(v.id));
    const bool off = geom::distance(v.position_m, slots[j].position_m) > settings_.ring_tolerance_m;
    if ((j == left || j == right) && off) return false;
    if (j != left && j != right && j != way_out) rest_missing = rest_missing || off;
  }
  return rest_missing;
}

VirtualPoint PaperCoordinator::holdTheWayOut(const TargetSnapshot& target, geom::Vec2 out, geom::Vec2 usv_m,
                                             const VirtualPoint& ring_point) const {
  // The point of the run to the exit as far out as the USV is now, but no further than its
  // ring point and no nearer than half the capture circle: it follows the target across
  // the run, not along it towards the exit (a blocker that gives way at the target's speed
  // never turns it, and the ring never closes behind it). Nearer than that it gives way.
  const geom::Vec2 p = target.position_m;
  const double ring_m = geom::distance(ring_point.position_m, p);
  const double nearest_m = std::min(0.5 * settings_.capture_radius_m, ring_m);
  const double along_m = geom::dot(usv_m - p, out);
  const geom::Vec2 towards_exit = out * std::max(0.0, geom::dot(target.velocity_mps, out));
  if (along_m <= nearest_m) return {p + out * nearest_m, target.velocity_mps};
  return {p + out * std::min(along_m, ring_m), target.velocity_mps - towards_exit};
}

bool PaperCoordinator::everyoneOnCircle(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                                        double radius_m) const {
  for (const VesselSnapshot& v : vessels) {
    if (std::abs(geom::distance(v.position_m, target.position_m) - radius_m) > settings_.ring_tolerance_m) return false;
  }
  return true;
}

std::vector<geom::Vec2> PaperCoordinator::positionsOf(const std::vector<VesselSnapshot>& vessels) {
  std::vector<geom::Vec2> p;
  for (const VesselSnapshot& v : vessels) p.push_back(v.position_m);
  return p;
}

bool PaperCoordinator::everyoneWithin(const std::vector<VesselSnapshot>& vessels,
                                      const std::vector<VirtualPoint>& slots, double tolerance_m) const {
  for (const VesselSnapshot& v : vessels) {
    const auto& slot = slots[static_cast<std::size_t>(slot_of_vessel_.at(v.id))];
    if (geom::distance(v.position_m, slot.position_m) > tolerance_m) return false;
  }
  return true;
}

double PaperCoordinator::predictedTimeToBoundary() const {
  for (const PredictedPoint& p : predictor_.predict(settings_.prediction_horizon_s, settings_.prediction_step_s)) {
    if (!settings_.bounds.contains(p.position_m)) return p.time_s;
  }
  return std::numeric_limits<double>::infinity();
}

double PaperCoordinator::slowestToRing(const std::vector<VesselSnapshot>& vessels,
                                       const std::vector<VirtualPoint>& slots) const {
  double slowest_s = 0.0;
  for (const VesselSnapshot& v : vessels) {
    const auto& slot = slots[static_cast<std::size_t>(slot_of_vessel_.at(v.id))];
    slowest_s = std::max(slowest_s, interceptTime(v.position_m, settings_.v_ship_mps, slot));
  }
  return slowest_s;
}

bool PaperCoordinator::captureCircleSooner(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                                           const std::vector<VirtualPoint>& ring) const {
  if (!settings_.target_flees) return false;
  const std::vector<VirtualPoint> circle =
      circleOnWater(steadied(target), static_cast<int>(vessels.size()), settings_.capture_radius_m,
                    settings_.capture_radius_m + settings_.ring_tolerance_m);
  // Four USVs or more leave gaps of a quarter turn at most on the capture circle, which hold a
  // target turned by the nearer USVs; the ring then still has to close in to the circle,
  // Rv - Rc at the speed the USVs have over the target.
  const double closing_mps = std::max(settings_.v_ship_mps - geom::norm(target.velocity_mps), 1.0);
  const double then_in_s =
      vessels.size() >= 4 ? (settings_.encircle_radius_m - settings_.capture_radius_m) / closing_mps : 0.0;
  return slowestToRing(vessels, circle) < slowestToRing(vessels, ring) + then_in_s;
}

bool PaperCoordinator::timeToFormRing(const std::vector<VesselSnapshot>& vessels,
                                      const std::vector<VirtualPoint>& slots, double target_at_boundary_s) const {
  return slowestToRing(vessels, slots) + settings_.ring_margin_s < target_at_boundary_s;
}

double PaperCoordinator::gapAhead(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels) const {
  if (vessels.size() < 2) return 2.0 * geom::kPi;
  // Bearings relative to the heading in [0, 2 pi): the gap the heading points into runs
  // from the largest bearing round to the smallest one.
  // Land beside the target closes the headings it covers as a USV does (a target run
  // aground, its bow on the shore, is not breaking out).
  std::vector<double> headings =
      shoreClosedHeadings(target.position_m, settings_.shore, settings_.encircle_radius_m + settings_.ring_tolerance_m);
  for (const VesselSnapshot& v : vessels) headings.push_back(geom::headingOf(v.position_m - target.position_m));
  std::vector<double> bearings;
  for (const double h : headings) {
    double b = std::fmod(h - target.heading_rad, 2.0 * geom::kPi);
    bearings.push_back(b < 0.0 ? b + 2.0 * geom::kPi : b);
  }
  const auto [smallest, largest] = std::minmax_element(bearings.begin(), bearings.end());
  return *smallest + 2.0 * geom::kPi - *largest;
}

void PaperCoordinator::layAmbush(const TargetSnapshot& target, const std::vector<VesselSnapshot>& vessels,
                                 const std::vector<PredictedPoint>& path) {
  const int n = static_cast<int>(vessels.size());
  interception_points_.clear();
  geom::Vec2 sum;
  for (const VesselSnapshot& v : vessels) {
    interception_points_.push_back(interceptionPoint(v.position_m, settings_.v_ship_mps, path).position_m);
    sum += interception_points_.back();
  }
  p_mid_ = sum / static_cast<double>(n);
  const double v_goal = std::max(geom::norm(target.velocity_mps), 0.1);
  const double spacing = eq16Spacing(settings_.v_ship_mps, v_goal, settings_.u_array.eta, p_mid_, target.position_m);

  // The vertex goes on the predicted path, at least b and |P_mid| ahead, and further out
  // until every USV can be in its slot before the target draws level with it.
  ambush_feasible_ = false;
  const double first = std::max(settings_.u_array.b_m, geom::distance(p_mid_, target.position_m));
  for (const PredictedPoint& p : path) {
    const double distance = geom::distance(p.position_m, target.position_m);
    if (distance < first) continue;
    const TargetFrame frame = targetFrame(target.position_m, p.position_m, target.heading_rad);
    UArrayParams u = settings_.u_array;
    u.b_m = distance;
    // Slots beyond the U's half-width at the target's level would be behind it.
    const double half_width = std::sqrt(u.a_m * u.b_m);
    const double max_spacing = n > 1 ? half_width / (n / 2) : half_width;
    const std::vector<VirtualPoint> slots = uArraySlots(frame, n, u, std::min(spacing, max_spacing), geom::Vec2{});
    std::vector<std::vector<double>> lateness(vessels.size(), std::vector<double>(slots.size()));
    for (std::size_t i = 0; i < vessels.size(); ++i) {
      for (std::size_t j = 0; j < slots.size(); ++j) {
        // Time to the slot against the time the target needs to come level with it.
        const double usv_s = geom::distance(vessels[i].position_m, slots[j].position_m) / settings_.v_ship_mps;
        const double target_s = -frame.toLocal(slots[j].position_m).y / v_goal;
        lateness[i][j] = std::max(0.0, usv_s + settings_.ambush_margin_s - target_s);
      }
    }
    if (assignmentCost(lateness, solveAssignment(lateness)) > 0.0) continue;
    ambush_feasible_ = true;
    u_vertex_ = p.position_m;
    u_vertex_time_s_ = p.time_s;
    u_frame_ = frame;
    u_slots_ = slots;
    u_entry_y_ = -1e300;
    for (const VirtualPoint& slot : slots) u_entry_y_ = std::max(u_entry_y_, frame.toLocal(slot.position_m).y);
    return;
  }
  u_slots_ = uArraySlots(targetFrame(target.position_m, path.back().position_m, target.heading_rad), n,
                         settings_.u_array, spacing, geom::Vec2{});
}

CoordinatorOutput PaperCoordinator::update(double now_s, const TargetSnapshot& target,
                                           const std::vector<VesselSnapshot>& vessels) {
  predictor_.observe({now_s, target.position_m, target.heading_rad, geom::norm(target.velocity_mps)});
  CoordinatorOutput out;
  if (vessels.empty()) {
    out.phase = phase_;
    out.epoch = epoch_;
    return out;
  }
  if (phase_ == Phase::kIdle) enter(Phase::kPreForm, now_s);

  std::set<std::uint16_t> ids;
  for (const VesselSnapshot& v : vessels) ids.insert(v.id);
  bool fleet_changed = ids.size() != slot_of_vessel_.size();
  for (const auto& entry : slot_of_vessel_) fleet_changed = fleet_changed || ids.count(entry.first) == 0;

  std::vector<VirtualPoint> slots = slotsFor(now_s, target, vessels);
  if (phase_ == Phase::kPreForm && intercepting_) {
    // The interception plan gives each vessel its own slot (slot i to vessel i).
    bool changed = fleet_changed;
    for (std::size_t i = 0; i < vessels.size(); ++i) {
      const auto it = slot_of_vessel_.find(vessels[i].id);
      changed = changed || it == slot_of_vessel_.end() || it->second != static_cast<int>(i);
    }
    if (changed) {
      slot_of_vessel_.clear();
      for (std::size_t i = 0; i < vessels.size(); ++i) slot_of_vessel_[vessels[i].id] = static_cast<int>(i);
      ++epoch_;
      last_solve_s_ = now_s;
    }
  } else {
    assign(now_s, vessels, slots, phase_ == Phase::kPreForm, fleet_changed);
  }

  auto switchTo = [&](Phase next) {
    enter(next, now_s);
    slots = slotsFor(now_s, target, vessels);
    assign(now_s, vessels, slots, false, true);
  };
  auto settled = [&](bool holds) {
    if (!holds) {
      settled_since_s_ = -1.0;
      return false;
    }
    if (settled_since_s_ < 0.0) settled_since_s_ = now_s;
    return now_s - settled_since_s_ >= settings_.settle_s;
  };

  const double gap = gapAhead(target, vessels);
  // Breaking out: through a wide gap of a closed ring, or, with at least two USVs at hand,
  // for the nearby map boundary (where the target would escape).
  bool ring_closed = vessels.size() > 1;
  std::size_t at_hand = 0;
  for (const VesselSnapshot& v : vessels) {
    const bool near =
        geom::distance(v.position_m, target.position_m) <= settings_.encircle_radius_m + settings_.ring_tolerance_m;
    ring_closed = ring_closed && near;
    at_hand += near ? 1 : 0;
  }
  const geom::Vec2 ahead = geom::unitVector(target.heading_rad);
  const geom::Aabb& b = settings_.bounds;
  const geom::Vec2 p = target.position_m;
  const double to_boundary_ahead =
      std::min({ahead.x > 0.1 ? (b.max.x - p.x) / ahead.x : 1e300, ahead.x < -0.1 ? (b.min.x - p.x) / ahead.x : 1e300,
                ahead.y > 0.1 ? (b.max.y - p.y) / ahead.y : 1e300, ahead.y < -0.1 ? (b.min.y - p.y) / ahead.y : 1e300});
  const bool for_the_boundary = at_hand >= 2 && to_boundary_ahead <= settings_.boundary_alert_m;
  // Heading for the boundary is no breaking out of the ring: its first point already closes
  // the way out, and a fan ahead of a target nearly as fast as the USVs only opens the ring.
  const bool breaking_out =
      ring_closed && gap > settings_.block_gap_rad && now_s - phase_since_s_ >= settings_.block_min_s;
  switch (phase_) {
    case Phase::kPreForm: {
      double nearest = 1e300;
      for (const VesselSnapshot& v : vessels)
        nearest = std::min(nearest, geom::distance(v.position_m, target.position_m));
      // The U is formed, or the target has run into it, or it cannot be formed in time (a
      // USV cannot reach the target's path before the target): close in on the target.
      // The target is in the U once it has come level with its outermost slots.
      const bool target_in_u = ambush_feasible_ && u_frame_.toLocal(target.position_m).y <= u_entry_y_;
      if ((!ambush_feasible_ && !intercepting_) || target_in_u ||
          settled(everyoneWithin(vessels, slots, settings_.slot_tolerance_m)) ||
          nearest <= settings_.encircle_trigger_m || now_s - phase_since_s_ >= settings_.pre_form_limit_s) {
        switchTo(Phase::kEncircle);
      }
      break;
    }
    case Phase::kEncircle:
      // Formed: everyone on the circle (the capture circle then closes the gaps).
      // Or the target is about to reach the boundary, or would reach it before the wide
      // circle could form: narrow at once, a USV close by turns it away better than one
      // on the wide circle.
      // Beside land the slots may lie off the circle: on them counts as on it.
      if (settled(everyoneOnCircle(target, vessels, settings_.encircle_radius_m) ||
                  everyoneWithin(vessels, slots, settings_.ring_tolerance_m)) ||
          for_the_boundary || !timeToFormRing(vessels, slots, predictedTimeToBoundary()) ||
          captureCircleSooner(target, vessels, slots)) {
        // Same slot angles on the smaller circle: the assignment carries over.
        enter(Phase::kCapture, now_s);
        slots = slotsFor(now_s, target, vessels);
      } else if (ring_closed && gap > settings_.block_gap_rad && now_s - phase_since_s_ >= settings_.block_min_s) {
        block_heading_rad_ = target.heading_rad;
        switchTo(Phase::kBlock);
      }
      break;
    case Phase::kCapture:
      if (breaking_out) {
        block_heading_rad_ = target.heading_rad;
        switchTo(Phase::kBlock);
      }
      break;
    case Phase::kBlock: {
      block_heading_rad_ = target.heading_rad;  // the fan turns with the escape attempt
      slots = slotsFor(now_s, target, vessels);
      const double in_block = now_s - phase_since_s_;
      if ((in_block >= settings_.block_min_s && !breaking_out) || in_block >= settings_.block_max_s) {
        switchTo(Phase::kCapture);
      }
      break;
    }
    default: break;
  }

  if (phase_ == Phase::kEncircle || phase_ == Phase::kCapture) headOffEscape(target, vessels, slots);

  out.phase = phase_;
  out.epoch = epoch_;
  out.formation_centre_m = phase_ == Phase::kPreForm ? p_mid_ : target.position_m;
  out.formation_radius_m = phase_ == Phase::kEncircle  ? settings_.encircle_radius_m
                           : phase_ == Phase::kPreForm ? 0.0
                                                       : settings_.capture_radius_m;
  for (const VesselSnapshot& v : vessels) {
    const int slot = slot_of_vessel_.at(v.id);
    out.assignments.push_back({v.id, slot, slots[static_cast<std::size_t>(slot)]});
  }
  return out;
}

}  // namespace usv::hunt
