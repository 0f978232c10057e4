#include "usv/planner/movingai.hpp"

#include <fstream>
#include <sstream>

namespace usv::planner {

namespace {
[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw MovingAiError(path + ":" + std::to_string(line) + ": " + what);
}

int readHeaderInt(std::istream& in, const std::string& path, int& line, const std::string& key) {
  std::string text;
  ++line;
  if (!std::getline(in, text)) fail(path, line, "missing '" + key + "' line");
  std::istringstream words(text);
  std::string word;
  long value = 0;
  if (!(words >> word) || word != key || !(words >> value) || value <= 0 || value > 100000) {
    fail(path, line, "expected '" + key + " <positive integer>'");
  }
  return static_cast<int>(value);
}
}  // namespace

OccupancyGrid loadMovingAiMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MovingAiError(path + ": cannot open");
  int line = 1;
  std::string text;
  if (!std::getline(in, text) || text.rfind("type", 0) != 0) fail(path, line, "expected 'type octile'");
  const int height = readHeaderInt(in, path, line, "height");
  const int width = readHeaderInt(in, path, line, "width");
  ++line;
  if (!std::getline(in, text) || text.rfind("map", 0) != 0) fail(path, line, "expected 'map'");
  OccupancyGrid grid(width, height, 1.0, {0.0, 0.0});
  for (int y = 0; y < height; ++y) {
    ++line;
    if (!std::getline(in, text)) fail(path, line, "missing map row " + std::to_string(y));
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (static_cast<int>(text.size()) != width) {
      fail(path, line, "map row has " + std::to_string(text.size()) + " characters, expected " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      const char ch = text[static_cast<std::size_t>(x)];
      grid.setBlocked({x, y}, !(ch == '.' || ch == 'G' || ch == 'S'));
    }
  }
  return grid;
}

std::vector<MovingAiQuery> loadMovingAiScenarios(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MovingAiError(path + ": cannot open");
  std::string text;
  int line = 1;
  if (!std::getline(in, text) || text.rfind("version", 0) != 0) fail(path, line, "expected 'version 1'");
  std::vector<MovingAiQuery> queries;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    std::istringstream fields(text);
    MovingAiQuery q;
    if (!(fields >> q.bucket >> q.map_name >> q.map_width >> q.map_height >> q.start.x >> q.start.y >> q.goal.x >>
          q.goal.y >> q.optimal_length)) {
      fail(path, line, "expected 9 fields: bucket map width height sx sy gx gy length");
    }
    queries.push_back(q);
  }
  return queries;
}

}  // namespace usv::planner
