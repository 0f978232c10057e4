#pragma once
// One read-only occupancy grid per host: the planning processes of one machine (agents,
// coordinator, tools) that plan on the same map share its rasterised grid through a
// memory-mapped file instead of each building and holding its own copy.
//
// The file is named by a 64-bit key hashed from everything rasterisation reads (bounds,
// resolution, every planning shape bit for bit, the file format and rasteriser version):
//   <dir>/usv-grid-<16 hex digits>.bin
// It holds a header (magic, version, key, size, resolution, origin, a checksum of the
// bits) and the grid's bits (OccupancyGrid::bits()). The first process to need it builds
// it under an exclusive flock(2) of <dir>/usv-grid-<key>.lock, writes a temporary file
// and renames it into place, so readers never see a partial file and concurrent starts
// build it once (the others block on the lock, then map the file). A file that is
// truncated, corrupt or for another map is rebuilt the same way.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "usv/geometry/obstacle.hpp"
#include "usv/planner/grid.hpp"

namespace usv::planner {

/// The key of the grid that OccupancyGrid::rasterise(bounds, obstacles, resolution_m) builds.
std::uint64_t sharedGridKey(const geom::Aabb& bounds, const std::vector<geom::Obstacle>& obstacles,
                            double resolution_m);

/// Where grid files go: $USV_SHARED_GRID_DIR when set, else $XDG_RUNTIME_DIR/usv-grid,
/// else /dev/shm/usv-grid-<uid>, else /tmp/usv-grid-<uid>. Empty when
/// USV_SHARED_GRID_DIR is "off" (sharing disabled).
std::string defaultSharedGridDir();

struct SharedGrid {
  OccupancyGrid grid;           // a read-only view of the mapped file
  std::string file;             // its path
  bool built = false;           // this call wrote the file (it was missing or invalid)
  std::string rebuilt_because;  // why an existing file was not used (empty when none was there)
};

/// Maps the grid file of `key` in `dir` (creating dir, mode 0700, when missing), building
/// it with `build` when it is missing or invalid. Throws std::runtime_error naming the
/// file when the directory or file cannot be created, written or mapped.
SharedGrid openSharedGrid(const std::string& dir, std::uint64_t key, const std::function<OccupancyGrid()>& build);

/// Checks a grid file against a key; returns an empty string when valid, else what is wrong.
std::string checkSharedGridFile(const std::string& file, std::uint64_t key);

}  // namespace usv::planner
