#pragma once
// Occupancy grid for the planner: square cells of side resolution_m laid over the map
// bounds, cell (0, 0) at the minimum corner, x east and y north. A cell is blocked when
// any part of it (boundary included) touches a planning obstacle, so a path through the
// centres of free cells, moving between 8-connected free neighbours without cutting
// corners, stays clear of the planning shapes. Cells outside the grid read as blocked.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "usv/geometry/obstacle.hpp"

namespace usv::planner {

struct Cell {
  int x = 0;
  int y = 0;
  constexpr bool operator==(Cell o) const { return x == o.x && y == o.y; }
  constexpr bool operator!=(Cell o) const { return !(*this == o); }
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// A grid of width x height free cells. Throws std::invalid_argument for a
  /// non-positive size or resolution.
  OccupancyGrid(int width, int height, double resolution_m, geom::Vec2 origin_m);

  /// Conservative rasterisation of `obstacles` (the planning shapes) over `bounds`. The
  /// grid has ceil(extent / resolution) cells a side; a cell reaching past the bounds is
  /// blocked. Throws std::invalid_argument for an empty box or a bad resolution.
  static OccupancyGrid rasterise(const geom::Aabb& bounds, const std::vector<geom::Obstacle>& obstacles,
                                 double resolution_m);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_m_; }
  geom::Vec2 origin_m() const { return origin_m_; }
  std::size_t cellCount() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  /// True for blocked cells and for every cell outside the grid.
  bool blocked(Cell c) const { return !inside(c) || cells_[paddedIndex(c)] != 0; }
  bool isFree(Cell c) const { return !blocked(c); }
  /// Throws std::out_of_range outside the grid.
  void setBlocked(Cell c, bool is_blocked);
  std::size_t blockedCount() const;

  /// Centre of the cell in the world frame.
  geom::Vec2 centre(Cell c) const {
    return {origin_m_.x + (c.x + 0.5) * resolution_m_, origin_m_.y + (c.y + 0.5) * resolution_m_};
  }
  /// Cell containing p (a point on a shared edge goes to the cell above / to the right);
  /// nullopt outside the grid.
  std::optional<Cell> cellOf(geom::Vec2 p) const;
  /// The square covered by the cell.
  geom::Aabb cellBox(Cell c) const;

  // Raw access for the search: cells are stored with a one-cell blocked border, so the
  // eight neighbours of any grid cell can be read without a bounds test.
  int stride() const { return width_ + 2; }
  std::size_t paddedIndex(Cell c) const {
    return static_cast<std::size_t>(c.y + 1) * static_cast<std::size_t>(width_ + 2) + static_cast<std::size_t>(c.x + 1);
  }
  Cell cellOfPaddedIndex(std::size_t i) const {
    const int s = width_ + 2;
    const int ii = static_cast<int>(i);
    return {ii % s - 1, ii / s - 1};
  }
  std::size_t paddedSize() const { return cells_.size(); }
  const std::uint8_t* paddedData() const { return cells_.data(); }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  geom::Vec2 origin_m_;
  std::vector<std::uint8_t> cells_;  // (width + 2) x (height + 2), 1 = blocked
};

/// Signed distance from p to the obstacle's inflated shape: positive outside (the
/// distance), negative inside (minus the depth), 0 on the boundary.
double signedDistance(const geom::Obstacle& obstacle, geom::Vec2 p);

/// True when the closed axis-aligned box touches the obstacle's inflated shape.
bool boxTouches(const geom::Obstacle& obstacle, const geom::Aabb& box);

}  // namespace usv::planner
