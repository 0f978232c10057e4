#pragma once
// A scenario: the map, the fleet, the target, the simulation and hunt settings.
// Loaded strictly from YAML (see docs/scenario.md): an unknown key, a missing required key
// or a value out of range is a ScenarioError naming the file, the key and the allowed range.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "usv/dynamics/current_field.hpp"
#include "usv/dynamics/vessel_model.hpp"
#include "usv/geo/local_frame.hpp"
#include "usv/geometry/obstacle.hpp"
#include "usv/guidance/apf_params.hpp"
#include "usv/hunt/hunt_settings.hpp"
#include "usv/planner/planner_config.hpp"

namespace usv::scenario {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MapConfig {
  geom::Aabb bounds{{-450.0, -450.0}, {450.0, 450.0}};  // m
  double expansion_coefficient = 1.5;                   // E of Eq. 4
  double safety_margin_m = 2.0;                         // added around every expanded shape, m
  std::vector<geom::Obstacle> true_obstacles;           // what a hull really hits
  std::vector<geom::Obstacle> planning_obstacles;       // Eq. 4 + margin: what plans avoid
  /// map.origin: the WGS84 point of the local frame's origin (geo::LocalFrame); empty for a
  /// purely local map.
  std::optional<geo::GeoPoint> origin;
  /// map.obstacles_geojson as given, and resolved against the scenario file's directory
  /// (empty: none). Its islands are in true_obstacles after the map.obstacles entries.
  std::string obstacles_geojson;
  std::string obstacles_geojson_path;
};

/// Where a vessel's motion comes from: the world's own simulation, or reports of a real
/// (or externally simulated) boat on usv/vessel_report (docs/topics.md).
enum class VesselSource { kSimulated, kExternal };

struct VesselSpec {
  std::uint16_t id = 1;
  geom::Vec2 start_m;
  double start_heading_rad = 0.0;
  VesselSource source = VesselSource::kSimulated;
};

/// A `vessels[]` entry's settings but its id and start (read and checked by the loader:
/// unique ids, free water): heading in degrees in the file, radians here.
const settings::FieldTable<VesselSpec>& vesselSpecFields();

/// How the world judges the reports of external vessels (section `external`).
struct ExternalConfig {
  /// No accepted report for this long (world clock, from its arrival): the vessel is stale.
  double stale_after_s = 2.0;
  /// No accepted report for this long: the vessel is lost and its slot re-assigned.
  double lost_after_s = 5.0;
  /// A report farther from the last accepted one than this x max_surge_mps x dt (plus the
  /// two reports' horizontal accuracies) is a jump, refused; also caps speed_mps.
  double max_speed_factor = 1.5;
};

/// The `external:` section's field table (docs/scenario.md's rows are held to it).
const settings::FieldTable<ExternalConfig>& externalFields();

/// kOpenWater: the stronger evader (issue 13): of the headings it can turn to, the one whose
/// straight run keeps the most time ahead of every detected USV in open water.
/// In the order of targetFields()' behaviour names, which the table reads by index.
enum class TargetBehaviour { kRoute, kEscape, kOpenWater };

struct TargetSpec {
  geom::Vec2 start_m;
  double start_heading_rad = 0.0;
  double speed_mps = 10.0;        // v_goal (Table 1)
  dynamics::VesselLimits limits;  // max_yaw_rate 0.7 rad/s (Table 1)
  TargetBehaviour behaviour = TargetBehaviour::kRoute;
  std::vector<geom::Vec2> route_m;     // waypoints of kRoute, in order
  bool loop_route = false;             // start over after the last waypoint
  double waypoint_radius_m = 10.0;     // a waypoint counts as reached within this, m
  double detection_range_m = 80.0;     // kEscape: USVs nearer than this are evaded, m
  double flee_weight = 3.0;            // kEscape: weight of a USV at distance 0 against the boundary's 1
  double open_water_horizon_s = 30.0;  // kOpenWater: how far ahead each heading is scored, s
};

/// The `target:` section's settings (speed, behaviour, radii, horizon); its start, heading
/// and route are the run's data and its limits the hull's table (dynamics::vesselLimitsFields()).
/// docs/scenario.md's rows are held to it.
const settings::FieldTable<TargetSpec>& targetFields();
/// The map's settings: Eq. 4's expansion and the safety margin (its shapes are data).
const settings::FieldTable<MapConfig>& mapFields();

enum class TimeMode { kLockStep, kRealTime };

struct SimulationConfig {
  TimeMode mode = TimeMode::kLockStep;
  double step_s = 0.05;         // integration and lock-step tick, s
  double time_limit_s = 300.0;  // sim time after which the run ends as timeout, s
  double state_rate_hz = 20.0;  // real-time mode: state publication rate, Hz
  /// Lock-step: an agent whose command writer is alive but that answers nothing for this
  /// long (wall clock) is marked lost. Liveliness loss marks it lost at once.
  double agent_silence_timeout_s = 20.0;
  double startup_timeout_s = 60.0;  // wall time allowed for every agent to join, s
  double boundary_margin_m = 5.0;   // the target escapes within this of the boundary, m
};

/// The `simulation:` section's field table (docs/scenario.md's rows are held to it).
const settings::FieldTable<SimulationConfig>& simulationFields();

/// The water itself (docs/scenario.md, environment): the current every hull and the target
/// drift with; agents and the coordinator read it from the same scenario file.
struct EnvironmentConfig {
  /// `environment.current`'s uniform part as the file gives it (dynamics::currentSetFields()).
  dynamics::CurrentSet uniform_current;
  /// The field every process uses: uniform_current plus the vortices; none by default.
  dynamics::CurrentField current;
};

struct Scenario {
  std::string source_file;
  std::string name;
  std::uint64_t seed = 0;
  MapConfig map;
  planner::PlannerConfig planner;
  dynamics::VesselLimits vessel_limits;  // every USV
  double cruise_speed_mps = 15.0;        // speed the agents hold in transit (u of Table 1)
  std::vector<VesselSpec> vessels;
  TargetSpec target;
  SimulationConfig simulation;
  /// The `hunt:` section (hunt::huntSettingsFields()); angles in radians, the defaults
  /// derived from the fleet and the target filled in at load.
  hunt::HuntSettings hunt;
  guidance::ApfParams apf;  // the `hunt.apf:` section (guidance::apfParamsFields())
  ExternalConfig external;
  EnvironmentConfig environment;

  const VesselSpec* findVessel(std::uint16_t id) const;
};

/// The `vessel_model:` settings that are the fleet's, not the hull's (cruise_speed_mps; the
/// hull's are dynamics::vesselLimitsFields()). docs/scenario.md's rows are held to both.
const settings::FieldTable<Scenario>& vesselModelFields();

/// Throws ScenarioError.
Scenario loadScenario(const std::string& path);
/// `origin` names the text in error messages (a file path, or "<string>").
Scenario parseScenario(const std::string& yaml_text, const std::string& origin);

const char* toString(TargetBehaviour behaviour);
const char* toString(TimeMode mode);
const char* toString(VesselSource source);

}  // namespace usv::scenario
