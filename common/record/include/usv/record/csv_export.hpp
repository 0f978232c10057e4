#pragma once
// Export of a run log to CSV: one file per table, header row of column names, rows in
// table order; reals in the shortest form that reads back to the same double, NULL as an
// empty field, text quoted when it holds a comma, quote or line break.

#include <ostream>
#include <string>
#include <vector>

#include "usv/record/log.hpp"

namespace usv::record {

/// Writes the whole table to out. Throws RecordError for an unknown table.
void writeTableCsv(LogReader& log, const std::string& table, std::ostream& out);

/// Writes <out_dir>/<table>.csv for each table (every table of the schema when `tables`
/// is empty), creating out_dir. Returns the files written. Throws RecordError.
std::vector<std::string> exportCsv(LogReader& log, const std::string& out_dir,
                                   const std::vector<std::string>& tables = {});

}  // namespace usv::record
