#pragma once
// Optimal 8-connected grid search (Eq. 1-2 of the paper: f = g + h).
//
// Moves cost 1 straight and sqrt(2) diagonally (in cells); a diagonal move needs both
// orthogonally adjacent cells free (no corner cutting). Two algorithms return paths of the
// same, optimal, length:
//   kAStar     - textbook A* with a binary-heap open list (decrease-key);
//   kJumpPoint - A* over jump points (Harabor and Grastien's pruning rules for the
//                no-corner-cutting move set): same optimal cost, far fewer heap operations.
// Search state (g, parent, open-list position) lives only for the cells a query touches:
// in tiles of 8 x 8 cells taken from a pool when a query first touches them and returned
// when the next query begins, so memory follows the search, not the map (a jump-point
// query on a 25-million-cell chart touches a few thousand tiles). Straight jumps scan the
// grid's bit rows and columns 64 cells a word, skipping runs of quiet words (free, with
// free sides) 4096 cells at a time; there are no per-cell jump tables. The
// pool keeps its capacity between queries. Not thread-safe: one GridSearch per thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "usv/planner/grid.hpp"
#include "usv/planner/planner_config.hpp"

namespace usv::planner {

enum class SearchStatus { kFound, kStartBlocked, kGoalBlocked, kUnreachable, kBudgetExhausted };
const char* toString(SearchStatus status);

/// The caller's termination condition. The search stops with kBudgetExhausted when it has
/// expanded max_expansions nodes, or when should_stop() returns true (polled every
/// `poll_every` expansions and once before the first).
struct SearchLimits {
  std::size_t max_expansions = static_cast<std::size_t>(-1);
  std::function<bool()> should_stop;
  std::size_t poll_every = 256;
};

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kJumpPoint;
  Heuristic heuristic = Heuristic::kEuclidean;
  SearchLimits limits;
};

struct SearchResult {
  SearchStatus status = SearchStatus::kUnreachable;
  std::vector<Cell> cells;    // start to goal, every cell on the way (kFound only)
  double cost_cells = 0.0;    // path length in cell sides (multiply by resolution for m)
  std::size_t expanded = 0;   // nodes taken off the open list
  std::size_t generated = 0;  // nodes pushed or improved on the open list
};

class GridSearch {
 public:
  /// The grid must outlive the searcher and not change size.
  explicit GridSearch(const OccupancyGrid& grid);

  /// Finds a shortest path from start to goal. `result` is overwritten; its vector keeps
  /// its capacity, so reusing one SearchResult avoids allocation on repeated queries.
  void search(Cell start, Cell goal, const SearchOptions& options, SearchResult& result);
  SearchResult search(Cell start, Cell goal, const SearchOptions& options);

  /// What a jump-point search sees along the straight ray from cell c in direction
  /// (dx, dy) (one of them 0, the other +-1): n > 0 when the n-th cell along it is a jump
  /// point (it has a forced neighbour), else -n, the free cells before the first blocked
  /// one. Read from the bit rows / columns of the grid.
  int straightRun(Cell c, int dx, int dy) const { return straightRun(c.x + 1, c.y + 1, dx, dy); }

  /// Bytes of search state held now (tile pool, tile index, open list).
  std::size_t stateBytes() const;

  const OccupancyGrid& grid() const { return *grid_; }

 private:
  struct Node {
    double g = 0.0;
    std::int32_t parent = -1;  // padded index
    std::int32_t heap = -1;    // position in heap_, -1 when closed, -2 when never opened
  };
  struct HeapEntry {
    double f;
    double g;
    std::int32_t node;   // padded index
    std::uint32_t slot;  // position of its Node in pool_
  };
  static constexpr int kTileShift = 3;  // tiles of 8 x 8 cells
  static constexpr int kTileCells = 1 << (2 * kTileShift);

  void beginQuery();
  // The node of padded index i, its tile taken from the pool on first touch.
  std::uint32_t slotOf(std::size_t i);
  // The node of a padded index this query has touched.
  const Node& touched(std::size_t i) const;
  double heuristic(std::size_t i) const;
  void push(std::size_t i, double g, std::size_t parent);  // open or improve
  std::size_t pop(std::uint32_t& slot);
  void siftUp(std::size_t pos);
  void siftDown(std::size_t pos);
  bool heapLess(const HeapEntry& a, const HeapEntry& b) const;

  bool runAStar(const SearchLimits& limits, SearchResult& result);
  bool runJumpPoint(const SearchLimits& limits, SearchResult& result);
  // Along the straight ray from padded cell (px, py) in direction (dx, dy): n > 0 when
  // the n-th cell is a jump point, else -n free cells then a blocked one.
  int straightRun(int px, int py, int dx, int dy) const;
  // Jump from cell (x, y) in direction (dx, dy); returns the padded index of the jump
  // point (or of the goal) and its cell, or -1.
  std::int64_t jumpStraight(int x, int y, int dx, int dy, int& jx, int& jy) const;
  std::int64_t jumpDiagonal(int x, int y, int dx, int dy, int& jx, int& jy) const;
  void reconstruct(std::size_t goal, SearchResult& result) const;

  const OccupancyGrid* grid_;
  std::int64_t stride_;
  int tiles_x_ = 0;
  std::vector<std::uint32_t> tile_slot_;   // per tile: 1 + its pool tile, 0 when untouched
  std::vector<std::uint32_t> used_tiles_;  // tiles touched by this query
  std::vector<Node> pool_;
  std::uint32_t pool_tiles_in_use_ = 0;
  std::vector<HeapEntry> heap_;
  // Per row / column line of the grid, one bit per 64-bit word of it: 1 when the word may
  // hold a jump-point event (built once, 1/64 bit a cell per direction).
  std::vector<std::uint64_t> row_busy_;
  std::vector<std::uint64_t> column_busy_;
  int row_busy_words_ = 0;
  int column_busy_words_ = 0;
  std::size_t goal_ = 0;
  int goal_cx_ = 0;
  int goal_cy_ = 0;
  double goal_x_ = 0.0;
  double goal_y_ = 0.0;
  Heuristic heuristic_kind_ = Heuristic::kEuclidean;
};

}  // namespace usv::planner
