#pragma once
// Occupancy grid for the planner: square cells of side resolution_m laid over the map
// bounds, cell (0, 0) at the minimum corner, x east and y north. A cell is blocked when
// any part of it (boundary included) touches a planning obstacle, so a path through the
// centres of free cells, moving between 8-connected free neighbours without cutting
// corners, stays clear of the planning shapes. Cells outside the grid read as blocked.
// A grid is either owned (built here) or a read-only view of bits held elsewhere, such as
// the memory-mapped grid file that the planning processes of one host share
// (shared_grid.hpp).

#include <cstddef>
#include <cstdint>
#include <memory>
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
  OccupancyGrid(const OccupancyGrid& other);
  OccupancyGrid(OccupancyGrid&& other) noexcept;
  OccupancyGrid& operator=(const OccupancyGrid& other);
  OccupancyGrid& operator=(OccupancyGrid&& other) noexcept;
  ~OccupancyGrid() = default;

  /// Conservative rasterisation of `obstacles` (the planning shapes) over `bounds`. The
  /// grid has ceil(extent / resolution) cells a side; a cell reaching past the bounds is
  /// blocked. Throws std::invalid_argument for an empty box or a bad resolution.
  static OccupancyGrid rasterise(const geom::Aabb& bounds, const std::vector<geom::Obstacle>& obstacles,
                                 double resolution_m);

  /// A read-only grid over bits laid out as bitWords() describes (e.g. a memory-mapped
  /// grid file); `keep_alive` owns that memory. setBlocked() then throws.
  static OccupancyGrid view(int width, int height, double resolution_m, geom::Vec2 origin_m,
                            std::shared_ptr<const void> keep_alive, const std::uint64_t* bits);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_m_; }
  geom::Vec2 origin_m() const { return origin_m_; }
  std::size_t cellCount() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  /// True for blocked cells and for every cell outside the grid.
  bool blocked(Cell c) const { return !inside(c) || blockedPadded(c.x + 1, c.y + 1); }
  bool isFree(Cell c) const { return !blocked(c); }
  /// Throws std::out_of_range outside the grid, std::logic_error on a read-only view.
  void setBlocked(Cell c, bool is_blocked);
  std::size_t blockedCount() const;
  bool readOnly() const { return keep_alive_ != nullptr; }

  /// Centre of the cell in the world frame.
  geom::Vec2 centre(Cell c) const {
    return {origin_m_.x + (c.x + 0.5) * resolution_m_, origin_m_.y + (c.y + 0.5) * resolution_m_};
  }
  /// Cell containing p (a point on a shared edge goes to the cell above / to the right);
  /// nullopt outside the grid.
  std::optional<Cell> cellOf(geom::Vec2 p) const;
  /// The square covered by the cell.
  geom::Aabb cellBox(Cell c) const;

  // Raw access for the search. Cells are addressed with a one-cell blocked border:
  // padded coordinates (px, py) = (x + 1, y + 1), padded index py * stride() + px, so the
  // eight neighbours of any grid cell can be read without a bounds test.
  int stride() const { return width_ + 2; }
  std::size_t paddedIndex(Cell c) const {
    return static_cast<std::size_t>(c.y + 1) * static_cast<std::size_t>(width_ + 2) + static_cast<std::size_t>(c.x + 1);
  }
  Cell cellOfPaddedIndex(std::size_t i) const {
    const std::uint32_t s = static_cast<std::uint32_t>(width_ + 2);
    const std::uint32_t ii = static_cast<std::uint32_t>(i);
    return {static_cast<int>(ii % s) - 1, static_cast<int>(ii / s) - 1};
  }
  std::size_t paddedSize() const {
    return static_cast<std::size_t>(width_ + 2) * static_cast<std::size_t>(height_ + 2);
  }
  // Occupancy is bit-packed, 1 = blocked, twice: by rows (row py is rowWords() 64-bit
  // words, bit px % 64 of word px / 64) and by columns (column px is columnWords() words,
  // bit py), so that straight runs in all four directions are scanned 64 cells a word.
  // Bits past the border read as blocked. 2 bits a cell in all.
  bool blockedPadded(int px, int py) const {
    return (rows_[static_cast<std::size_t>(py) * static_cast<std::size_t>(row_words_) +
                  static_cast<std::size_t>(px >> 6)] >>
            (px & 63)) &
           1u;
  }
  int rowWords() const { return row_words_; }
  int columnWords() const { return column_words_; }
  const std::uint64_t* rowBits(int py) const {
    return rows_ + static_cast<std::size_t>(py) * static_cast<std::size_t>(row_words_);
  }
  const std::uint64_t* columnBits(int px) const {
    return columns_ + static_cast<std::size_t>(px) * static_cast<std::size_t>(column_words_);
  }
  /// The words of the rows, then of the columns (what view() and the grid file take).
  const std::uint64_t* bits() const { return rows_; }
  static std::size_t bitWords(int width, int height);
  std::size_t storageBytes() const { return bitWords(width_, height_) * sizeof(std::uint64_t); }

 private:
  void bindOwned();

  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  geom::Vec2 origin_m_;
  int row_words_ = 0;
  int column_words_ = 0;
  std::vector<std::uint64_t> owned_;        // rows then columns, unless a view
  std::shared_ptr<const void> keep_alive_;  // the memory of a view
  const std::uint64_t* rows_ = nullptr;
  const std::uint64_t* columns_ = nullptr;
};

/// Signed distance from p to the obstacle's inflated shape: positive outside (the
/// distance), negative inside (minus the depth), 0 on the boundary.
double signedDistance(const geom::Obstacle& obstacle, geom::Vec2 p);

/// True when the closed axis-aligned box touches the obstacle's inflated shape.
bool boxTouches(const geom::Obstacle& obstacle, const geom::Aabb& box);

}  // namespace usv::planner
