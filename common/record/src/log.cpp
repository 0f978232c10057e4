#include "usv/record/log.hpp"

#include <chrono>
#include <thread>
#include <type_traits>

#include "row_columns.hpp"
#include "usv/record/enum_names.hpp"

namespace usv::record {
namespace {

// Columns every topic table starts with. seq is shared by all tables (order of receipt).
constexpr const char* kStampColumns =
    "seq INTEGER PRIMARY KEY, recv_wall_ns INTEGER NOT NULL, sim_time_ns INTEGER, tick INTEGER NOT NULL";

constexpr const char* kSchemaHead = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE topics (topic TEXT PRIMARY KEY, table_name TEXT NOT NULL, idl_type TEXT NOT NULL,
                     samples INTEGER NOT NULL DEFAULT 0);
CREATE TABLE enum_names (enum TEXT NOT NULL, value INTEGER NOT NULL, name TEXT NOT NULL,
                         PRIMARY KEY (enum, value));
)sql";

// The child tables of the lists: a path's points, a map's obstacles and their vertices.
std::string childTableSql(const char* table, const std::string& key_columns, const std::string& value_columns,
                          const std::string& primary_key) {
  return std::string("CREATE TABLE ") + table + " (" + key_columns + ", " + value_columns + ", PRIMARY KEY (" +
         primary_key + ")) WITHOUT ROWID;\n";
}

std::string plannedPathPointSql() {
  return childTableSql("planned_path_point",
                       "path_seq INTEGER NOT NULL REFERENCES planned_path (seq), point_index INTEGER NOT NULL",
                       columns::definitions<PointRow>(), "path_seq, point_index");
}

// obstacle_map has no tick: the map is sent once, at start-up.
std::string obstacleMapSql() {
  return "CREATE TABLE obstacle_map (seq INTEGER PRIMARY KEY, recv_wall_ns INTEGER NOT NULL, sim_time_ns INTEGER, " +
         columns::definitions<ObstacleMapRow>() + ");\n" +
         childTableSql("obstacle",
                       "map_seq INTEGER NOT NULL REFERENCES obstacle_map (seq), list TEXT NOT NULL, "
                       "obstacle_index INTEGER NOT NULL",
                       columns::definitions<ShapeRow>(), "map_seq, list, obstacle_index") +
         childTableSql("obstacle_vertex",
                       "map_seq INTEGER NOT NULL, list TEXT NOT NULL, obstacle_index INTEGER NOT NULL, "
                       "vertex_index INTEGER NOT NULL",
                       columns::definitions<PointRow>(), "map_seq, list, obstacle_index, vertex_index");
}

// planned_path ends with the number of its points (the points are in planned_path_point).
constexpr const char* kWaypointCountColumn = "waypoint_count INTEGER NOT NULL";

// A topic table: the stamps, then the row's columns (row_columns.hpp), indexed by sim time.
template <class Row>
std::string topicTableSql(const std::string& table, const std::string& extra_column = "") {
  return "CREATE TABLE " + table + " (" + kStampColumns + ", " + columns::definitions<Row>() +
         (extra_column.empty() ? "" : ", " + extra_column) + ");\nCREATE INDEX " + table + "_sim_time ON " + table +
         " (sim_time_ns);\n";
}

/// INSERT INTO table VALUES (?, ..., ?) with `parameters` parameters.
std::string insertSql(const std::string& table, std::size_t parameters) {
  std::string sql = "INSERT INTO " + table + " VALUES (?";
  for (std::size_t i = 1; i < parameters; ++i) sql += ", ?";
  return sql + ")";
}

/// The same for a topic table: the four stamps, the row's columns and `extra` more.
template <class Row>
std::string topicInsertSql(const std::string& table, std::size_t extra = 0) {
  return insertSql(table, 4 + columns::of<Row>().size() + extra);
}

struct TopicEntry {
  const char* topic;
  const char* table;
  const char* idl_type;
};

constexpr TopicEntry kTopics[] = {
    {"usv/vessel_state", "vessel_state", "usv::msg::VesselState"},
    {"usv/target_state", "target_state", "usv::msg::TargetState"},
    {"usv/obstacle_map", "obstacle_map", "usv::msg::ObstacleMap"},
    {"usv/run_status", "run_status", "usv::msg::RunStatus"},
    {"usv/vessel_command", "vessel_command", "usv::msg::VesselCommand"},
    {"usv/planned_path", "planned_path", "usv::msg::PlannedPath"},
    {"usv/assignment", "assignment", "usv::msg::Assignment"},
    {"usv/hunt_status", "hunt_status", "usv::msg::HuntStatus"},
    {"usv/vessel_report", "vessel_report", "usv::msg::VesselReport"},
};

std::string schemaSql() {
  return std::string(kSchemaHead) + topicTableSql<VesselStateRow>("vessel_state") +
         "CREATE INDEX vessel_state_vessel ON vessel_state (vessel_id, tick);\n" +
         topicTableSql<TargetStateRow>("target_state") + topicTableSql<RunStatusRow>("run_status") +
         topicTableSql<VesselCommandRow>("vessel_command") +
         topicTableSql<PlannedPathRow>("planned_path", kWaypointCountColumn) + plannedPathPointSql() +
         topicTableSql<AssignmentRow>("assignment") + topicTableSql<HuntStatusRow>("hunt_status") +
         topicTableSql<VesselReportRow>("vessel_report") + obstacleMapSql();
}

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t asInt(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// Vessel states, target states and run statuses carry their sim time; other rows get it
// from their tick.
template <class Row, class = void>
struct HasOwnSimTime : std::false_type {};
template <class Row>
struct HasOwnSimTime<Row, std::void_t<decltype(Row::sim_time_ns)>> : std::true_type {};

}  // namespace

std::vector<std::string> topicTables() {
  std::vector<std::string> tables;
  for (const TopicEntry& t : kTopics) tables.emplace_back(t.table);
  return tables;
}

std::vector<std::string> allTables() {
  return {"meta",        "topics",         "enum_names",   "vessel_state",       "target_state",
          "run_status",  "vessel_command", "planned_path", "planned_path_point", "assignment",
          "hunt_status", "obstacle_map",   "obstacle",     "obstacle_vertex",    "vessel_report"};
}

// ---- writer ---------------------------------------------------------------------------

struct LogWriter::Statements {
  explicit Statements(Database& db)
      : meta(db, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)"),
        vessel_state(db, topicInsertSql<VesselStateRow>("vessel_state")),
        target_state(db, topicInsertSql<TargetStateRow>("target_state")),
        run_status(db, topicInsertSql<RunStatusRow>("run_status")),
        vessel_command(db, topicInsertSql<VesselCommandRow>("vessel_command")),
        planned_path(db, topicInsertSql<PlannedPathRow>("planned_path", 1)),
        planned_path_point(db, insertSql("planned_path_point", 2 + columns::of<PointRow>().size())),
        assignment(db, topicInsertSql<AssignmentRow>("assignment")),
        hunt_status(db, topicInsertSql<HuntStatusRow>("hunt_status")),
        obstacle_map(db, insertSql("obstacle_map", 3 + columns::of<ObstacleMapRow>().size())),
        obstacle(db, insertSql("obstacle", 3 + columns::of<ShapeRow>().size())),
        obstacle_vertex(db, insertSql("obstacle_vertex", 4 + columns::of<PointRow>().size())),
        vessel_report(db, topicInsertSql<VesselReportRow>("vessel_report")) {}
  Statement meta, vessel_state, target_state, run_status, vessel_command, planned_path, planned_path_point, assignment,
      hunt_status, obstacle_map, obstacle, obstacle_vertex;
  Statement vessel_report;
};

LogWriter::LogWriter(const std::string& path) : db_(path, Database::Mode::kCreate) {
  // WAL: a viewer may read while the recorder writes; NORMAL sync: a crash of the machine
  // may lose the last batches, never corrupt the file.
  db_.execute("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  {
    Transaction t(db_);
    db_.execute(schemaSql());
    Statement topic(db_, "INSERT INTO topics (topic, table_name, idl_type) VALUES (?, ?, ?)");
    for (const TopicEntry& e : kTopics)
      topic.bind(1, std::string(e.topic)).bind(2, std::string(e.table)).bind(3, std::string(e.idl_type)).run();
    Statement name(db_, "INSERT INTO enum_names VALUES (?, ?, ?)");
    for (const IdlEnum& e : kIdlEnums) {
      for (std::size_t i = 0; i < e.values.size(); ++i) {
        name.bind(1, std::string(e.name)).bind(2, static_cast<std::int64_t>(i)).bind(3, std::string(e.values[i])).run();
      }
    }
    t.commit();
  }
  statements_ = std::make_unique<Statements>(db_);
  setMeta("schema_version", std::to_string(kSchemaVersion));
  setMeta("created_wall_ns", std::to_string(wallNowNs()));
  commit();  // a reader opening the log from now on finds it a run log
}

LogWriter::~LogWriter() {
  try {
    if (!finished_) commit();
  } catch (const RecordError&) {
    // The destructor must not throw; what was committed before stays readable.
  }
}

void LogWriter::begin() {
  if (in_transaction_) return;
  db_.execute("BEGIN");
  in_transaction_ = true;
}

void LogWriter::commit() {
  if (!in_transaction_) return;
  db_.execute("COMMIT");
  in_transaction_ = false;
  rows_written_ += pending_;
  pending_ = 0;
}

void LogWriter::setMeta(const std::string& key, const std::string& value) {
  begin();
  statements_->meta.bind(1, key).bind(2, value).run();
}

void LogWriter::counted(const char* table) {
  ++samples_[table];
  ++pending_;
}

void LogWriter::learnStep(std::int64_t sim_time_ns, std::uint64_t tick) {
  if (step_ns_ || tick == 0 || sim_time_ns <= 0) return;
  step_ns_ = sim_time_ns / static_cast<std::int64_t>(tick);
  setMeta("step_ns", std::to_string(*step_ns_));
}

std::optional<std::int64_t> LogWriter::simTimeOf(std::uint64_t tick) const {
  if (tick == 0) return 0;
  if (!step_ns_) return std::nullopt;
  return asInt(tick) * *step_ns_;
}

template <class Row>
int LogWriter::addTopicRow(Statement& statement, const char* table, const Row& r, std::int64_t recv_wall_ns,
                           bool more_to_bind) {
  begin();
  std::optional<std::int64_t> sim_time_ns;
  if constexpr (HasOwnSimTime<Row>::value) {
    learnStep(r.sim_time_ns, r.tick);
    sim_time_ns = r.sim_time_ns;
  } else {
    sim_time_ns = simTimeOf(r.tick);
  }
  statement.bind(1, nextSeq()).bind(2, recv_wall_ns).bind(3, sim_time_ns).bind(4, asInt(r.tick));
  const int next = columns::bind(statement, 5, r);
  if (!more_to_bind) statement.run();
  counted(table);
  return next;
}

void LogWriter::add(const VesselStateRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->vessel_state, "vessel_state", r, recv_wall_ns);
}

