#include "usv/record/csv_export.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>

namespace usv::record {
namespace {

std::string realText(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

void writeTableCsv(LogReader& log, const std::string& table, std::ostream& out) {
  const std::vector<std::string> known = allTables();
  // The name goes into SQL text: only the schema's own tables are allowed.
  if (std::find(known.begin(), known.end(), table) == known.end()) {
    throw RecordError(log.path() + ": no table '" + table + "' in a run log");
  }
  Statement s(log.database(), "SELECT * FROM " + table);
  const int columns = s.columnCount();
  for (int c = 0; c < columns; ++c) out << (c ? "," : "") << s.columnName(c);
  out << "\n";
  while (s.step()) {
    for (int c = 0; c < columns; ++c) {
      if (c) out << ",";
      if (s.isNull(c)) continue;
      if (s.isInteger(c))
        out << s.integer(c);
      else if (s.isReal(c))
        out << realText(s.real(c));
      else
        out << csvField(s.text(c));
    }
    out << "\n";
  }
}

std::vector<std::string> exportCsv(LogReader& log, const std::string& out_dir, const std::vector<std::string>& tables) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw RecordError(out_dir + ": cannot create the folder: " + error.message());
  std::vector<std::string> written;
  for (const std::string& table : tables.empty() ? allTables() : tables) {
    const std::string path = (std::filesystem::path(out_dir) / (table + ".csv")).string();
    std::ofstream out(path, std::ios::trunc);
    if (!out) throw RecordError(path + ": cannot write");
    log.snapshot([&](LogReader& reader) { writeTableCsv(reader, table, out); });
    out.close();
    if (!out) throw RecordError(path + ": write failed");
    written.push_back(path);
  }
  return written;
}

}  // namespace usv::record
