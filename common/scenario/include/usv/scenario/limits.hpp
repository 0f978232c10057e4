#pragma once
// The hard limits a scenario must respect to be runnable, checked once at load time so
// that a file that cannot run is refused at once instead of failing a minute into a run.
// The IDL bounds are copies of idl/usv.idl (common/scenario does not depend on the DDS
// types); tests/unit/scenario_test.cpp reads the IDL and fails if they drift apart.

#include <cstddef>

namespace usv::scenario::limits {

// ---- bounds of the topic types (idl/usv.idl) ----------------------------------------
/// ObstacleShape.vertices is sequence<Point2, 256>.
inline constexpr std::size_t kMaxPolygonVertices = 256;
/// ObstacleMap.true_obstacles and .planning_obstacles are sequence<ObstacleShape, 512>.
inline constexpr std::size_t kMaxObstacles = 512;
/// ObstacleShape.name is string<64> (bytes).
inline constexpr std::size_t kMaxObstacleNameLength = 64;
/// ObstacleMap.scenario_name is string<128> (bytes).
inline constexpr std::size_t kMaxScenarioNameLength = 128;

// ---- sizes the rest of the system is built for ----------------------------------------
/// Vessels of one run: the DDS resource limits and discovery are sized for this.
inline constexpr std::size_t kMaxFleet = 64;

/// Cells of the planner's occupancy grid, ceil(width / resolution) x ceil(height /
/// resolution). The grid costs 2 bits a cell (bit-packed by rows and by columns), in one
/// read-only file that every planning process of a host maps (docs/planner.md); search
/// state is kept only for the cells a query touches. 2^27 cells (e.g. 16 km x 8 km at
/// 1 m) are a 32 MB grid. The planner itself refuses more than 2e8 cells and indexes
/// cells with int32.
inline constexpr std::size_t kMaxPlannerGridCells = std::size_t{1} << 27;
inline constexpr const char* kMaxPlannerGridCellsText = "2^27";

/// Every coordinate of the file (bounds, starts, routes, obstacle vertices and centres)
/// lies within +-1000 km of the origin: the world frame is a local tangent plane.
inline constexpr double kMaxCoordinate_m = 1.0e6;

}  // namespace usv::scenario::limits
