#include <cstring>

#include "row_columns.hpp"
#include "usv/record/log.hpp"

namespace usv::record {
namespace {

// Reads the rows of `table` after `after_seq`: the stamp columns, then the row's columns
// (row_columns.hpp). A row with a sim_time_ns field of its own gets the stamp's.
template <class Row>
std::vector<Logged<Row>> readRows(Database& db, const std::string& table, std::int64_t after_seq, std::int64_t limit) {
  Statement s(db, "SELECT seq, recv_wall_ns, sim_time_ns, tick, " + columns::names<Row>() + " FROM " + table +
                      " WHERE seq > ? ORDER BY seq LIMIT ?");
  s.bind(1, after_seq).bind(2, limit);
  std::vector<Logged<Row>> rows;
  while (s.step()) {
    Logged<Row> r;
    r.seq = s.integer(0);
    r.recv_wall_ns = s.integer(1);
    r.sim_time_ns = s.maybeInteger(2);
    visitFields(r.row, [&](const char* name, auto& v) {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_integral_v<T>) {
        if (std::strcmp(name, "sim_time_ns") == 0) v = static_cast<T>(s.integer(2));
        if (std::strcmp(name, "tick") == 0) v = static_cast<T>(s.integer(3));
      }
    });
    columns::decode(s, 4, r.row);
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
  return readRows<VesselStateRow>(db_, "vessel_state", after_seq, limit);
}

std::vector<Logged<TargetStateRow>> LogReader::targetStates(std::int64_t after_seq, std::int64_t limit) {
  return readRows<TargetStateRow>(db_, "target_state", after_seq, limit);
}

std::vector<Logged<RunStatusRow>> LogReader::runStatuses(std::int64_t after_seq, std::int64_t limit) {
  return readRows<RunStatusRow>(db_, "run_status", after_seq, limit);
}

std::vector<Logged<VesselCommandRow>> LogReader::vesselCommands(std::int64_t after_seq, std::int64_t limit) {
  return readRows<VesselCommandRow>(db_, "vessel_command", after_seq, limit);
}

std::vector<Logged<PlannedPathRow>> LogReader::plannedPaths(std::int64_t after_seq, std::int64_t limit) {
  auto paths = readRows<PlannedPathRow>(db_, "planned_path", after_seq, limit);
  if (paths.empty()) return paths;
  // One query for the points of every path read, in order; matched by path_seq.
  Statement points(db_,
                   "SELECT path_seq, x_m, y_m FROM planned_path_point WHERE path_seq BETWEEN ? AND ? "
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
  return readRows<AssignmentRow>(db_, "assignment", after_seq, limit);
}

std::vector<Logged<HuntStatusRow>> LogReader::huntStatuses(std::int64_t after_seq, std::int64_t limit) {
  return readRows<HuntStatusRow>(db_, "hunt_status", after_seq, limit);
}

std::vector<ShapeRow> LogReader::shapes(std::int64_t map_seq, const std::string& list) {
  std::vector<ShapeRow> shapes;
  Statement s(db_, "SELECT " + columns::names<ShapeRow>() +
                       " FROM obstacle WHERE map_seq = ? AND list = ? ORDER BY obstacle_index");
  s.bind(1, map_seq).bind(2, list);
  while (s.step()) {
    ShapeRow shape;
    columns::decode(s, 0, shape);
    shapes.push_back(std::move(shape));
  }
  Statement v(db_,
              "SELECT obstacle_index, x_m, y_m FROM obstacle_vertex WHERE map_seq = ? AND list = ? "
              "ORDER BY obstacle_index, vertex_index");
  v.bind(1, map_seq).bind(2, list);
  while (v.step()) {
    const auto index = static_cast<std::size_t>(v.integer(0));
    if (index >= shapes.size()) {
      throw RecordError(db_.path() + ": obstacle_vertex names obstacle " + std::to_string(index) + " of list '" + list +
                        "', which has only " + std::to_string(shapes.size()) + " obstacle(s)");
    }
    shapes[index].vertices.push_back({v.real(1), v.real(2)});
  }
  return shapes;
}

std::optional<Logged<ObstacleMapRow>> LogReader::obstacleMap() {
  Statement s(db_, "SELECT seq, recv_wall_ns, sim_time_ns, " + columns::names<ObstacleMapRow>() +
                       " FROM obstacle_map ORDER BY seq DESC LIMIT 1");
  if (!s.step()) return std::nullopt;
  Logged<ObstacleMapRow> map;
  map.seq = s.integer(0);
  map.recv_wall_ns = s.integer(1);
  map.sim_time_ns = s.maybeInteger(2);
  columns::decode(s, 3, map.row);
  map.row.true_obstacles = shapes(map.seq, "true");
  map.row.planning_obstacles = shapes(map.seq, "planning");
  return map;
}

}  // namespace usv::record
