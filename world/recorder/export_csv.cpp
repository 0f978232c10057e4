// usv_record_csv: exports a run log (run.db) to CSV, one file per table.
#include <iostream>
#include <sstream>

#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/record/csv_export.hpp"

namespace usv {
namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

int runExport(int argc, char** argv) {
  return cli::runProcess("usv_record_csv", [&] {
    cli::CommandLine cli("usv_record_csv",
                         "Exports a run log written by usv_recorder to CSV: <out>/<table>.csv for every table\n"
                         "(header of column names; schema in docs/recording.md).");
    cli.option("db", "FILE", "the run log, e.g. runs/<run>/run.db")
        .option("out", "DIR", "folder for the CSV files (created)")
        .option("tables", "LIST", "comma-separated tables to export (default: all)")
        .flag("list", "print the tables of the schema and exit");
    if (!cli.parse(cli::toArgs(argc, argv))) return 0;
    if (cli.has("list")) {
      for (const std::string& t : record::allTables()) std::cout << t << "\n";
      return 0;
    }
    record::LogReader log(cli.text("db"));
    const std::vector<std::string> tables = splitList(cli.maybeText("tables").value_or(""));
    for (const std::string& file : record::exportCsv(log, cli.text("out"), tables)) std::cout << file << "\n";
    return 0;
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runExport(argc, argv); }
