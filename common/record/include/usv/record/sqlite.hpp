#pragma once
// A thin RAII layer over the SQLite C API: a connection, prepared statements, and errors
// that name the database file and the statement that failed.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace usv::record {

/// Any failure of the run log: cannot open, not a run log, wrong schema, SQL error. The
/// message names the file and what was being done.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Statement;

class Database {
 public:
  enum class Mode { kCreate, kReadOnly };

  /// kCreate: creates the file (it must not exist yet). kReadOnly: opens an existing file
  /// without ever writing to it. Throws RecordError naming the path.
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements without results. Throws RecordError.
  void execute(const std::string& sql);
  /// True when a table of that name exists.
  bool hasTable(const std::string& name);
  const std::string& path() const { return path_; }
  sqlite3* native() { return db_; }

  /// "<path>: <what>: <sqlite message>", for error reports.
  std::string describeError(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are numbered from 1, as in SQLite.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);
  Statement& bind(int index, std::optional<std::int64_t> value);
  Statement& bindNull(int index);

  /// Steps once: true when a row is available, false when done. Throws RecordError.
  bool step();
  /// Steps to completion (for INSERT/UPDATE), then resets for the next use.
  void run();
  /// Clears bindings and rewinds, ready to bind again.
  void reset();

  // Columns are numbered from 0, as in SQLite.
  int columnCount() const;
  std::string columnName(int column) const;
  bool isNull(int column) const;
  /// True when the column holds an integer (not a real, text or null).
  bool isInteger(int column) const;
  bool isReal(int column) const;
  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::optional<std::int64_t> maybeInteger(int column) const;

 private:
  Database& db_;
  std::string sql_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN on construction, ROLLBACK on destruction unless commit() was called.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace usv::record