void LogWriter::add(const TargetStateRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->target_state, "target_state", r, recv_wall_ns);
}

void LogWriter::add(const RunStatusRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->run_status, "run_status", r, recv_wall_ns);
}

void LogWriter::add(const VesselCommandRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->vessel_command, "vessel_command", r, recv_wall_ns);
}

void LogWriter::add(const PlannedPathRow& r, std::int64_t recv_wall_ns) {
  Statement& path = statements_->planned_path;
  const int waypoint_count_at = addTopicRow(path, "planned_path", r, recv_wall_ns, true);
  path.bind(waypoint_count_at, static_cast<std::int64_t>(r.waypoints.size())).run();
  const std::int64_t path_seq = seq_;  // the one the path row just took
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
    statements_->planned_path_point.bind(1, path_seq)
        .bind(2, static_cast<std::int64_t>(i))
        .bind(3, r.waypoints[i].x_m)
        .bind(4, r.waypoints[i].y_m)
        .run();
  }
}

void LogWriter::add(const AssignmentRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->assignment, "assignment", r, recv_wall_ns);
}

void LogWriter::add(const HuntStatusRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->hunt_status, "hunt_status", r, recv_wall_ns);
}

void LogWriter::add(const ObstacleMapRow& r, std::int64_t recv_wall_ns) {
  begin();
  const std::int64_t seq = nextSeq();
  Statement& map = statements_->obstacle_map;
  map.bind(1, seq).bind(2, recv_wall_ns).bind(3, std::int64_t{0});
  columns::bind(map, 4, r);
  map.run();
  auto shapes = [&](const std::vector<ShapeRow>& list, const std::string& list_name) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ShapeRow& s = list[i];
      const auto index = static_cast<std::int64_t>(i);
      Statement& obstacle = statements_->obstacle;
      obstacle.bind(1, seq).bind(2, list_name).bind(3, index);
      columns::bind(obstacle, 4, s);
      obstacle.run();
      for (std::size_t v = 0; v < s.vertices.size(); ++v) {
        statements_->obstacle_vertex.bind(1, seq)
            .bind(2, list_name)
            .bind(3, index)
            .bind(4, static_cast<std::int64_t>(v))
            .bind(5, s.vertices[v].x_m)
            .bind(6, s.vertices[v].y_m)
            .run();
      }
    }
  };
  shapes(r.true_obstacles, "true");
  shapes(r.planning_obstacles, "planning");
  counted("obstacle_map");
}

