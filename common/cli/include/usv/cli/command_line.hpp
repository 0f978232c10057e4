#pragma once
// A small strict command-line parser shared by every binary: declared flags only, each
// with a help line; --help prints them; a malformed or unknown flag is an error naming it.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace usv::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  CommandLine(std::string program, std::string summary);

  /// A flag that takes a value (`--name VALUE` or `--name=VALUE`).
  CommandLine& option(const std::string& name, const std::string& value_name, const std::string& help,
                      std::optional<std::string> default_value = std::nullopt);
  /// A flag without a value.
  CommandLine& flag(const std::string& name, const std::string& help);
  /// Extra text after the flag list (topics read and written, examples).
  CommandLine& epilogue(const std::string& text);

  /// Parses args (args[0] is the program name). Returns false when --help was given and
  /// the help text has been printed. Throws UsageError.
  bool parse(const std::vector<std::string>& args);

  bool has(const std::string& name) const;
  std::string text(const std::string& name) const;  // throws UsageError when missing
  std::optional<std::string> maybeText(const std::string& name) const;
  long integer(const std::string& name, long min, long max) const;
  double number(const std::string& name, double min, double max) const;
  std::string help() const;

 private:
  struct Spec {
    std::string value_name;
    std::string help;
    std::optional<std::string> default_value;
    bool takes_value = true;
  };
  std::string program_;
  std::string summary_;
  std::string epilogue_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
};

std::vector<std::string> toArgs(int argc, char** argv);

}  // namespace usv::cli
