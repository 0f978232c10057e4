#include "usv/scenario/scenario.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "usv/hunt/formation.hpp"
#include "yaml_reader.hpp"

namespace usv::scenario {
namespace {

using detail::MapReader;
using detail::Range;

constexpr double kDegToRad = geom::kPi / 180.0;
constexpr std::size_t kMaxFleet = 64;  // DDS resource limits and discovery are sized for this

MapConfig parseMap(const MapReader& r) {
  MapConfig map;
  const MapReader bounds = r.map("bounds");
  map.bounds.min = bounds.point("min");
  map.bounds.max = bounds.point("max");
  bounds.rejectUnknownKeys();
  if (!(map.bounds.max.x > map.bounds.min.x) || !(map.bounds.max.y > map.bounds.min.y)) {
    r.fail("bounds", "max must be greater than min on both axes");
  }
  map.expansion_coefficient = r.number("expansion_coefficient", Range::closed(0.0, 10.0), 1.5);
  map.safety_margin_m = r.number("safety_margin_m", Range::closed(0.0, 100.0), 2.0);
  std::set<std::string> names;
  r.forEach("obstacles", false, [&](const MapReader& o, std::size_t index) {
    const std::string name = o.text("name", "obstacle_" + std::to_string(index));
    if (!names.insert(name).second) o.fail("name", "'" + name + "' is used by another obstacle");
    const bool is_polygon = o.has("polygon");
    const bool is_circle = o.has("circle");
    if (is_polygon == is_circle) o.fail("polygon", "give exactly one of 'polygon' or 'circle'");
    try {
      if (is_polygon) {
        map.true_obstacles.emplace_back(name, geom::Polygon(o.points("polygon", 3)));
      } else {
        const MapReader c = o.map("circle");
        const geom::Circle circle{c.point("centre"), c.number("radius_m", Range::above(0.0))};
        c.rejectUnknownKeys();
        map.true_obstacles.emplace_back(name, circle);
      }
    } catch (const std::invalid_argument& e) {
      o.fail(is_polygon ? "polygon" : "circle", e.what());
    }
  });
  map.planning_obstacles =
      geom::expandForPlanning(map.true_obstacles, map.expansion_coefficient, map.safety_margin_m);
  return map;
}

planner::PlannerConfig parsePlanner(const MapReader& r) {
  planner::PlannerConfig p;
  const std::string method = r.choice("method", {"proposed", "bspline", "astar"}, "proposed");
  p.method = method == "proposed" ? planner::Method::kProposed
             : method == "bspline" ? planner::Method::kBSpline
                                   : planner::Method::kAStar;
  p.heuristic = r.choice("heuristic", {"euclidean", "octile"}, "euclidean") == "euclidean"
                    ? planner::Heuristic::kEuclidean
                    : planner::Heuristic::kOctile;
  p.resolution_m = r.number("resolution_m", Range::closed(0.1, 50.0), p.resolution_m);
  p.turning_radius_m = r.number("turning_radius_m", Range::above(0.0), p.turning_radius_m);
  p.smoothing_square_half_side_m =
      r.number("smoothing_square_half_side_m", Range::above(0.0), p.smoothing_square_half_side_m);
  p.budget_ms = r.number("budget_ms", Range::closed(0.0, 60000.0), p.budget_ms);
  p.sample_spacing_m = r.number("sample_spacing_m", Range::closed(0.01, 0.5), p.sample_spacing_m);
  return p;
}

dynamics::VesselLimits parseLimits(const MapReader& r, dynamics::VesselLimits limits) {
  limits.max_surge_mps = r.number("max_surge_mps", Range::above(0.0), limits.max_surge_mps);
  limits.max_yaw_rate_radps = r.number("max_yaw_rate_radps", Range::above(0.0), limits.max_yaw_rate_radps);
  limits.surge_time_constant_s =
      r.number("surge_time_constant_s", Range::above(0.0), limits.surge_time_constant_s);
  limits.yaw_time_constant_s = r.number("yaw_time_constant_s", Range::above(0.0), limits.yaw_time_constant_s);
  limits.heading_gain_per_s = r.number("heading_gain_per_s", Range::above(0.0), limits.heading_gain_per_s);
  limits.length_m = r.number("length_m", Range::above(0.0), limits.length_m);
  limits.beam_m = r.number("beam_m", Range::above(0.0), limits.beam_m);
  return limits;
}

TargetSpec parseTarget(const MapReader& r) {
  TargetSpec t;
  t.start_m = r.point("start");
  t.start_heading_rad = geom::wrapAngle(r.number("heading_deg", Range::closed(-360, 360), 0.0) * kDegToRad);
  t.speed_mps = r.number("speed_mps", Range::above(0.0), t.speed_mps);
  dynamics::VesselLimits defaults;
  defaults.max_surge_mps = t.speed_mps;
  defaults.max_yaw_rate_radps = 0.7;  // omega_goal of Table 1
  t.limits = parseLimits(r.optionalMap("limits"), defaults);
  if (t.speed_mps > t.limits.max_surge_mps) {
    r.fail("speed_mps", "must not exceed target.limits.max_surge_mps");
  }
  const std::string behaviour = r.choice("behaviour", {"route", "escape"}, "route");
  t.behaviour = behaviour == "route" ? TargetBehaviour::kRoute : TargetBehaviour::kEscape;
  if (t.behaviour == TargetBehaviour::kRoute) {
    t.route_m = r.points("route", 1);
  } else if (r.has("route")) {
    r.fail("route", "only a 'route' target follows a route; remove it or set behaviour: route");
  }
  t.loop_route = r.boolean("loop_route", false);
  t.waypoint_radius_m = r.number("waypoint_radius_m", Range::above(0.0), t.waypoint_radius_m);
  t.detection_range_m = r.number("detection_range_m", Range::above(0.0), t.detection_range_m);
  return t;
}

SimulationConfig parseSimulation(const MapReader& r) {
  SimulationConfig s;
  s.mode = r.choice("mode", {"lockstep", "realtime"}, "lockstep") == "lockstep" ? TimeMode::kLockStep
                                                                              : TimeMode::kRealTime;
  s.step_s = r.number("step_s", Range::closed(0.001, 1.0), s.step_s);
  s.time_limit_s = r.number("time_limit_s", Range::closed(1.0, 86400.0), s.time_limit_s);
  s.state_rate_hz = r.number("state_rate_hz", Range::closed(0.1, 1000.0), s.state_rate_hz);
  s.agent_silence_timeout_s = r.number("agent_silence_timeout_s", Range::closed(0.5, 600.0), s.agent_silence_timeout_s);
  s.startup_timeout_s = r.number("startup_timeout_s", Range::closed(1.0, 600.0), s.startup_timeout_s);
  s.boundary_margin_m = r.number("boundary_margin_m", Range::atLeast(0.0), s.boundary_margin_m);
  return s;
}

HuntConfig parseHunt(const MapReader& r, const Scenario& s) {
  HuntConfig h;
  const std::string strategy = r.choice("strategy", {"paper", "approaching", "apf"}, "paper");
  h.strategy = strategy == "paper" ? Strategy::kPaper : strategy == "approaching" ? Strategy::kApproaching : Strategy::kApf;

  const MapReader u = r.optionalMap("u_array");
  h.u_array.a_m = u.number("a_m", Range::above(0.0), h.u_array.a_m);
  h.u_array.b_m = u.number("b_m", Range::above(0.0), h.u_array.b_m);
  h.u_array.eta = u.number("eta", Range::above(0.0), h.u_array.eta);
  h.u_array.lambda_m = u.number("lambda_m", Range::above(0.0), h.u_array.lambda_m);
  u.rejectUnknownKeys();
  // Eq. 15's condition, read for y = x^2 / a - b: the U keeps lambda from the target.
  const double a = h.u_array.a_m, lambda = h.u_array.lambda_m;
  double smallest_b = lambda * lambda / a + a / 4.0;
  if (smallest_b < a / 2.0) smallest_b = lambda;
  if (h.u_array.b_m < smallest_b - 1e-9) {
    std::ostringstream out;
    out << h.u_array.b_m << " violates the lambda condition of Eq. 15 (the U must keep lambda_m = " << lambda
        << " m from the target): allowed [" << smallest_b << ", +inf) for a_m = " << a;
    u.fail("b_m", out.str());
  }

  h.min_vessel_separation_m = r.number("min_vessel_separation_m", Range::atLeast(0.0), h.min_vessel_separation_m);
  // Eq. 18 gives a number without unit; radius_scale_m turns it into Rv.
  h.radius_scale_m = r.number("radius_scale_m", Range::above(0.0), s.planner.turning_radius_m);
  const std::vector<double> ship_speeds(s.vessels.size(), s.cruise_speed_mps);
  const std::vector<double> ship_yaw_rates(s.vessels.size(), s.vessel_limits.max_yaw_rate_radps);
  const double eq18 = hunt::eq18Factor(s.target.speed_mps, s.target.limits.max_yaw_rate_radps, ship_speeds, ship_yaw_rates);
  // The capture circle must leave room between hull and target; the defaults never go
  // below it (Eq. 18 gives small rings for one or two vessels).
  const double safe = h.min_vessel_separation_m + 0.5 * (s.vessel_limits.length_m + s.target.limits.length_m);
  h.encircle_radius_m = r.number("encircle_radius_m", Range::above(0.0), std::max(eq18 * h.radius_scale_m, 2.5 * safe));
  h.capture_radius_m = r.number("capture_radius_m", Range::above(0.0), std::max(0.6 * h.encircle_radius_m, 1.5 * safe));
  h.capture_tolerance_m = r.number("capture_tolerance_m", Range::atLeast(0.0), h.capture_tolerance_m);
  h.capture_hold_s = r.number("capture_hold_s", Range::atLeast(0.0), h.capture_hold_s);
  h.max_angular_gap_deg = r.number("max_angular_gap_deg", Range::closed(1.0, 359.0), h.max_angular_gap_deg);
  h.reassign_period_s = r.number("reassign_period_s", Range::above(0.0), h.reassign_period_s);
  h.slot_tolerance_m = r.number("slot_tolerance_m", Range::above(0.0), h.slot_tolerance_m);
  h.ring_tolerance_m = r.number("ring_tolerance_m", Range::above(0.0), h.ring_tolerance_m);
  h.settle_s = r.number("settle_s", Range::atLeast(0.0), h.settle_s);
  h.encircle_trigger_m = r.number("encircle_trigger_m", Range::atLeast(0.0), h.encircle_trigger_m);
  h.ambush_margin_s = r.number("ambush_margin_s", Range::closed(0.0, 600.0), h.ambush_margin_s);
  h.ring_margin_s = r.number("ring_margin_s", Range::closed(0.0, 600.0), h.ring_margin_s);
  h.boundary_alert_m = r.number("boundary_alert_m", Range::atLeast(0.0), h.boundary_alert_m);
  h.pre_form_limit_s = r.number("pre_form_limit_s", Range::above(0.0), h.pre_form_limit_s);
  h.prediction_horizon_s = r.number("prediction_horizon_s", Range::closed(1.0, 3600.0), h.prediction_horizon_s);
  h.block_gap_deg = r.number("block_gap_deg", Range::closed(1.0, 359.0), h.block_gap_deg);
  h.block_step_deg = r.number("block_step_deg", Range::closed(0.1, 90.0), h.block_step_deg);
  h.block_min_s = r.number("block_min_s", Range::atLeast(0.0), h.block_min_s);
  h.block_max_s = r.number("block_max_s", Range::atLeast(0.0), h.block_max_s);
  const MapReader apf = r.optionalMap("apf");
  h.apf.attraction_gain_per_s = apf.number("attraction_gain_per_s", Range::above(0.0), h.apf.attraction_gain_per_s);
  h.apf.obstacle_influence_m = apf.number("obstacle_influence_m", Range::above(0.0), h.apf.obstacle_influence_m);
  h.apf.obstacle_gain_mps = apf.number("obstacle_gain_mps", Range::atLeast(0.0), h.apf.obstacle_gain_mps);
  h.apf.vessel_gain_mps = apf.number("vessel_gain_mps", Range::atLeast(0.0), h.apf.vessel_gain_mps);
  apf.rejectUnknownKeys();

  if (h.capture_radius_m >= h.encircle_radius_m) {
    r.fail("capture_radius_m", "must be smaller than hunt.encircle_radius_m (the circle narrows)");
  }
  if (h.capture_radius_m <= safe) {
    std::ostringstream out;
    out << h.capture_radius_m << " m is not above the collision-safe distance min_vessel_separation_m + half hull lengths = "
        << safe << " m; allowed (" << safe << ", encircle_radius_m)";
    r.fail("capture_radius_m", out.str());
  }
  if (h.block_max_s < h.block_min_s) r.fail("block_max_s", "must be >= hunt.block_min_s");
  return h;
}

void checkInFreeWater(const MapReader& r, const std::string& key, geom::Vec2 p, const MapConfig& map) {
  const geom::Aabb& b = map.bounds;
  if (p.x < b.min.x || p.x > b.max.x || p.y < b.min.y || p.y > b.max.y) {
    std::ostringstream out;
    out << "(" << p.x << ", " << p.y << ") lies outside map.bounds [" << b.min.x << ", " << b.max.x
        << "] x [" << b.min.y << ", " << b.max.y << "]";
    r.fail(key, out.str());
  }
  for (const geom::Obstacle& o : map.planning_obstacles) {
    if (o.contains(p)) {
      std::ostringstream out;
      out << "(" << p.x << ", " << p.y << ") lies inside the expanded obstacle '" << o.name()
          << "'; allowed: free water";
      r.fail(key, out.str());
    }
  }
}

Scenario parseDocument(const YAML::Node& root, const std::string& origin) {
  const MapReader top(root, origin, "");
  Scenario s;
  s.source_file = origin;
  s.name = top.text("name");
  s.seed = top.unsignedInteger("seed", std::numeric_limits<std::uint64_t>::max(), 0);

  const MapReader map_reader = top.map("map");
  s.map = parseMap(map_reader);
  map_reader.rejectUnknownKeys();

  const MapReader planner_reader = top.optionalMap("planner");
  s.planner = parsePlanner(planner_reader);
  planner_reader.rejectUnknownKeys();

  const MapReader model = top.optionalMap("vessel_model");
  s.vessel_limits = parseLimits(model, s.vessel_limits);
  s.cruise_speed_mps = model.number("cruise_speed_mps", Range::above(0.0), s.vessel_limits.max_surge_mps);
  model.rejectUnknownKeys();
  if (s.cruise_speed_mps > s.vessel_limits.max_surge_mps) {
    model.fail("cruise_speed_mps", "must not exceed vessel_model.max_surge_mps");
  }
  const double min_radius = s.vessel_limits.minTurningRadius_m();
  if (s.planner.turning_radius_m < min_radius - 1e-9) {
    std::ostringstream out;
    out << s.planner.turning_radius_m << " m is below max_surge_mps / max_yaw_rate_radps = " << min_radius
        << " m, so the path could not be flown at full speed; allowed [" << min_radius << ", +inf)";
    planner_reader.fail("turning_radius_m", out.str());
  }

  std::set<std::uint16_t> ids;
  top.forEach("vessels", true, [&](const MapReader& v, std::size_t) {
    VesselSpec spec;
    spec.id = static_cast<std::uint16_t>(v.unsignedInteger("id", 65535));
    if (spec.id == 0) v.fail("id", "0 is reserved; allowed [1, 65535]");
    if (!ids.insert(spec.id).second) v.fail("id", std::to_string(spec.id) + " is used by another vessel");
    spec.start_m = v.point("start");
    spec.start_heading_rad = geom::wrapAngle(v.number("heading_deg", Range::closed(-360, 360), 0.0) * kDegToRad);
    checkInFreeWater(v, "start", spec.start_m, s.map);
    s.vessels.push_back(spec);
  });
  if (s.vessels.empty() || s.vessels.size() > kMaxFleet) {
    top.fail("vessels", "must list between 1 and " + std::to_string(kMaxFleet) + " vessels");
  }

  const MapReader target = top.map("target");
  s.target = parseTarget(target);
  checkInFreeWater(target, "start", s.target.start_m, s.map);
  for (std::size_t i = 0; i < s.target.route_m.size(); ++i) {
    checkInFreeWater(target, "route[" + std::to_string(i) + "]", s.target.route_m[i], s.map);
  }
  target.rejectUnknownKeys();

  const MapReader sim = top.optionalMap("simulation");
  s.simulation = parseSimulation(sim);
  sim.rejectUnknownKeys();

  const MapReader hunt = top.optionalMap("hunt");
  s.hunt = parseHunt(hunt, s);
  hunt.rejectUnknownKeys();

  top.rejectUnknownKeys();
  return s;
}

}  // namespace

const VesselSpec* Scenario::findVessel(std::uint16_t id) const {
  for (const VesselSpec& v : vessels) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(origin + ": a scenario must be a YAML mapping");
  return parseDocument(root, origin);
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseScenario(buffer.str(), path);
}

const char* toString(TargetBehaviour behaviour) {
  return behaviour == TargetBehaviour::kRoute ? "route" : "escape";
}
const char* toString(TimeMode mode) { return mode == TimeMode::kLockStep ? "lockstep" : "realtime"; }
const char* toString(Strategy strategy) {
  switch (strategy) {
    case Strategy::kPaper: return "paper";
    case Strategy::kApproaching: return "approaching";
    case Strategy::kApf: return "apf";
  }
  return "paper";
}

}  // namespace usv::scenario
