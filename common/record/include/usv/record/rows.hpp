#pragma once
// The rows of the run log: one struct per topic of idl/usv.idl, field for field, in plain
// C++ types so that this library needs no DDS. Enumerations keep their IDL ordinal values
// (the log's enum_names table spells them). docs/recording.md describes every column;
// row_fields.hpp lists every row's fields (the columns are derived from it).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace usv::record {

struct PointRow {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// usv/vessel_state
struct VesselStateRow {
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  std::uint16_t vessel_id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double surge_mps = 0.0;
  double sway_mps = 0.0;
  double yaw_rate_radps = 0.0;
  int status = 0;  // msg::VesselStatus
};

/// usv/target_state
struct TargetStateRow {
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double surge_mps = 0.0;
  double sway_mps = 0.0;
  double yaw_rate_radps = 0.0;
  int behaviour = 0;  // msg::TargetBehaviour
  bool evading = false;
};

/// usv/run_status
struct RunStatusRow {
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  int outcome = 0;  // msg::RunOutcome
  double capture_time_s = -1.0;
  std::uint32_t collisions = 0;
  std::uint16_t active_vessels = 0;
  std::uint16_t lost_vessels = 0;
  std::uint32_t rejected_commands = 0;
  double min_vessel_target_distance_m = 0.0;
  bool finished = false;
};

/// usv/vessel_command
struct VesselCommandRow {
  std::uint64_t tick = 0;
  std::uint16_t vessel_id = 0;
  int mode = 0;  // msg::CommandMode
  double surge_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double heading_rad = 0.0;
};

/// usv/planned_path
struct PlannedPathRow {
  std::uint64_t tick = 0;
  std::uint16_t vessel_id = 0;
  std::uint32_t assignment_epoch = 0;
  int status = 0;  // msg::PlanStatus
  double length_m = 0.0;
  std::vector<PointRow> waypoints;
};

/// usv/assignment
struct AssignmentRow {
  std::uint64_t tick = 0;
  std::uint16_t vessel_id = 0;
  std::uint32_t epoch = 0;
  int phase = 0;  // msg::HuntPhase
  std::uint16_t slot = 0;
  PointRow point;
  double point_vx_mps = 0.0;
  double point_vy_mps = 0.0;
  double arrival_speed_mps = 0.0;
};

/// usv/hunt_status
struct HuntStatusRow {
  std::uint64_t tick = 0;
  int phase = 0;  // msg::HuntPhase
  std::uint32_t epoch = 0;
  std::string strategy;
  double formation_radius_m = 0.0;
  PointRow formation_centre;
  std::uint16_t assigned_vessels = 0;
};

/// usv/vessel_report (a real boat's bridge); also what the world judges (sim::ExternalReports).
/// Enums as their raw 32-bit values, so that a value outside the IDL enum is seen (and
/// refused) as such. The report has no tick of its own: `tick` is the world's newest run
/// status tick when the recorder received it.
struct VesselReportRow {
  std::uint64_t tick = 0;
  std::uint16_t vessel_id = 0;
  std::int64_t measurement_time_ns = 0;  // ns since 1970-01-01 UTC
  std::uint32_t fix_quality = 0;         // msg::FixQuality: 0 none .. 6 simulated
  std::uint32_t position_frame = 0;      // msg::PositionFrame: 0 local, 1 WGS84
  double x_m = 0.0;
  double y_m = 0.0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double horizontal_accuracy_m = 0.0;
  double heading_rad = 0.0;
  double course_rad = 0.0;
  double speed_mps = 0.0;
  bool yaw_rate_valid = false;
  double yaw_rate_radps = 0.0;
};

/// One msg::ObstacleShape, as received (not validated: the log keeps what was sent).
struct ShapeRow {
  std::string name;
  bool is_circle = false;
  std::vector<PointRow> vertices;
  PointRow centre;
  double radius_m = 0.0;
  double inflation_m = 0.0;
};

/// usv/obstacle_map
struct ObstacleMapRow {
  std::string scenario_name;
  PointRow bounds_min;
  PointRow bounds_max;
  double expansion_coefficient = 0.0;
  double safety_margin_m = 0.0;
  std::vector<ShapeRow> true_obstacles;
  std::vector<ShapeRow> planning_obstacles;
};

/// A row as read back: where it sits in the log and when it was received.
template <class Row>
struct Logged {
  std::int64_t seq = 0;                     ///< order of receipt over the whole log, from 1
  std::int64_t recv_wall_ns = 0;            ///< recorder's wall clock at receipt, ns since the Unix epoch
  std::optional<std::int64_t> sim_time_ns;  ///< sim time of the row (NULL: not known)
  Row row;
};

}  // namespace usv::record
