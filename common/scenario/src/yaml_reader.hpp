#pragma once
// Strict reading of a YAML mapping: every key must be read (unknown keys are errors),
// required keys must be present, numbers must be finite and in range. Errors name the
// file, the line, the key path and the allowed range. yaml-cpp stays inside .cpp files.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "usv/geometry/vec2.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::scenario::detail {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range atLeast(double v) { return {v, std::numeric_limits<double>::infinity(), true, true}; }
  static Range above(double v) { return {v, std::numeric_limits<double>::infinity(), false, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;
};

class MapReader {
 public:
  MapReader(YAML::Node node, std::string origin, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key, Range range) const;
  double number(const std::string& key, Range range, double fallback) const;
  std::uint64_t unsignedInteger(const std::string& key, std::uint64_t max, std::uint64_t fallback) const;
  std::uint64_t unsignedInteger(const std::string& key, std::uint64_t max) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// One of `allowed`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  geom::Vec2 point(const std::string& key) const;
  std::vector<geom::Vec2> points(const std::string& key, std::size_t min_count) const;
  MapReader map(const std::string& key) const;
  /// A missing key reads as an empty mapping (every field then takes its default).
  MapReader optionalMap(const std::string& key) const;
  /// Calls visit(reader, index) for each element, each element a mapping.
  void forEach(const std::string& key, bool required,
               const std::function<void(const MapReader&, std::size_t)>& visit) const;

  /// Throws for any key of this mapping that was never read.
  void rejectUnknownKeys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  std::string keyPath(const std::string& key) const;
  const std::string& origin() const { return origin_; }

 private:
  YAML::Node required(const std::string& key) const;
  std::string where(const YAML::Node& node) const;

  YAML::Node node_;
  std::string origin_;
  std::string path_;
  mutable std::set<std::string> read_keys_;
};

geom::Vec2 parsePoint(const YAML::Node& node, const MapReader& owner, const std::string& key);

}  // namespace usv::scenario::detail
