#include "scenario_hunt.hpp"

#include "usv/hunt/paper_coordinator.hpp"
#include "usv/node/convert.hpp"

namespace usv {
namespace {

constexpr double kMinCourseSpeed_mps = 0.1;  // slower over ground, a course is not being held
constexpr double kUnsailableLeg_s = 60.0;    // cost of a path leg the current does not let a hull sail

}  // namespace

ScenarioHunt::ScenarioHunt(const scenario::Scenario& scenario) : scenario_(scenario), strategy_(makeStrategy()) {
  active_.reserve(scenario.vessels.size());
}

hunt::CoordinatorOutput ScenarioHunt::update(const msg::FleetState& fleet) {
  active_.clear();
  // In the scenario's order, whatever the order of the sample.
  for (const auto& v : scenario_.vessels) {
    for (const msg::VesselState& s : fleet.vessels()) {
      if (s.vessel_id() != v.id) continue;
      if (s.status() == msg::VESSEL_ACTIVE || s.status() == msg::VESSEL_WAITING) {
        active_.push_back({v.id, {s.x_m(), s.y_m()}});
      }
      break;
    }
  }
  const double sim_time_s = static_cast<double>(fleet.target().sim_time_ns()) * 1e-9;
  return strategy_->update(sim_time_s, targetOverGround(fleet.target()), active_);
}

hunt::TargetSnapshot ScenarioHunt::targetOverGround(const msg::TargetState& t) const {
  hunt::TargetSnapshot target;
  target.position_m = {t.x_m(), t.y_m()};
  target.heading_rad = t.heading_rad();
  target.velocity_mps = node::targetStateFromMessage(t).velocity_mps();
  if (const dynamics::CurrentField& current = scenario_.environment.current; !current.none()) {
    // The bus carries the velocity through the water; the hunt predicts the target's track
    // over ground, so its snapshot takes the velocity and the course over ground.
    target.velocity_mps += current.at(target.position_m);
    if (geom::norm(target.velocity_mps) > kMinCourseSpeed_mps)
      target.heading_rad = geom::headingOf(target.velocity_mps);
  }
  return target;
}

std::unique_ptr<hunt::HuntStrategy> ScenarioHunt::makeStrategy() {
  const hunt::HuntSettings& h = scenario_.hunt;
  if (h.strategy != hunt::Strategy::kPaper) {
    // The baselines share the approaching method's points; apf differs in how agents steer.
    return std::make_unique<hunt::ApproachCoordinator>(
        hunt::ApproachSettings{h.capture_radius_m, h.reassign_period_s, h.reassign_gain});
  }
  hunt::PaperSettings p;
  static_cast<hunt::HuntSettings&>(p) = h;
  p.v_ship_mps = scenario_.cruise_speed_mps;
  p.bounds = scenario_.map.bounds;
  p.expanded_obstacles = scenario_.map.planning_obstacles;
  // Land as the world's capture test sees it (the target's half-beam plus the safety margin).
  p.shore = {scenario_.map.true_obstacles, 0.5 * scenario_.target.limits.beam_m + scenario_.map.safety_margin_m};
  p.target_flees = scenario_.target.behaviour != scenario::TargetBehaviour::kRoute;
  // Time to a slot along the planner's path; the same planner as the agents', planning
  // to completion so that lock-step runs repeat exactly.
  planner::PlannerOptions options;
  options.now_ms = [] { return 0.0; };
  options.validate_with_fcl = false;
  planner_ = std::make_unique<planner::Planner>(scenario_.map.bounds, scenario_.map.true_obstacles,
                                                scenario_.map.planning_obstacles, scenario_.planner, options);
  return std::make_unique<hunt::PaperCoordinator>(
      p, [this](std::uint16_t, geom::Vec2 from, geom::Vec2 to) { return travelTime(from, to); });
}

double ScenarioHunt::travelTime(geom::Vec2 from, geom::Vec2 to) {
  const double v = scenario_.cruise_speed_mps;
  const double straight = geom::distance(from, to);
  planner::PlanRequest request;
  request.start = from;
  request.goal = to;
  request.method = planner::Method::kAStar;  // the length is what counts here
  planner_->plan(request, plan_);
  // In a current the hull holds each leg's course with a crab angle, at that leg's ground speed.
  if (plan_.ok() && !scenario_.environment.current.none()) return timeOverGround(plan_.path, v);
  // Unplannable slots (inside an island, out of the map) cost as a long detour.
  return plan_.ok() ? plan_.path.length() / v : 3.0 * straight / v + 60.0;
}

double ScenarioHunt::timeOverGround(const planner::SampledPath& path, double speed_mps) const {
  const std::vector<geom::Vec2>& p = path.points();
  double time_s = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double g = dynamics::groundSpeedAlong(scenario_.environment.current, p[i], p[i + 1], speed_mps);
    // A leg the current does not let the hull sail costs as a long detour.
    time_s += g > kMinCourseSpeed_mps ? geom::distance(p[i], p[i + 1]) / g : kUnsailableLeg_s;
  }
  return time_s;
}

}  // namespace usv