void LogWriter::add(const VesselReportRow& r, std::int64_t recv_wall_ns) {
  addTopicRow(statements_->vessel_report, "vessel_report", r, recv_wall_ns);
}

void LogWriter::finish() {
  if (finished_) return;
  begin();
  if (step_ns_) {
    for (const char* table : {"vessel_command", "planned_path", "assignment", "hunt_status", "vessel_report"}) {
      db_.execute(std::string("UPDATE ") + table + " SET sim_time_ns = tick * " + std::to_string(*step_ns_) +
                  " WHERE sim_time_ns IS NULL");
    }
  }
  Statement count(db_, "UPDATE topics SET samples = ? WHERE table_name = ?");
  for (const auto& [table, samples] : samples_) count.bind(1, static_cast<std::int64_t>(samples)).bind(2, table).run();
  setMeta("finished_wall_ns", std::to_string(wallNowNs()));
  commit();
  statements_.reset();
  finished_ = true;
  // A finished log is best one self-contained file that any SQLite reader opens, even
  // read-only. That needs every reader gone (a viewer closes the log once it has seen
  // finished_wall_ns); if one stays, the log stays in WAL mode, which is just as valid.
  for (int attempt = 0; attempt < 20; ++attempt) {
    try {
      Statement mode(db_, "PRAGMA journal_mode = DELETE");
      if (mode.step() && mode.text(0) == "delete") return;
    } catch (const RecordError&) {
      // Locked by a reader: try again shortly.
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  db_.execute("PRAGMA wal_checkpoint(TRUNCATE)");
}

}  // namespace usv::record
