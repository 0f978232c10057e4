#include "usv/cli/command_line.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace usv::cli {

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {
  flag("help", "print this help and exit");
}

CommandLine& CommandLine::option(const std::string& name, const std::string& value_name, const std::string& help,
                                 std::optional<std::string> default_value) {
  specs_[name] = {value_name, help, std::move(default_value), true};
  order_.push_back(name);
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name, const std::string& help) {
  specs_[name] = {"", help, std::nullopt, false};
  order_.push_back(name);
  return *this;
}

CommandLine& CommandLine::epilogue(const std::string& text) {
  epilogue_ = text;
  return *this;
}

bool CommandLine::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0) throw UsageError(program_ + ": unexpected argument '" + arg + "' (see --help)");
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const auto spec = specs_.find(name);
    if (spec == specs_.end()) throw UsageError(program_ + ": unknown flag --" + name + " (see --help)");
    if (!spec->second.takes_value) {
      if (inline_value) throw UsageError(program_ + ": --" + name + " takes no value");
      values_[name] = "1";
      continue;
    }
    if (inline_value) {
      values_[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      values_[name] = args[++i];
    } else {
      throw UsageError(program_ + ": --" + name + " needs a value " + spec->second.value_name);
    }
  }
  if (has("help")) {
    std::cout << help();
    return false;
  }
  return true;
}

bool CommandLine::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> CommandLine::maybeText(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second;
  if (const auto spec = specs_.find(name); spec != specs_.end()) return spec->second.default_value;
  return std::nullopt;
}

std::string CommandLine::text(const std::string& name) const {
  const auto value = maybeText(name);
  if (!value) throw UsageError(program_ + ": --" + name + " is required (see --help)");
  return *value;
}

long CommandLine::integer(const std::string& name, long min, long max) const {
  const std::string s = text(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || v < min || v > max) {
    throw UsageError(program_ + ": --" + name + " must be a whole number in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + s + "'");
  }
  return v;
}

double CommandLine::number(const std::string& name, double min, double max) const {
  const std::string s = text(name);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v) || v < min || v > max) {
    std::ostringstream out;
    out << program_ << ": --" << name << " must be a number in [" << min << ", " << max << "], got '" << s << "'";
    throw UsageError(out.str());
  }
  return v;
}

std::string CommandLine::help() const {
  std::ostringstream out;
  out << "usage: " << program_ << " [flags]\n\n" << summary_ << "\n\nflags:\n";
  for (const std::string& name : order_) {
    const Spec& spec = specs_.at(name);
    std::string left = "  --" + name + (spec.takes_value ? " " + spec.value_name : "");
    out << left;
    out << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ') << spec.help;
    if (spec.default_value) out << " (default: " << *spec.default_value << ")";
    out << "\n";
  }
  if (!epilogue_.empty()) out << "\n" << epilogue_;
  if (!epilogue_.empty() && epilogue_.back() != '\n') out << "\n";
  return out.str();
}

std::vector<std::string> toArgs(int argc, char** argv) { return std::vector<std::string>(argv, argv + argc); }

}  // namespace usv::cli
