#include "usv/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "usv/hunt/formation.hpp"
#include "usv/scenario/geojson.hpp"
#include "usv/scenario/limits.hpp"
#include "yaml_reader.hpp"

namespace usv::scenario {
namespace {

using detail::MapReader;
using detail::Range;

constexpr double kDegToRad = geom::kPi / 180.0;

/// A start heading: degrees in the file (from east, counter-clockwise), radians wrapped to
/// (-pi, pi] in the struct.
double headingFromDegrees(double degrees) { return geom::wrapAngle(degrees * kDegToRad); }
double headingToDegrees(double radians) { return radians / kDegToRad; }

// Upper ends of the physical quantities: far beyond any real vessel or hunt, low enough that
// a typo such as 1e300 is refused instead of overflowing the geometry or the simulation.
// (The hull's own ranges are in dynamics::vesselLimitsFields().)
constexpr double kMaxSpeed_mps = 100.0;     // ~194 knots
constexpr double kMaxHuntLength_m = 1.0e5;  // radii, ranges, trigger distances: 100 km
constexpr double kMaxTolerance_m = 1.0e4;

/// The GeoJSON path as written, resolved against the scenario file's directory.
std::string resolveNextTo(const std::string& scenario_origin, const std::string& path) {
  if (path.empty() || path.front() == '/') return path;
  const std::size_t slash = scenario_origin.find_last_of('/');
  if (slash == std::string::npos) return path;
  return scenario_origin.substr(0, slash + 1) + path;
}

/// map.origin and map.obstacles_geojson: the local frame's place on the Earth, and the
/// islands drawn in (lon, lat).
void parseGeodetic(const MapReader& r, MapConfig& map, std::set<std::string>& names) {
  if (r.has("origin")) {
    const MapReader o = r.map("origin");
    const geo::GeoPoint origin{o.number("lat_deg", Range{-90.0, 90.0, false, false}),
                               o.number("lon_deg", Range::closed(-180.0, 180.0))};
    o.rejectUnknownKeys();
    map.origin = origin;
  }
  if (!r.has("obstacles_geojson")) return;
  map.obstacles_geojson = r.text("obstacles_geojson");
  if (!map.origin) {
    r.fail("obstacles_geojson", "needs map.origin {lat_deg, lon_deg}: GeoJSON positions are WGS84 (lon, lat)");
  }
  map.obstacles_geojson_path = resolveNextTo(r.origin(), map.obstacles_geojson);
  std::vector<geom::Obstacle> islands;
  try {
    islands = loadGeoJsonObstacles(map.obstacles_geojson_path, geo::LocalFrame(*map.origin), map.bounds);
  } catch (const GeoJsonError& e) {
    r.fail("obstacles_geojson", e.what());
  }
  for (geom::Obstacle& island : islands) {
    if (!names.insert(island.name()).second) {
      r.fail("obstacles_geojson",
             map.obstacles_geojson_path + ": obstacle name '" + island.name() + "' is used by another obstacle");
    }
    map.true_obstacles.push_back(std::move(island));
  }
  if (map.true_obstacles.size() > limits::kMaxObstacles) {
    r.fail("obstacles_geojson", "map.obstacles and the GeoJSON islands make " +
                                    std::to_string(map.true_obstacles.size()) + " obstacles; allowed at most " +
                                    std::to_string(limits::kMaxObstacles) +
                                    " (ObstacleMap.true_obstacles is sequence<ObstacleShape, 512> in idl/usv.idl)");
  }
}

/// Reads the settings of `fields` that the file gives into `into` (the others keep the
/// struct's value) and returns the keys given. Each value is checked against its range as
/// it is read; a key "m.k" is k of the nested mapping m (one level), whose unknown keys
/// are refused.
template <class Settings>
std::set<std::string> readFields(const MapReader& section, const settings::FieldTable<Settings>& fields,
                                 Settings& into) {
  std::set<std::string> given;
  std::map<std::string, MapReader> nested;
  for (const settings::Field<Settings>& f : fields) {
    const std::string key = f.key;
    const std::size_t dot = key.find('.');
    const MapReader* reader = &section;
    if (dot != std::string::npos) {
      const std::string mapping = key.substr(0, dot);
      auto it = nested.find(mapping);
      if (it == nested.end()) it = nested.emplace(mapping, section.optionalMap(mapping)).first;
      reader = &it->second;
    }
    const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    if (!reader->has(leaf)) {
      if (f.required) reader->number(leaf, f.range);  // refuses the missing key by name
      continue;
    }
    given.insert(key);
    if (f.isChoice()) {
      const std::vector<std::string> names(f.choices.begin(), f.choices.end());
      const std::string name = reader->choice(leaf, names, names.front());
      f.set_choice(into, static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()));
    } else if (f.isFlag()) {
      f.flag(into) = reader->boolean(leaf, f.flag(into));
    } else {
      f.number(into) = f.toStruct(reader->number(leaf, f.range));
    }
  }
  for (const auto& [mapping, reader] : nested) reader.rejectUnknownKeys();
  return given;
}

MapConfig parseMap(const MapReader& r) {
  MapConfig map;
  const MapReader bounds = r.map("bounds");
  map.bounds.min = bounds.point("min");
  map.bounds.max = bounds.point("max");
  bounds.rejectUnknownKeys();
  if (!(map.bounds.max.x > map.bounds.min.x) || !(map.bounds.max.y > map.bounds.min.y)) {
    r.fail("bounds", "max must be greater than min on both axes");
  }
  readFields(r, mapFields(), map);
  std::set<std::string> names;
  r.forEach("obstacles", false, limits::kMaxObstacles,
            "ObstacleMap.true_obstacles is sequence<ObstacleShape, " + std::to_string(limits::kMaxObstacles) +
                "> in idl/usv.idl",
            [&](const MapReader& o, std::size_t index) {
              const std::string name =
                  o.boundedText("name", limits::kMaxObstacleNameLength,
                                "ObstacleShape.name is string<" + std::to_string(limits::kMaxObstacleNameLength) + ">",
                                "obstacle_" + std::to_string(index));
              if (!names.insert(name).second) o.fail("name", "'" + name + "' is used by another obstacle");
              const bool is_polygon = o.has("polygon");
              const bool is_circle = o.has("circle");
              if (is_polygon == is_circle) o.fail("polygon", "give exactly one of 'polygon' or 'circle'");
              try {
                if (is_polygon) {
                  map.true_obstacles.emplace_back(
                      name, geom::Polygon(o.points("polygon", 3, limits::kMaxPolygonVertices,
                                                   "ObstacleShape.vertices is sequence<Point2, " +
                                                       std::to_string(limits::kMaxPolygonVertices) + ">")));
                } else {
                  const MapReader c = o.map("circle");
                  const geom::Circle circle{c.point("centre"),
                                            c.number("radius_m", Range::aboveUpTo(0.0, limits::kMaxCoordinate_m))};
                  c.rejectUnknownKeys();
                  map.true_obstacles.emplace_back(name, circle);
                }
              } catch (const std::invalid_argument& e) {
                o.fail(is_polygon ? "polygon" : "circle", e.what());
              }
            });
  parseGeodetic(r, map, names);
  map.planning_obstacles = geom::expandForPlanning(map.true_obstacles, map.expansion_coefficient, map.safety_margin_m);
  return map;
}

TargetSpec parseTarget(const MapReader& r) {
  TargetSpec t;
  t.start_m = r.point("start");
  const std::set<std::string> given = readFields(r, targetFields(), t);
  // The target's own limits: the hull's table, with max_surge = speed and omega_goal of
  // Table 1 as defaults.
  t.limits.max_surge_mps = t.speed_mps;
  t.limits.max_yaw_rate_radps = 0.7;
  const MapReader limits = r.optionalMap("limits");
  readFields(limits, dynamics::vesselLimitsFields(), t.limits);
  limits.rejectUnknownKeys();
  if (t.speed_mps > t.limits.max_surge_mps) {
    r.fail("speed_mps", "must not exceed target.limits.max_surge_mps");
  }
  if (t.behaviour == TargetBehaviour::kRoute) {
    t.route_m = r.points("route", 1);  // not sent over DDS: no IDL bound
  } else if (r.has("route")) {
    r.fail("route", "only a 'route' target follows a route; remove it or set behaviour: route");
  }
  if (t.behaviour != TargetBehaviour::kOpenWater && given.count("open_water_horizon_s") != 0) {
    r.fail("open_water_horizon_s",
           "only an 'open_water' target scores headings ahead; remove it or set behaviour: open_water");
  }
  return t;
}

SimulationConfig parseSimulation(const MapReader& r) {
  SimulationConfig s;
  readFields(r, simulationFields(), s);
  return s;
}

planner::PlannerConfig parsePlanner(const MapReader& r) {
  planner::PlannerConfig p;
  readFields(r, planner::plannerConfigFields(), p);
  return p;
}

/// The `hunt:` section: the table's settings, the defaults derived from the fleet and the
/// target, and the conditions between settings.
hunt::HuntSettings parseHunt(const MapReader& r, const Scenario& s) {
  hunt::HuntSettings h;
  const std::set<std::string> given = readFields(r, hunt::huntSettingsFields(), h);
  const auto defaulted = [&](const char* key) { return given.count(key) == 0; };

  if (!hunt::lambdaConditionHolds(h.u_array)) {
    const double a = h.u_array.a_m, lambda = h.u_array.lambda_m;
    std::ostringstream out;
    out << h.u_array.b_m << " violates the lambda condition of Eq. 15 (the U must keep lambda_m = " << lambda
        << " m from the target): allowed [" << hunt::smallestAllowedB(a, lambda) << ", +inf) for a_m = " << a;
    r.optionalMap("u_array").fail("b_m", out.str());
  }

  // Eq. 18 gives a number without unit; radius_scale_m turns it into Rv.
  if (defaulted("radius_scale_m")) h.radius_scale_m = s.planner.turning_radius_m;
  const std::vector<double> ship_speeds(s.vessels.size(), s.cruise_speed_mps);
  const std::vector<double> ship_yaw_rates(s.vessels.size(), s.vessel_limits.max_yaw_rate_radps);
  const double eq18 =
      hunt::eq18Factor(s.target.speed_mps, s.target.limits.max_yaw_rate_radps, ship_speeds, ship_yaw_rates);
  // The capture circle must leave room between hull and target; the defaults never go
  // below it (Eq. 18 gives small rings for one or two vessels).
  const double safe = h.min_vessel_separation_m + 0.5 * (s.vessel_limits.length_m + s.target.limits.length_m);
  if (defaulted("encircle_radius_m")) h.encircle_radius_m = std::max(eq18 * h.radius_scale_m, 2.5 * safe);
  if (defaulted("capture_radius_m")) h.capture_radius_m = std::max(0.6 * h.encircle_radius_m, 1.5 * safe);

  if (h.capture_radius_m >= h.encircle_radius_m) {
    r.fail("capture_radius_m", "must be smaller than hunt.encircle_radius_m (the circle narrows)");
  }
  if (h.capture_radius_m <= safe) {
    std::ostringstream out;
    out << h.capture_radius_m
        << " m is not above the collision-safe distance min_vessel_separation_m + half hull lengths = " << safe
        << " m; allowed (" << safe << ", encircle_radius_m)";
    r.fail("capture_radius_m", out.str());
  }
  if (h.block_max_s < h.block_min_s) r.fail("block_max_s", "must be >= hunt.block_min_s");
  return h;
}

void checkInFreeWater(const MapReader& r, const std::string& key, geom::Vec2 p, const MapConfig& map) {
  const geom::Aabb& b = map.bounds;
  if (p.x < b.min.x || p.x > b.max.x || p.y < b.min.y || p.y > b.max.y) {
    std::ostringstream out;
    out << "(" << p.x << ", " << p.y << ") lies outside map.bounds [" << b.min.x << ", " << b.max.x << "] x ["
        << b.min.y << ", " << b.max.y << "]";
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

/// Refuses a map whose planner grid could not be held: every agent and the coordinator
/// build one (limits::kMaxPlannerGridCells).
void checkPlannerGrid(const MapReader& map_reader, const MapReader& planner_reader, const MapConfig& map,
                      double resolution_m) {
  const double width = map.bounds.max.x - map.bounds.min.x;
  const double height = map.bounds.max.y - map.bounds.min.y;
  if (width < resolution_m || height < resolution_m) {
    std::ostringstream out;
    out << width << " m x " << height << " m is narrower than one planner cell; allowed: sides of at least "
        << "planner.resolution_m = " << resolution_m << " m";
    map_reader.fail("bounds", out.str());
  }
  // The planner's own cell count (OccupancyGrid::rasterise).
  const auto cellsFor = [&](double res) { return std::ceil(width / res - 1e-9) * std::ceil(height / res - 1e-9); };
  const double cap = static_cast<double>(limits::kMaxPlannerGridCells);
  const double cells = cellsFor(resolution_m);
  if (cells <= cap) return;
  // The finest resolution that fits, rounded up to a centimetre (a few steps at most: the
  // square root is within one cell a side of the answer).
  double finest = std::ceil(std::sqrt(width * height / cap) * 100.0) / 100.0;
  for (int step = 0; step < 100000 && cellsFor(finest) > cap; ++step) finest += 0.01;
  const auto whole = [](double v) { return static_cast<unsigned long long>(v); };
  std::ostringstream out;
  out << "the planner's grid over map.bounds (" << width << " m x " << height << " m) ";
  if (finest > planner::kMaxResolution_m) {
    out << "would have " << whole(cellsFor(planner::kMaxResolution_m))
        << " cells even at the coarsest planner.resolution_m of " << planner::kMaxResolution_m << " m; allowed at most "
        << limits::kMaxPlannerGridCells << " (" << limits::kMaxPlannerGridCellsText << ") cells: make the map smaller";
  } else {
    out << "at " << resolution_m << " m cells would have " << whole(std::ceil(width / resolution_m - 1e-9)) << " x "
        << whole(std::ceil(height / resolution_m - 1e-9)) << " = " << whole(cells) << " cells; allowed at most "
        << limits::kMaxPlannerGridCells << " (" << limits::kMaxPlannerGridCellsText
        << ") cells, 2 bits each in a grid file the planning processes of a host share; "
        << "allowed resolution_m for this map: [" << finest << ", " << planner::kMaxResolution_m << "]";
  }
  planner_reader.fail("resolution_m", out.str());
}

/// The hull rectangle (length along the heading, beam across) centred on the position,
/// as the simulator's collision check places it.
geom::Polygon hullAt(geom::Vec2 position, double heading_rad, const dynamics::VesselLimits& hull) {
  const geom::Vec2 along = geom::unitVector(heading_rad) * (0.5 * hull.length_m);
  const geom::Vec2 across = geom::perpendicularLeft(geom::unitVector(heading_rad)) * (0.5 * hull.beam_m);
  return geom::Polygon(
      {position - along - across, position + along - across, position + along + across, position - along + across});
}

bool hullTouches(const geom::Polygon& hull, const geom::Obstacle& obstacle) {
  if (!hull.boundingBox().overlaps(obstacle.boundingBox())) return false;
  if (const geom::Circle* c = obstacle.circle()) {
    return geom::distance(hull, c->centre) <= c->radius_m + obstacle.inflation_m();
  }
  return geom::distance(hull, *obstacle.polygon()) <= obstacle.inflation_m();
}

/// A hull already placed, for the overlap check of the hulls placed after it.
struct PlacedHull {
  std::string what;  // "vessel 3"
  geom::Polygon shape;
};

/// A run whose hulls overlap at tick 0 records collisions before anyone moved: refuses a
/// hull that touches a true obstacle or a hull placed before it.
void checkStartHull(const MapReader& r, const std::string& key, const std::string& what, const geom::Polygon& hull,
                    const MapConfig& map, const std::vector<PlacedHull>& placed) {
  const std::string allowed =
      "; allowed: a start where the hull (length_m x beam_m along the heading) is apart "
      "from every obstacle and every other hull";
  for (const geom::Obstacle& o : map.true_obstacles) {
    if (hullTouches(hull, o)) r.fail(key, "the hull of " + what + " touches the obstacle '" + o.name() + "'" + allowed);
  }
  for (const PlacedHull& other : placed) {
    if (geom::distance(hull, other.shape) <= 0.0) {
      r.fail(key, "the hull of " + what + " overlaps the hull of " + other.what + allowed);
    }
  }
}

/// The target escapes within boundary_margin_m of the boundary (sim::WorldSimulator): a
/// margin that leaves no water, or a target that starts inside it, ends the run at tick 0.
void checkBoundaryMargin(const MapReader& sim_reader, const MapReader& target_reader, const Scenario& s) {
  const geom::Aabb& b = s.map.bounds;
  const double margin = s.simulation.boundary_margin_m;
  const double half_side = 0.5 * std::min(b.max.x - b.min.x, b.max.y - b.min.y);
  if (margin >= half_side) {
    std::ostringstream out;
    out << margin << " m leaves no water inside the map (half its smaller side is " << half_side
        << " m), so the target would escape at once; allowed [0, " << half_side << ")";
    sim_reader.fail("boundary_margin_m", out.str());
  }
  const geom::Vec2 p = s.target.start_m;
  const double to_boundary = std::min({p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y});
  if (to_boundary <= margin) {
    std::ostringstream out;
    out << "(" << p.x << ", " << p.y << ") is " << to_boundary
        << " m from the map boundary, within simulation.boundary_margin_m = " << margin
        << " m, so the run would end 'escaped' at once; allowed: more than " << margin << " m inside map.bounds";
    target_reader.fail("start", out.str());
  }
}

constexpr std::size_t kMaxVortices = 16;

/// environment: {current: {speed_mps, direction_deg, vortices: [{centre, core_radius_m,
/// circulation_m2ps}]}}; direction_deg is where the water flows TO, clockwise from north.
EnvironmentConfig parseEnvironment(const MapReader& r) {
  EnvironmentConfig e;
  const MapReader c = r.optionalMap("current");
  readFields(c, dynamics::currentSetFields(), e.uniform_current);
  std::vector<dynamics::Vortex> vortices;
  c.forEach("vortices", false, kMaxVortices, "at most " + std::to_string(kMaxVortices) + " vortices",
            [&](const MapReader& v, std::size_t) {
              dynamics::Vortex w;
              w.centre_m = v.point("centre");
              readFields(v, dynamics::vortexFields(), w);
              if (w.peakSpeed_mps() > dynamics::kMaxCurrentSpeed_mps) {
                std::ostringstream out;
                out << w.circulation_m2ps << " m^2/s gives a peak speed of " << w.peakSpeed_mps()
                    << " m/s at core_radius_m = " << w.core_radius_m
                    << " m (0.63817 |Gamma| / (2 pi rc)); allowed: a peak speed in [0, "
                    << dynamics::kMaxCurrentSpeed_mps << "] m/s, i.e. |circulation_m2ps| <= "
                    << std::abs(w.circulation_m2ps) * dynamics::kMaxCurrentSpeed_mps / w.peakSpeed_mps();
                v.fail("circulation_m2ps", out.str());
              }
              vortices.push_back(w);
            });
  c.rejectUnknownKeys();
  e.current = dynamics::CurrentField(e.uniform_current.velocity_mps(), std::move(vortices));
  return e;
}

Scenario parseDocument(const YAML::Node& root, const std::string& origin) {
  const MapReader top(root, origin, "");
  Scenario s;
  s.source_file = origin;
  s.name =
      top.boundedText("name", limits::kMaxScenarioNameLength,
                      "ObstacleMap.scenario_name is string<" + std::to_string(limits::kMaxScenarioNameLength) + ">");
  s.seed = top.unsignedInteger("seed", std::numeric_limits<std::uint64_t>::max(), 0);

  const MapReader map_reader = top.map("map");
  s.map = parseMap(map_reader);
  map_reader.rejectUnknownKeys();

  const MapReader planner_reader = top.optionalMap("planner");
  s.planner = parsePlanner(planner_reader);
  planner_reader.rejectUnknownKeys();
  checkPlannerGrid(map_reader, planner_reader, s.map, s.planner.resolution_m);

  const MapReader model = top.optionalMap("vessel_model");
  readFields(model, dynamics::vesselLimitsFields(), s.vessel_limits);
  if (readFields(model, vesselModelFields(), s).count("cruise_speed_mps") == 0) {
    s.cruise_speed_mps = s.vessel_limits.max_surge_mps;
  }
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
  std::vector<PlacedHull> hulls;
  std::vector<std::pair<MapReader, std::uint16_t>> external_vessels;  // checked against the mode below
  top.forEach("vessels", true, limits::kMaxFleet, "the DDS resource limits and discovery are sized for this",
              [&](const MapReader& v, std::size_t) {
                VesselSpec spec;
                spec.id = static_cast<std::uint16_t>(v.unsignedInteger("id", 65535));
                if (spec.id == 0) v.fail("id", "0 is reserved; allowed [1, 65535]");
                if (!ids.insert(spec.id).second) v.fail("id", std::to_string(spec.id) + " is used by another vessel");
                spec.start_m = v.point("start");
                readFields(v, vesselSpecFields(), spec);
                if (spec.source == VesselSource::kExternal) external_vessels.emplace_back(v, spec.id);
                checkInFreeWater(v, "start", spec.start_m, s.map);
                const std::string what = "vessel " + std::to_string(spec.id);
                const geom::Polygon hull = hullAt(spec.start_m, spec.start_heading_rad, s.vessel_limits);
                checkStartHull(v, "start", what, hull, s.map, hulls);
                hulls.push_back({what, hull});
                s.vessels.push_back(spec);
              });
  if (s.vessels.empty()) {
    top.fail("vessels", "must list between 1 and " + std::to_string(limits::kMaxFleet) + " vessels");
  }

  const MapReader target = top.map("target");
  s.target = parseTarget(target);
  checkInFreeWater(target, "start", s.target.start_m, s.map);
  checkStartHull(target, "start", "the target", hullAt(s.target.start_m, s.target.start_heading_rad, s.target.limits),
                 s.map, hulls);
  for (std::size_t i = 0; i < s.target.route_m.size(); ++i) {
    checkInFreeWater(target, "route[" + std::to_string(i) + "]", s.target.route_m[i], s.map);
  }
  target.rejectUnknownKeys();

  const MapReader sim = top.optionalMap("simulation");
  s.simulation = parseSimulation(sim);
  sim.rejectUnknownKeys();
  checkBoundaryMargin(sim, target, s);
  if (s.simulation.mode == TimeMode::kLockStep && !external_vessels.empty()) {
    // A measured boat moves on the wall clock; lock-step would stand the sim clock still.
    const auto& [reader, id] = external_vessels.front();
    reader.fail("source", "vessel " + std::to_string(id) +
                              " is external (its state comes from usv/vessel_report), which needs simulation.mode: "
                              "realtime; this scenario is lockstep");
  }

  const MapReader external = top.optionalMap("external");
  readFields(external, externalFields(), s.external);
  external.rejectUnknownKeys();
  if (s.external.lost_after_s <= s.external.stale_after_s) {
    std::ostringstream out;
    out << s.external.lost_after_s << " s is not longer than external.stale_after_s = " << s.external.stale_after_s
        << " s (a vessel is stale before it is lost); allowed (" << s.external.stale_after_s << ", 3600]";
    external.fail("lost_after_s", out.str());
  }

  const MapReader hunt = top.optionalMap("hunt");
  s.hunt = parseHunt(hunt, s);
  const MapReader apf = hunt.optionalMap("apf");
  readFields(apf, guidance::apfParamsFields(), s.apf);
  apf.rejectUnknownKeys();
  hunt.rejectUnknownKeys();

  const MapReader environment = top.optionalMap("environment");
  s.environment = parseEnvironment(environment);
  environment.rejectUnknownKeys();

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
  detail::rejectDuplicateKeys(root, origin);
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
  switch (behaviour) {
    case TargetBehaviour::kRoute: return "route";
    case TargetBehaviour::kEscape: return "escape";
    case TargetBehaviour::kOpenWater: return "open_water";
  }
  return "route";
}

const settings::FieldTable<Scenario>& vesselModelFields() {
  settings::Field<Scenario> cruise = settings::withNote(
      settings::numberField<Scenario>(
          "cruise_speed_mps", "m/s", settings::Range::aboveUpTo(0.0, kMaxSpeed_mps),
          [](Scenario& s) -> double& { return s.cruise_speed_mps; }, "speed the agents hold in transit"),
      "and at most max_surge_mps");
  cruise.derived_default = "max_surge_mps";
  static const settings::FieldTable<Scenario> table = {cruise};
  return table;
}

const settings::FieldTable<MapConfig>& mapFields() {
  using settings::Range;
  using M = MapConfig;
  const auto field = [](auto... args) { return settings::numberField<M>(args...); };
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<MapConfig> table = {
      field("expansion_coefficient", "", Range::closed(0.0, 10.0), [](M& m) -> double& { return m.expansion_coefficient; },
            "E of Eq. 4: planning shapes are the true shapes scaled by 1 + E about their centroid"),
      field("safety_margin_m", "m", Range::closed(0.0, 100.0), [](M& m) -> double& { return m.safety_margin_m; },
            "added around every expanded shape (vessel half-size plus safety range)"),
  };
  // clang-format on
  return table;
}

const settings::FieldTable<TargetSpec>& targetFields() {
  using settings::Range;
  using T = TargetSpec;
  const auto field = [](auto... args) { return settings::numberField<T>(args...); };
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<TargetSpec> table = {
      settings::convertedBy(field("heading_deg", "deg", Range::closed(-360.0, 360.0),
                                  [](T& t) -> double& { return t.start_heading_rad; }, "the target's heading at the start"),
                            headingFromDegrees, headingToDegrees),
      settings::withNote(field("speed_mps", "m/s", Range::aboveUpTo(0.0, kMaxSpeed_mps),
                               [](T& t) -> double& { return t.speed_mps; }, "v_goal of Table 1"),
                         "and at most limits.max_surge_mps"),
      settings::choiceField<T>("behaviour", {"route", "escape", "open_water"},
                               [](const T& t) { return static_cast<std::size_t>(t.behaviour); },
                               [](T& t, std::size_t i) { t.behaviour = static_cast<TargetBehaviour>(i); },
                               "route: follows route; escape: runs for the boundary; open_water: the stronger evader"),
      field("waypoint_radius_m", "m", Range::aboveUpTo(0.0, kMaxTolerance_m),
            [](T& t) -> double& { return t.waypoint_radius_m; }, "a waypoint counts as reached within this"),
      field("detection_range_m", "m", Range::aboveUpTo(0.0, kMaxHuntLength_m),
            [](T& t) -> double& { return t.detection_range_m; }, "escape, open_water: USVs nearer than this are evaded"),
      field("flee_weight", "", Range::closed(0.0, 100.0), [](T& t) -> double& { return t.flee_weight; },
            "escape: pull away from a USV at distance 0 against the boundary's 1 (falls off linearly to detection_range_m)"),
      settings::flagField<T>("loop_route", [](T& t) -> bool& { return t.loop_route; },
                             "start the route over after its last waypoint (otherwise hold course)"),
      settings::withNote(field("open_water_horizon_s", "s", Range::aboveUpTo(0.0, 600.0),
                               [](T& t) -> double& { return t.open_water_horizon_s; },
                               "open_water: how far ahead each heading's run is scored"),
                         "and only with behaviour open_water"),
  };
  // clang-format on
  return table;
}

const settings::FieldTable<VesselSpec>& vesselSpecFields() {
  using settings::Range;
  using V = VesselSpec;
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<VesselSpec> table = {
      settings::convertedBy(settings::numberField<V>("heading_deg", "deg", Range::closed(-360.0, 360.0),
                                                     [](V& v) -> double& { return v.start_heading_rad; },
                                                     "the vessel's heading at the start, from east, counter-clockwise"),
                            headingFromDegrees, headingToDegrees),
      settings::choiceField<V>("source", {"simulated", "external"},
                               [](const V& v) { return static_cast<std::size_t>(v.source); },
                               [](V& v, std::size_t i) { v.source = static_cast<VesselSource>(i); },
                               "external: its state comes from usv/vessel_report (a real boat's bridge)"),
  };
  // clang-format on
  return table;
}

const settings::FieldTable<ExternalConfig>& externalFields() {
  using settings::Range;
  using E = ExternalConfig;
  const auto field = [](auto... args) { return settings::numberField<E>(args...); };
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<ExternalConfig> table = {
      field("stale_after_s", "s", Range::aboveUpTo(0.0, 600.0), [](E& e) -> double& { return e.stale_after_s; },
            "an external vessel with no valid report for this long is stale (its last state kept)"),
      settings::withNote(field("lost_after_s", "s", Range::aboveUpTo(0.0, 3600.0),
                               [](E& e) -> double& { return e.lost_after_s; },
                               "... for this long: lost, its slot re-assigned"),
                         "and above stale_after_s"),
      field("max_speed_factor", "", Range::closed(1.0, 10.0), [](E& e) -> double& { return e.max_speed_factor; },
            "a report implying more than this x vessel_model.max_surge_mps is a jump, refused"),
  };
  // clang-format on
  return table;
}

const settings::FieldTable<SimulationConfig>& simulationFields() {
  using settings::Range;
  using S = SimulationConfig;
  const auto field = [](auto... args) { return settings::numberField<S>(args...); };
  const settings::Field<S> mode = settings::choiceField<S>(
      "mode", {"lockstep", "realtime"}, [](const S& s) { return static_cast<std::size_t>(s.mode); },
      [](S& s, std::size_t i) { s.mode = static_cast<TimeMode>(i); },
      "lock-step: tick k+1 only when every live agent answered tick k");
  settings::Field<S> margin = field(
      "boundary_margin_m", "m", Range::closed(0.0, kMaxHuntLength_m),
      [](S& s) -> double& { return s.boundary_margin_m; }, "the target has escaped within this of the boundary");
  margin.range_note = "and below half the map's smaller side";
  // One setting per entry, laid out as a table.
  // clang-format off
  static const settings::FieldTable<SimulationConfig> table = {
      mode,
      field("step_s", "s", Range::closed(0.001, 1.0), [](S& s) -> double& { return s.step_s; },
            "tick length (integration sub-steps of at most 10 ms inside)"),
      field("time_limit_s", "s", Range::closed(1.0, 86400.0), [](S& s) -> double& { return s.time_limit_s; },
            "the run ends as timeout at this sim time"),
      field("state_rate_hz", "Hz", Range::closed(0.1, 1000.0), [](S& s) -> double& { return s.state_rate_hz; },
            "real-time mode: state publication rate"),
      field("agent_silence_timeout_s", "s", Range::closed(0.5, 600.0),
            [](S& s) -> double& { return s.agent_silence_timeout_s; },
            "lock-step: an agent silent this long (wall clock) is marked lost"),
      field("startup_timeout_s", "s", Range::closed(1.0, 600.0), [](S& s) -> double& { return s.startup_timeout_s; },
            "wall time for the next agent to join"),
      margin,
  };
  // clang-format on
  return table;
}

const char* toString(TimeMode mode) { return mode == TimeMode::kLockStep ? "lockstep" : "realtime"; }
const char* toString(VesselSource source) { return source == VesselSource::kSimulated ? "simulated" : "external"; }
}  // namespace usv::scenario
