#pragma once
// The run log: an SQLite database with one table per topic (typed columns, indexed by sim
// time), in the manner of rosbag2's sqlite storage but with readable rows instead of
// serialised blobs. LogWriter fills it during a run (batched transactions, WAL, so that a
// viewer can read it while it grows); LogReader reads it back, whole or incrementally.
// docs/recording.md is the schema's reference.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "usv/record/rows.hpp"
#include "usv/record/sqlite.hpp"

namespace usv::record {

/// Version of the schema written into meta.schema_version; a reader refuses others.
inline constexpr int kSchemaVersion = 1;
/// File name of the log in a run folder.
inline constexpr const char* kLogFileName = "run.db";

/// Topic tables in schema order (child tables planned_path_point, obstacle and
/// obstacle_vertex hang off planned_path and obstacle_map).
std::vector<std::string> topicTables();
/// Every table of the schema, parents before children, for export.
std::vector<std::string> allTables();

class LogWriter {
 public:
  /// Creates the log (the file must not exist) with the schema, in WAL mode.
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void setMeta(const std::string& key, const std::string& value);

  // Each add() buffers the row into the open transaction (opened on demand); recv_wall_ns
  // is the receive time. Rows without their own sim time get tick * step once the step is
  // known from a state row (sim_time_ns / tick), NULL until then (filled at finish()).
  void add(const VesselStateRow& row, std::int64_t recv_wall_ns);
  void add(const TargetStateRow& row, std::int64_t recv_wall_ns);
  void add(const RunStatusRow& row, std::int64_t recv_wall_ns);
  void add(const VesselCommandRow& row, std::int64_t recv_wall_ns);
  void add(const PlannedPathRow& row, std::int64_t recv_wall_ns);
  void add(const AssignmentRow& row, std::int64_t recv_wall_ns);
  void add(const HuntStatusRow& row, std::int64_t recv_wall_ns);
  void add(const ObstacleMapRow& row, std::int64_t recv_wall_ns);
  void add(const VesselReportRow& row, std::int64_t recv_wall_ns);

  /// Commits the open transaction, if any: readers see the rows from now on.
  void commit();
  /// Rows added but not yet committed.
  std::size_t pending() const { return pending_; }
  std::uint64_t rowsWritten() const { return rows_written_; }

  /// Commits, fills sim times still unknown, writes the per-topic sample counts and
  /// meta.finished_wall_ns, checkpoints and leaves the file as a plain (non-WAL) database.
  void finish();

 private:
  struct Statements;
  void begin();
  std::optional<std::int64_t> simTimeOf(std::uint64_t tick) const;
  void learnStep(std::int64_t sim_time_ns, std::uint64_t tick);
  std::int64_t nextSeq() { return ++seq_; }
  void counted(const char* table);
  /// Binds and inserts a topic row; returns the next free parameter of `statement`
  /// (planned_path binds its waypoint count there), run unless `more_to_bind`.
  template <class Row>
  int addTopicRow(Statement& statement, const char* table, const Row& row, std::int64_t recv_wall_ns,
                  bool more_to_bind = false);

  Database db_;
  std::unique_ptr<Statements> statements_;
  bool in_transaction_ = false;
  bool finished_ = false;
  std::size_t pending_ = 0;
  std::uint64_t rows_written_ = 0;
  std::int64_t seq_ = 0;
  std::optional<std::int64_t> step_ns_;
  std::map<std::string, std::uint64_t> samples_;
};

class LogReader {
 public:
  /// Opens a log read-only (it may be growing). Throws RecordError naming the file when
  /// it is not an SQLite database, not a run log, or of another schema version.
  explicit LogReader(const std::string& path);

  const std::string& path() const { return db_.path(); }
  std::map<std::string, std::string> meta();

  // Rows with seq > after_seq, in seq order, at most `limit`.
  std::vector<Logged<VesselStateRow>> vesselStates(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<TargetStateRow>> targetStates(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<RunStatusRow>> runStatuses(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<VesselCommandRow>> vesselCommands(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<PlannedPathRow>> plannedPaths(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<AssignmentRow>> assignments(std::int64_t after_seq = 0, std::int64_t limit = -1);
  std::vector<Logged<HuntStatusRow>> huntStatuses(std::int64_t after_seq = 0, std::int64_t limit = -1);
  /// The newest obstacle map, if one was recorded.
  std::optional<Logged<ObstacleMapRow>> obstacleMap();

  /// Runs `fn` inside one read transaction, so that every read in it sees the same
  /// snapshot of a growing log.
  template <class Fn>
  void snapshot(Fn&& fn) {
    db_.execute("BEGIN");
    try {
      fn(*this);
    } catch (...) {
      db_.execute("ROLLBACK");
      throw;
    }
    db_.execute("COMMIT");
  }

  Database& database() { return db_; }

 private:
  std::vector<ShapeRow> shapes(std::int64_t map_seq, const std::string& list);
  Database db_;
};

}  // namespace usv::record
