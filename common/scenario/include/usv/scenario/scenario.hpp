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
#include "usv/planner/planner_config.hpp"

namespace usv::scenario {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MapConfig {
  geom::Aabb bounds{{-450.0, -450.0}, {450.0, 450.0}};  // m
  double expansion_coefficient = 1.5;                    // E of Eq. 4
  double safety_margin_m = 2.0;                          // added around every expanded shape, m
  std::vector<geom::Obstacle> true_obstacles;            // what a hull really hits
  std::vector<geom::Obstacle> planning_obstacles;        // Eq. 4 + margin: what plans avoid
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

/// kOpenWater: the stronger evader (issue 13): of the headings it can turn to, the one whose
/// straight run keeps the most time ahead of every detected USV in open water.
enum class TargetBehaviour { kRoute, kEscape, kOpenWater };

struct TargetSpec {
  geom::Vec2 start_m;
  double start_heading_rad = 0.0;
  double speed_mps = 10.0;                  // v_goal (Table 1)
  dynamics::VesselLimits limits;            // max_yaw_rate 0.7 rad/s (Table 1)
  TargetBehaviour behaviour = TargetBehaviour::kRoute;
  std::vector<geom::Vec2> route_m;          // waypoints of kRoute, in order
  bool loop_route = false;                  // start over after the last waypoint
  double waypoint_radius_m = 10.0;          // a waypoint counts as reached within this, m
  double detection_range_m = 80.0;          // kEscape: USVs nearer than this are evaded, m
  double open_water_horizon_s = 30.0;       // kOpenWater: how far ahead each heading is scored, s
};

enum class TimeMode { kLockStep, kRealTime };

struct SimulationConfig {
  TimeMode mode = TimeMode::kLockStep;
  double step_s = 0.05;                    // integration and lock-step tick, s
  double time_limit_s = 300.0;             // sim time after which the run ends as timeout, s
  double state_rate_hz = 20.0;             // real-time mode: state publication rate, Hz
  /// Lock-step: an agent whose command writer is alive but that answers nothing for this
  /// long (wall clock) is marked lost. Liveliness loss marks it lost at once.
  double agent_silence_timeout_s = 20.0;
  double startup_timeout_s = 60.0;         // wall time allowed for every agent to join, s
  double boundary_margin_m = 5.0;          // the target escapes within this of the boundary, m
};

enum class Strategy { kPaper, kApproaching, kApf };

struct UArrayConfig {
  double a_m = 20.0;        // width factor a (Table 1), m
  double b_m = 190.0;       // distance factor b (Table 1), m
  double eta = 8.0;         // compaction factor of Eq. 16
  double lambda_m = 50.0;   // least distance from the U to the target, m
};

struct ApfConfig {
  double attraction_gain_per_s = 0.3;   // speed towards the ring point per metre of error, 1/s
  double obstacle_influence_m = 40.0;   // obstacles repel within this distance, m
  double obstacle_gain_mps = 15.0;      // repulsion speed at contact, m/s
  double vessel_gain_mps = 10.0;        // repulsion from other hulls at contact, m/s
};

struct HuntConfig {
  Strategy strategy = Strategy::kPaper;
  UArrayConfig u_array;
  /// Length that scales Eq. 18's number into Rv (docs/paper-mapping.md), m.
  double radius_scale_m = 15.0;
  double encircle_radius_m = 60.0;         // Rv, m (default: Eq. 18 x radius_scale_m)
  double capture_radius_m = 35.0;          // Rc, m (default: 0.6 Rv)
  double slot_tolerance_m = 20.0;          // a USV holds its U slot within this, m
  double ring_tolerance_m = 15.0;          // a USV holds its ring slot within this, m
  double settle_s = 0.5;                   // a formation must hold this long, s
  double encircle_trigger_m = 120.0;       // PRE_FORM ends once the target comes this near a USV, m
  double ambush_margin_s = 0.0;            // a U slot must be reachable this long before the target, s
  double ring_margin_s = 30.0;             // the wide circle is formed only with this much time to spare, s
  double boundary_alert_m = 150.0;         // BLOCK when the target heads for the boundary this near, m
  double pre_form_limit_s = 120.0;         // PRE_FORM gives up after this, s
  double prediction_horizon_s = 90.0;      // target path prediction horizon, s
  double block_gap_deg = 150.0;            // a gap this wide ahead of the target triggers BLOCK, deg
  double block_step_deg = 15.0;            // fan spacing of Eq. 26, deg
  double block_min_s = 2.0;
  double block_max_s = 8.0;
  ApfConfig apf;
  double capture_tolerance_m = 15.0;       // a USV within Rc + this counts as on the circle, m
  double capture_hold_s = 3.0;             // the capture condition must hold this long, s
  double max_angular_gap_deg = 150.0;      // largest gap between USVs seen from the target, deg
  double min_vessel_separation_m = 12.0;   // agents keep at least this from other hulls, m
  double reassign_period_s = 2.0;          // the coordinator re-solves the assignment this often, s
};

/// The water itself (docs/scenario.md, environment): the current every hull and the target
/// drift with; agents and the coordinator read it from the same scenario file.
struct EnvironmentConfig {
  dynamics::CurrentField current;  // none by default
};

struct Scenario {
  std::string source_file;
  std::string name;
  std::uint64_t seed = 0;
  MapConfig map;
  planner::PlannerConfig planner;
  dynamics::VesselLimits vessel_limits;    // every USV
  double cruise_speed_mps = 15.0;          // speed the agents hold in transit (u of Table 1)
  std::vector<VesselSpec> vessels;
  TargetSpec target;
  SimulationConfig simulation;
  HuntConfig hunt;
  ExternalConfig external;
  EnvironmentConfig environment;

  const VesselSpec* findVessel(std::uint16_t id) const;
};

/// Throws ScenarioError.
Scenario loadScenario(const std::string& path);
/// `origin` names the text in error messages (a file path, or "<string>").
Scenario parseScenario(const std::string& yaml_text, const std::string& origin);

const char* toString(TargetBehaviour behaviour);
const char* toString(TimeMode mode);
const char* toString(Strategy strategy);
const char* toString(VesselSource source);

}  // namespace usv::scenario
