#pragma once
// Strict reading of a YAML mapping: every key must be read (unknown keys are errors),
// required keys must be present, numbers must be finite and in range. Errors name the
// file, the line, the key path and the allowed range. yaml-cpp stays inside .cpp files.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "usv/geometry/vec2.hpp"
#include "usv/scenario/scenario.hpp"
#include "usv/settings/field_table.hpp"

namespace usv::scenario::detail {

using Range = settings::Range;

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
  /// A string of 1 .. max_bytes bytes (a bounded string of the IDL).
  std::string boundedText(const std::string& key, std::size_t max_bytes, const std::string& bound_name) const;
  std::string boundedText(const std::string& key, std::size_t max_bytes, const std::string& bound_name,
                          const std::string& fallback) const;
  /// One of `allowed`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  geom::Vec2 point(const std::string& key) const;
  /// A list of min_count .. max_count points; the count is checked before any point is read.
  std::vector<geom::Vec2> points(const std::string& key, std::size_t min_count,
                                 std::size_t max_count = std::numeric_limits<std::size_t>::max(),
                                 const std::string& bound_name = "") const;
  MapReader map(const std::string& key) const;
  /// A missing key reads as an empty mapping (every field then takes its default).
  MapReader optionalMap(const std::string& key) const;
  /// Calls visit(reader, index) for each element, each element a mapping. A list of
  /// more than max_count elements is refused before any element is read.
  void forEach(const std::string& key, bool required, std::size_t max_count, const std::string& bound_name,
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

/// A point [x_m, y_m], each coordinate finite and within +-limits::kMaxCoordinate_m.
geom::Vec2 parsePoint(const YAML::Node& node, const MapReader& owner, const std::string& key);

/// Throws for a mapping anywhere in the document that holds one key twice (yaml-cpp keeps
/// both pairs and node[key] answers the first, so the second would be silently ignored),
/// and for a key that is not a plain scalar. The message names both lines.
void rejectDuplicateKeys(const YAML::Node& root, const std::string& origin);

}  // namespace usv::scenario::detail
