#include "yaml_reader.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "usv/scenario/limits.hpp"

namespace usv::scenario::detail {

MapReader::MapReader(YAML::Node node, std::string origin, std::string path)
    : node_(std::move(node)), origin_(std::move(origin)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ScenarioError(origin_ + where(node_) + ": '" + (path_.empty() ? "<top level>" : path_) +
                        "' must be a mapping of keys to values");
  }
}

std::string MapReader::where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return ":" + std::to_string(mark.line + 1);
}

std::string MapReader::keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void MapReader::fail(const std::string& key, const std::string& problem) const {
  std::string line;
  if (node_ && node_.IsMap() && node_[key])
    line = where(node_[key]);
  else if (node_)
    line = where(node_);
  throw ScenarioError(origin_ + line + ": key '" + keyPath(key) + "': " + problem);
}

bool MapReader::has(const std::string& key) const {
  read_keys_.insert(key);
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node MapReader::required(const std::string& key) const {
  if (!has(key)) fail(key, "is required but missing");
  return node_[key];
}

namespace {
double scalarNumber(const YAML::Node& node, const MapReader& owner, const std::string& key) {
  if (!node.IsScalar()) owner.fail(key, "must be a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    owner.fail(key, "'" + node.Scalar() + "' is not a number");
  }
  if (!std::isfinite(value)) owner.fail(key, "must be finite, got '" + node.Scalar() + "'");
  return value;
}
}  // namespace

double MapReader::number(const std::string& key, Range range) const {
  const double value = scalarNumber(required(key), *this, key);
  if (!range.contains(value)) {
    std::ostringstream out;
    out << value << " is out of range; allowed " << range.describe();
    fail(key, out.str());
  }
  return value;
}

double MapReader::number(const std::string& key, Range range, double fallback) const {
  return has(key) ? number(key, range) : fallback;
}

std::uint64_t MapReader::unsignedInteger(const std::string& key, std::uint64_t max) const {
  const YAML::Node node = required(key);
  if (!node.IsScalar()) fail(key, "must be a whole number");
  const std::string& s = node.Scalar();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
    fail(key, "'" + s + "' is not a whole number >= 0");
  }
  std::uint64_t value = 0;
  try {
    value = node.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "'" + s + "' is too large");
  }
  if (value > max) fail(key, s + " is out of range; allowed [0, " + std::to_string(max) + "]");
  return value;
}

std::uint64_t MapReader::unsignedInteger(const std::string& key, std::uint64_t max, std::uint64_t fallback) const {
  return has(key) ? unsignedInteger(key, max) : fallback;
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node node = node_[key];
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

std::string MapReader::text(const std::string& key) const {
  const YAML::Node node = required(key);
  if (!node.IsScalar()) fail(key, "must be a string");
  return node.Scalar();
}

std::string MapReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string MapReader::boundedText(const std::string& key, std::size_t max_bytes, const std::string& bound_name) const {
  const std::string value = text(key);
  if (value.empty() || value.size() > max_bytes) {
    fail(key, "is " + std::to_string(value.size()) + " bytes long; allowed 1 .. " + std::to_string(max_bytes) +
                  " bytes (" + bound_name + " in idl/usv.idl)");
  }
  return value;
}

std::string MapReader::boundedText(const std::string& key, std::size_t max_bytes, const std::string& bound_name,
                                   const std::string& fallback) const {
  return has(key) ? boundedText(key, max_bytes, bound_name) : fallback;
}

std::string MapReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                              const std::string& fallback) const {
  const std::string value = text(key, fallback);
  for (const std::string& a : allowed) {
    if (a == value) return value;
  }
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "'" + value + "' is not allowed; allowed: " + list);
}

geom::Vec2 parsePoint(const YAML::Node& node, const MapReader& owner, const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) owner.fail(key, "must be a point [x_m, y_m]");
  const geom::Vec2 p{scalarNumber(node[0], owner, key), scalarNumber(node[1], owner, key)};
  const Range coordinate = Range::closed(-limits::kMaxCoordinate_m, limits::kMaxCoordinate_m);
  if (!coordinate.contains(p.x) || !coordinate.contains(p.y)) {
    std::ostringstream out;
    out << "(" << p.x << ", " << p.y << ") is out of range; allowed " << coordinate.describe()
        << " m on both axes (the world frame is a local tangent plane)";
    owner.fail(key, out.str());
  }
  return p;
}

