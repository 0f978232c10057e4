#pragma once
// What usv_plot draws from a run folder: the map, every vessel's and the target's track,
// the hunt's phases and the outcome. Read from run.db when the run was recorded, else
// from trajectory.csv and the scenario file (then without phases).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::plot_tool {

struct TrackPoint {
  double t_s = 0.0;
  geom::Vec2 position;
  double heading_rad = 0.0;
};

struct PhaseSpan {
  double from_s = 0.0;
  double to_s = 0.0;
  int phase = 0;  // msg::HuntPhase ordinal
};

/// The hunt's formation at one moment: the virtual points in slot order (the U array
/// during pre-form, the fan while blocking) and the circle (encircle, capture).
struct HuntMoment {
  double t_s = 0.0;
  int phase = 0;  // msg::HuntPhase ordinal
  std::vector<geom::Vec2> slot_points;
  std::optional<geom::Vec2> circle_centre;
  double circle_radius_m = 0.0;
};

struct RunData {
  std::string source;  ///< what it was read from, for messages
  std::string scenario_name;
  geom::Aabb bounds;
  std::vector<geom::Obstacle> true_obstacles;
  std::vector<geom::Obstacle> planning_obstacles;
  std::map<std::uint16_t, std::vector<TrackPoint>> vessels;
  std::vector<TrackPoint> target;
  std::vector<PhaseSpan> phases;  ///< at tick resolution; each to the next one's start
  std::vector<HuntMoment> hunt;   ///< sampled like the tracks; empty without run.db
  double step_s = 0.0;            ///< sim time of one tick; 0 when unknown
  std::string outcome;            ///< "captured", ... ; empty when unknown
  std::optional<double> capture_time_s;
  std::optional<geom::Vec2> final_circle_centre;  ///< the last formation circle, if any
  double final_circle_radius_m = 0.0;
};

/// Reads RUN_DIR/run.db if present, else RUN_DIR/trajectory.csv with the scenario
/// (`scenario_file`, or result.json's scenario_file). Throws std::runtime_error naming the
/// file and the problem.
RunData loadRun(const std::string& run_dir, const std::optional<std::string>& scenario_file, double sample_period_s);

/// Name of a HuntPhase ordinal, as the viewer shows it.
std::string phaseName(int phase);

}  // namespace usv::plot_tool
