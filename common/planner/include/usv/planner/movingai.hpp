#pragma once
// Loader for the Moving AI Lab grid benchmarks (N. Sturtevant, "Benchmarks for Grid-Based
// Pathfinding", 2012): `.map` files (octile maps) and `.map.scen` query lists.
// Map column x and row y become grid cell (x, y) at 1 m resolution, origin (0, 0); the
// grid's y axis therefore points down the file, which changes nothing for path lengths.

#include <stdexcept>
#include <string>
#include <vector>

#include "usv/planner/grid.hpp"

namespace usv::planner {

class MovingAiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `.`, `G` and `S` are passable, every other character blocked. Throws MovingAiError
/// naming the file and line for a malformed header or row.
OccupancyGrid loadMovingAiMap(const std::string& path);

struct MovingAiQuery {
  int bucket = 0;
  std::string map_name;
  int map_width = 0;
  int map_height = 0;
  Cell start;
  Cell goal;
  double optimal_length = 0.0;  // 8-connected, no corner cutting, cells
};

/// Reads a `version 1` scenario file. Throws MovingAiError naming the file and line.
std::vector<MovingAiQuery> loadMovingAiScenarios(const std::string& path);

}  // namespace usv::planner
