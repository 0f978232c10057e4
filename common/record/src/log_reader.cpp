#include <functional>

#include "usv/record/log.hpp"

namespace usv::record {
namespace {

template <class T>
T narrow(std::int64_t v) {
  return static_cast<T>(v);
}

std::uint64_t unsignedOf(std::int64_t v) { return static_cast<std::uint64_t>(v); }

// Reads rows of `table` after `after_seq`: the stamp columns first, then `columns`,
// decoded from column 4 on by `decode`.
template <class Row>
std::vector<Logged<Row>> readRows(Database& db, const std::string& table, const std::string& columns,
                                  std::int64_t after_seq, std::int64_t limit,
                                  const std::function<void(const Statement&, Row&)>& decode) {
  Statement s(db, "SELECT seq, recv_wall_ns, sim_time_ns, tick, " + columns + " FROM " + table +
                      " WHERE seq > ? ORDER BY seq LIMIT ?");
  s.bind(1, after_seq).bind(2, limit);
  std::vector<Logged<Row>> rows;
  while (s.step()) {
    Logged<Row> r;
    r.seq = s.integer(0);
    r.recv_wall_ns = s.integer(1);
    r.sim_time_ns = s.maybeInteger(2);
    decode(s, r.row);
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

LogReader::LogReader(const std::string& path) : db_(path, Database::Mode::kReadOnly) {
  try {
    if (!db_.hasTable("meta")) throw RecordError(path + ": not a run log (no meta table)");
  } catch (const RecordError& e) {
    // SQLite says "file is not a database" for other files; say what was expected.
    throw RecordError(std::string(e.what()) + " (expected a run log written by usv_recorder)");
  }
  const auto m = meta();
  const auto version = m.find("schema_version");
  if (version == m.end()) throw RecordError(path + ": not a run log (meta has no schema_version)");
  if (version->second != std::to_string(kSchemaVersion)) {
    throw RecordError(path + ": run log schema version " + version->second + ", this program reads version " +
                      std::to_string(kSchemaVersion));
  }
}

std::map<std::string, std::string> LogReader::meta() {
  std::map<std::string, std::string> values;
  Statement s(db_, "SELECT key, value FROM meta");
  while (s.step()) values[s.text(0)] = s.text(1);
  return values;
}

std::vector<Logged<VesselStateRow>> LogReader::vesselStates(std::int64_t after_seq, std::int64_t limit) {
  return readRows<VesselStateRow>(
      db_, "vessel_state", "vessel_id, x_m, y_m, heading_rad, surge_mps, sway_mps, yaw_rate_radps, status", after_seq,
      limit, [](const Statement& s, VesselStateRow& r) {
        r.sim_time_ns = s.integer(2);
        r.tick = unsignedOf(s.integer(3));
        r.vessel_id = narrow<std::uint16_t>(s.integer(4));
        r.x_m = s.real(5);
        r.y_m = s.real(6);
        r.heading_rad = s.real(7);
        r.surge_mps = s.real(8);
        r.sway_mps = s.real(9);
        r.yaw_rate_radps = s.real(10);
        r.status = narrow<int>(s.integer(11));
      });
}

std::vector<Logged<TargetStateRow>> LogReader::targetStates(std::int64_t after_seq, std::int64_t limit) {
  return readRows<TargetStateRow>(
      db_, "target_state", "x_m, y_m, heading_rad, surge_mps, sway_mps, yaw_rate_radps, behaviour, evading", after_seq,
      limit, [](const Statement& s, TargetStateRow& r) {
        r.sim_time_ns = s.integer(2);
        r.tick = unsignedOf(s.integer(3));
        r.x_m = s.real(4);
        r.y_m = s.real(5);
        r.heading_rad = s.real(6);
        r.surge_mps = s.real(7);
        r.sway_mps = s.real(8);
        r.yaw_rate_radps = s.real(9);
        r.behaviour = narrow<int>(s.integer(10));
        r.evading = s.integer(11) != 0;
      });
}

std::vector<Logged<RunStatusRow>> LogReader::runStatuses(std::int64_t after_seq, std::int64_t limit) {
  return readRows<RunStatusRow>(
      db_, "run_status",
      "outcome, capture_time_s, collisions, active_vessels, lost_vessels, rejected_commands, "
      "min_vessel_target_distance_m, finished",
      after_seq, limit, [](const Statement& s, RunStatusRow& r) {
        r.sim_time_ns = s.integer(2);
        r.tick = unsignedOf(s.integer(3));
        r.outcome = narrow<int>(s.integer(4));
        r.capture_time_s = s.real(5);
        r.collisions = narrow<std::uint32_t>(s.integer(6));
        r.active_vessels = narrow<std::uint16_t>(s.integer(7));
        r.lost_vessels = narrow<std::uint16_t>(s.integer(8));
        r.rejected_commands = narrow<std::uint32_t>(s.integer(9));
        r.min_vessel_target_distance_m = s.real(10);
        r.finished = s.integer(11) != 0;
      });
}

std::vector<Logged<VesselCommandRow>> LogReader::vesselCommands(std::int64_t after_seq, std::int64_t limit) {
  return readRows<VesselCommandRow>(db_, "vessel_command", "vessel_id, mode, surge_mps, yaw_rate_radps, heading_rad",
                                    after_seq, limit, [](const Statement& s, VesselCommandRow& r) {
                                      r.tick = unsignedOf(s.integer(3));
                                      r.vessel_id = narrow<std::uint16_t>(s.integer(4));
                                      r.mode = narrow<int>(s.integer(5));
                                      r.surge_mps = s.real(6);
                                      r.yaw_rate_radps = s.real(7);
                                      r.heading_rad = s.real(8);
                                    });
}

std::vector<Logged<PlannedPathRow>> LogReader::plannedPaths(std::int64_t after_seq, std::int64_t limit) {
  auto paths = readRows<PlannedPathRow>(db_, "planned_path", "vessel_id, assignment_epoch, status, length_m", after_seq,
                                        limit, [](const Statement& s, PlannedPathRow& r) {
                                          r.tick = unsignedOf(s.integer(3));
                                          r.vessel_id = narrow<std::uint16_t>(s.integer(4));
                                          r.assignment_epoch = narrow<std::uint32_t>(s.integer(5));
                                          r.status = narrow<int>(s.integer(6));
                                          r.length_m = s.real(7);
                                        });
  if (paths.empty()) return paths;
  // One query for the points of every path read, in order; matched by path_seq.
  Statement points(db_, "SELECT path_seq, x_m, y_m FROM planned_path_point WHERE path_seq BETWEEN ? AND ? "
                        "ORDER BY path_seq, point_index");
  points.bind(1, paths.front().seq).bind(2, paths.back().seq);
  std::size_t at = 0;
  while (points.step()) {
    const std::int64_t path_seq = points.integer(0);
    while (at < paths.size() && paths[at].seq < path_seq) ++at;
    if (at == paths.size()) break;
    if (paths[at].seq == path_seq) paths[at].row.waypoints.push_back({points.real(1), points.real(2)});
  }
  return paths;
}

std::vector<Logged<AssignmentRow>> LogReader::assignments(std::int64_t after_seq, std::int64_t limit) {
  return readRows<AssignmentRow>(
      db_, "assignment",
      "vessel_id, epoch, phase, slot, point_x_m, point_y_m, point_vx_mps, point_vy_mps, arrival_speed_mps", after_seq,
      limit, [](const Statement& s, AssignmentRow& r) {
        r.tick = unsignedOf(s.integer(3));
        r.vessel_id = narrow<std::uint16_t>(s.integer(4));
        r.epoch = narrow<std::uint32_t>(s.integer(5));
        r.phase = narrow<int>(s.integer(6));
        r.slot = narrow<std::uint16_t>(s.integer(7));
        r.point_x_m = s.real(8);
        r.point_y_m = s.real(9);
        r.point_vx_mps = s.real(10);
        r.point_vy_mps = s.real(11);
        r.arrival_speed_mps = s.real(12);
      });
}

std::vector<Logged<HuntStatusRow>> LogReader::huntStatuses(std::int64_t after_seq, std::int64_t limit) {
  return readRows<HuntStatusRow>(
      db_, "hunt_status",
      "phase, epoch, strategy, formation_radius_m, formation_centre_x_m, formation_centre_y_m, assigned_vessels",
      after_seq, limit, [](const Statement& s, HuntStatusRow& r) {
        r.tick = unsignedOf(s.integer(3));
        r.phase = narrow<int>(s.integer(4));
        r.epoch = narrow<std::uint32_t>(s.integer(5));
        r.strategy = s.text(6);
        r.formation_radius_m = s.real(7);
        r.formation_centre_x_m = s.real(8);
        r.formation_centre_y_m = s.real(9);
        r.assigned_vessels = narrow<std::uint16_t>(s.integer(10));
      });
}

std::vector<ShapeRow> LogReader::shapes(std::int64_t map_seq, const std::string& list) {
  std::vector<ShapeRow> shapes;
  Statement s(db_, "SELECT name, is_circle, centre_x_m, centre_y_m, radius_m, inflation_m FROM obstacle "
                   "WHERE map_seq = ? AND list = ? ORDER BY obstacle_index");
  s.bind(1, map_seq).bind(2, list);
  while (s.step()) {
    ShapeRow shape;
    shape.name = s.text(0);
    shape.is_circle = s.integer(1) != 0;
    shape.centre = {s.real(2), s.real(3)};
    shape.radius_m = s.real(4);
    shape.inflation_m = s.real(5);
    shapes.push_back(std::move(shape));
  }
  Statement v(db_, "SELECT obstacle_index, x_m, y_m FROM obstacle_vertex WHERE map_seq = ? AND list = ? "
                   "ORDER BY obstacle_index, vertex_index");
  v.bind(1, map_seq).bind(2, list);
  while (v.step()) {
    const auto index = static_cast<std::size_t>(v.integer(0));
    if (index >= shapes.size()) {
      throw RecordError(db_.path() + ": obstacle_vertex names obstacle " + std::to_string(index) + " of list '" +
                        list + "', which has only " + std::to_string(shapes.size()) + " obstacle(s)");
    }
    shapes[index].vertices.push_back({v.real(1), v.real(2)});
  }
  return shapes;
}

std::optional<Logged<ObstacleMapRow>> LogReader::obstacleMap() {
  Statement s(db_, "SELECT seq, recv_wall_ns, sim_time_ns, scenario_name, bounds_min_x_m, bounds_min_y_m, "
                   "bounds_max_x_m, bounds_max_y_m, expansion_coefficient, safety_margin_m FROM obstacle_map "
                   "ORDER BY seq DESC LIMIT 1");
  if (!s.step()) return std::nullopt;
  Logged<ObstacleMapRow> map;
  map.seq = s.integer(0);
  map.recv_wall_ns = s.integer(1);
  map.sim_time_ns = s.maybeInteger(2);
  map.row.scenario_name = s.text(3);
  map.row.bounds_min = {s.real(4), s.real(5)};
  map.row.bounds_max = {s.real(6), s.real(7)};
  map.row.expansion_coefficient = s.real(8);
  map.row.safety_margin_m = s.real(9);
  map.row.true_obstacles = shapes(map.seq, "true");
  map.row.planning_obstacles = shapes(map.seq, "planning");
  return map;
}

}  // namespace usv::record