geom::Vec2 MapReader::point(const std::string& key) const { return parsePoint(required(key), *this, key); }

std::vector<geom::Vec2> MapReader::points(const std::string& key, std::size_t min_count, std::size_t max_count,
                                          const std::string& bound_name) const {
  const YAML::Node node = required(key);
  if (!node.IsSequence() || node.size() < min_count) {
    fail(key, "must be a list of at least " + std::to_string(min_count) + " points [x_m, y_m]");
  }
  if (node.size() > max_count) {
    fail(key, "has " + std::to_string(node.size()) + " points; allowed " + std::to_string(min_count) + " .. " +
                  std::to_string(max_count) + (bound_name.empty() ? "" : " (" + bound_name + " in idl/usv.idl)"));
  }
  std::vector<geom::Vec2> result;
  for (std::size_t i = 0; i < node.size(); ++i) {
    result.push_back(parsePoint(node[i], *this, key + "[" + std::to_string(i) + "]"));
  }
  return result;
}

MapReader MapReader::map(const std::string& key) const { return MapReader(required(key), origin_, keyPath(key)); }

MapReader MapReader::optionalMap(const std::string& key) const {
  if (!has(key)) return MapReader(YAML::Node(YAML::NodeType::Map), origin_, keyPath(key));
  return map(key);
}

void MapReader::forEach(const std::string& key, bool is_required, std::size_t max_count, const std::string& bound_name,
                        const std::function<void(const MapReader&, std::size_t)>& visit) const {
  if (!has(key)) {
    if (is_required) fail(key, "is required but missing");
    return;
  }
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) fail(key, "must be a list");
  if (list.size() > max_count) {
    fail(key, "has " + std::to_string(list.size()) + " entries; allowed " + (is_required ? "1" : "0") + " .. " +
                  std::to_string(max_count) + " (" + bound_name + ")");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader element(list[i], origin_, keyPath(key) + "[" + std::to_string(i) + "]");
    visit(element, i);
    element.rejectUnknownKeys();
  }
}

void MapReader::rejectUnknownKeys() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (read_keys_.count(key) == 0) {
      throw ScenarioError(origin_ + where(entry.first) + ": key '" + keyPath(key) +
                          "' is not a known setting here (check its spelling and docs/scenario.md)");
    }
  }
}

namespace {

std::string childPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

void rejectDuplicateKeysIn(const YAML::Node& node, const std::string& origin, const std::string& path,
                           std::set<std::pair<std::size_t, int>>& visited) {
  if (!node.IsMap() && !node.IsSequence()) return;
  // An alias is the same node as its anchor (same mark): each is checked once, which also
  // keeps a document of nested aliases from costing exponential time.
  const YAML::Mark mark = node.Mark();
  if (mark.pos >= 0 && !visited.insert({static_cast<std::size_t>(mark.pos), static_cast<int>(node.Type())}).second) {
    return;
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      rejectDuplicateKeysIn(node[i], origin, path + "[" + std::to_string(i) + "]", visited);
    }
    return;
  }
  std::map<std::string, int> first_line;  // key -> 1-based line of its first occurrence
  for (const auto& entry : node) {
    const int line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar()) {
      throw ScenarioError(origin + ":" + std::to_string(line) + ": a key under '" +
                          (path.empty() ? "<top level>" : path) +
                          "' is not a plain name (a list or mapping used as a key)");
    }
    const std::string& key = entry.first.Scalar();
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      throw ScenarioError(origin + ":" + std::to_string(line) + ": key '" + childPath(path, key) +
                          "' appears twice in one mapping, at lines " + std::to_string(it->second) + " and " +
                          std::to_string(line) + "; a key may appear once (remove one of them)");
    }
    rejectDuplicateKeysIn(entry.second, origin, childPath(path, key), visited);
  }
}

}  // namespace

void rejectDuplicateKeys(const YAML::Node& root, const std::string& origin) {
  std::set<std::pair<std::size_t, int>> visited;
  rejectDuplicateKeysIn(root, origin, "", visited);
}

}  // namespace usv::scenario::detail
