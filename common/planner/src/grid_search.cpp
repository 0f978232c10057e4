#include "usv/planner/grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usv::planner {

namespace {
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int32_t kClosed = -1;
constexpr std::int32_t kNew = -2;

inline int sign(int v) { return (v > 0) - (v < 0); }
inline double octile(int dx, int dy) {
  const int a = std::abs(dx);
  const int b = std::abs(dy);
  return a > b ? (a - b) + kSqrt2 * b : (b - a) + kSqrt2 * a;
}
}  // namespace

const char* toString(SearchStatus status) {
  switch (status) {
    case SearchStatus::kFound: return "found";
    case SearchStatus::kStartBlocked: return "start_blocked";
    case SearchStatus::kGoalBlocked: return "goal_blocked";
    case SearchStatus::kUnreachable: return "unreachable";
    case SearchStatus::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

GridSearch::GridSearch(const OccupancyGrid& grid) : grid_(&grid), stride_(grid.stride()) {
  tiles_x_ = (grid.stride() + (1 << kTileShift) - 1) >> kTileShift;
  const int tiles_y = (grid.height() + 2 + (1 << kTileShift) - 1) >> kTileShift;
  tile_slot_.assign(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y), 0);
  heap_.reserve(1024);
  // Busy words: a word of a line can hold a jump-point event only if it, the same word of
  // a side line, or the side bits next to it are not all free. Scans skip the quiet ones
  // 64 words (4096 cells) at a time.
  auto build = [](int lines, int words, auto bits, std::vector<std::uint64_t>& busy, int& busy_words) {
    busy_words = (words + 63) / 64;
    busy.assign(static_cast<std::size_t>(lines) * static_cast<std::size_t>(busy_words), ~std::uint64_t{0});
    for (int k = 1; k + 1 < lines; ++k) {
      const std::uint64_t* line = bits(k);
      const std::uint64_t* a = bits(k + 1);
      const std::uint64_t* b = bits(k - 1);
      std::uint64_t* out = busy.data() + static_cast<std::size_t>(k) * static_cast<std::size_t>(busy_words);
      for (int w = 0; w < busy_words * 64; ++w) {
        bool is_busy = true;
        if (w > 0 && w + 1 < words) {
          is_busy =
              (line[w] | a[w] | b[w]) != 0 || ((a[w - 1] | b[w - 1]) >> 63) != 0 || ((a[w + 1] | b[w + 1]) & 1u) != 0;
        }
        if (!is_busy) out[w >> 6] &= ~(std::uint64_t{1} << (w & 63));
      }
    }
  };
  build(
      grid.height() + 2, grid.rowWords(), [&grid](int k) { return grid.rowBits(k); }, row_busy_, row_busy_words_);
  build(
      grid.width() + 2, grid.columnWords(), [&grid](int k) { return grid.columnBits(k); }, column_busy_,
      column_busy_words_);
}

std::size_t GridSearch::stateBytes() const {
  return pool_.capacity() * sizeof(Node) + tile_slot_.capacity() * sizeof(std::uint32_t) +
         (row_busy_.capacity() + column_busy_.capacity()) * sizeof(std::uint64_t) +
         used_tiles_.capacity() * sizeof(std::uint32_t) + heap_.capacity() * sizeof(HeapEntry);
}

void GridSearch::beginQuery() {
  for (std::uint32_t t : used_tiles_) tile_slot_[t] = 0;
  used_tiles_.clear();
  pool_tiles_in_use_ = 0;
  heap_.clear();
}

std::uint32_t GridSearch::slotOf(std::size_t i) {
  const std::uint32_t s = static_cast<std::uint32_t>(stride_);
  const std::uint32_t ii = static_cast<std::uint32_t>(i);
  const std::uint32_t px = ii % s;
  const std::uint32_t py = ii / s;
  const std::size_t tile =
      static_cast<std::size_t>(py >> kTileShift) * static_cast<std::size_t>(tiles_x_) + (px >> kTileShift);
  std::uint32_t t = tile_slot_[tile];
  if (t == 0) {
    t = ++pool_tiles_in_use_;
    const std::size_t first = static_cast<std::size_t>(t - 1) * kTileCells;
    if (pool_.size() < first + kTileCells) pool_.resize(first + kTileCells);
    std::fill_n(pool_.begin() + static_cast<std::ptrdiff_t>(first), kTileCells, Node{kInf, -1, kNew});
    tile_slot_[tile] = t;
    used_tiles_.push_back(static_cast<std::uint32_t>(tile));
  }
  const std::uint32_t mask = (1u << kTileShift) - 1;
  return (t - 1) * kTileCells + (((py & mask) << kTileShift) | (px & mask));
}

const GridSearch::Node& GridSearch::touched(std::size_t i) const {
  const std::uint32_t s = static_cast<std::uint32_t>(stride_);
  const std::uint32_t ii = static_cast<std::uint32_t>(i);
  const std::uint32_t px = ii % s;
  const std::uint32_t py = ii / s;
  const std::size_t tile =
      static_cast<std::size_t>(py >> kTileShift) * static_cast<std::size_t>(tiles_x_) + (px >> kTileShift);
  const std::uint32_t mask = (1u << kTileShift) - 1;
  return pool_[(tile_slot_[tile] - 1) * kTileCells + (((py & mask) << kTileShift) | (px & mask))];
}

double GridSearch::heuristic(std::size_t i) const {
  const std::int64_t ii = static_cast<std::int64_t>(i);
  const double dx = std::abs(static_cast<double>(ii % stride_ - 1) - goal_x_);
  const double dy = std::abs(static_cast<double>(ii / stride_ - 1) - goal_y_);
  if (heuristic_kind_ == Heuristic::kOctile) {
    return dx > dy ? (dx - dy) + kSqrt2 * dy : (dy - dx) + kSqrt2 * dx;
  }
  return std::sqrt(dx * dx + dy * dy);
}

bool GridSearch::heapLess(const HeapEntry& a, const HeapEntry& b) const {
  // Smaller f first; on ties prefer the deeper node (larger g), which expands fewer nodes.
  return a.f < b.f || (a.f == b.f && a.g > b.g);
}

void GridSearch::siftUp(std::size_t pos) {
  HeapEntry e = heap_[pos];
  while (pos > 0) {
    const std::size_t parent = (pos - 1) / 2;
    if (!heapLess(e, heap_[parent])) break;
    heap_[pos] = heap_[parent];
    pool_[heap_[pos].slot].heap = static_cast<std::int32_t>(pos);
    pos = parent;
  }
  heap_[pos] = e;
  pool_[e.slot].heap = static_cast<std::int32_t>(pos);
}

void GridSearch::siftDown(std::size_t pos) {
  const std::size_t n = heap_.size();
  HeapEntry e = heap_[pos];
  for (;;) {
    std::size_t child = 2 * pos + 1;
    if (child >= n) break;
    if (child + 1 < n && heapLess(heap_[child + 1], heap_[child])) ++child;
    if (!heapLess(heap_[child], e)) break;
    heap_[pos] = heap_[child];
    pool_[heap_[pos].slot].heap = static_cast<std::int32_t>(pos);
    pos = child;
  }
  heap_[pos] = e;
  pool_[e.slot].heap = static_cast<std::int32_t>(pos);
}

void GridSearch::push(std::size_t i, double g, std::size_t parent) {
  const std::uint32_t slot = slotOf(i);
  Node& n = pool_[slot];
  if (n.heap == kClosed || g >= n.g) return;
  n.g = g;
  n.parent = static_cast<std::int32_t>(parent);
  const double f = g + heuristic(i);
  if (n.heap == kNew) {
    heap_.push_back({f, g, static_cast<std::int32_t>(i), slot});
    siftUp(heap_.size() - 1);
  } else {
    const std::size_t pos = static_cast<std::size_t>(n.heap);
    heap_[pos].f = f;
    heap_[pos].g = g;
    siftUp(pos);
  }
}

std::size_t GridSearch::pop(std::uint32_t& slot) {
  const std::size_t top = static_cast<std::size_t>(heap_.front().node);
  slot = heap_.front().slot;
  pool_[slot].heap = kClosed;
  heap_.front() = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) siftDown(0);
  return top;
}

SearchResult GridSearch::search(Cell start, Cell goal, const SearchOptions& options) {
  SearchResult result;
  search(start, goal, options, result);
  return result;
}

void GridSearch::search(Cell start, Cell goal, const SearchOptions& options, SearchResult& result) {
  result.cells.clear();
  result.cost_cells = 0.0;
  result.expanded = 0;
  result.generated = 0;
  if (grid_->blocked(start)) {
    result.status = SearchStatus::kStartBlocked;
    return;
  }
  if (grid_->blocked(goal)) {
    result.status = SearchStatus::kGoalBlocked;
    return;
  }
  beginQuery();
  heuristic_kind_ = options.heuristic;
  goal_ = grid_->paddedIndex(goal);
  goal_cx_ = goal.x;
  goal_cy_ = goal.y;
  goal_x_ = goal.x;
  goal_y_ = goal.y;
  const std::size_t s = grid_->paddedIndex(start);
  push(s, 0.0, s);
  pool_[slotOf(s)].parent = -1;
  const bool found = options.algorithm == SearchAlgorithm::kJumpPoint ? runJumpPoint(options.limits, result)
                                                                      : runAStar(options.limits, result);
  if (found) {
    result.status = SearchStatus::kFound;
    result.cost_cells = touched(goal_).g;
    reconstruct(goal_, result);
  }
}

bool GridSearch::runAStar(const SearchLimits& limits, SearchResult& result) {
  const int moves[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  const std::uint32_t st = static_cast<std::uint32_t>(stride_);
  while (!heap_.empty()) {
    if (result.expanded >= limits.max_expansions ||
        (limits.should_stop && result.expanded % limits.poll_every == 0 && limits.should_stop())) {
      result.status = SearchStatus::kBudgetExhausted;
      return false;
    }
    std::uint32_t slot = 0;
    const std::size_t i = pop(slot);
    ++result.expanded;
    if (i == goal_) return true;
    const double g = pool_[slot].g;
    const int px = static_cast<int>(static_cast<std::uint32_t>(i) % st);
    const int py = static_cast<int>(static_cast<std::uint32_t>(i) / st);
    for (int k = 0; k < 8; ++k) {
      const int dx = moves[k][0];
      const int dy = moves[k][1];
      if (grid_->blockedPadded(px + dx, py + dy)) continue;
      double cost = 1.0;
      if (k >= 4) {
        // Diagonal: both orthogonal neighbours must be free.
        if (grid_->blockedPadded(px + dx, py) || grid_->blockedPadded(px, py + dy)) continue;
        cost = kSqrt2;
      }
      ++result.generated;
      push(static_cast<std::size_t>(static_cast<std::int64_t>(i) + dy * stride_ + dx), g + cost, i);
    }
  }
  result.status = SearchStatus::kUnreachable;
  return false;
}

namespace {

// The first event along a line of bits read forwards from bit `from`: a blocked cell of
// `line`, or a forced-neighbour cell (a side cell free while the one behind it, towards
// `from`, is blocked) of `side_a` or `side_b`. Returns the event's bit and whether it is
// blocked. Every line ends in blocked bits, so there always is one.
// The first busy word at or after w (the last word of a line always is).
inline int nextBusy(const std::uint64_t* busy, int w) {
  int i = w >> 6;
  std::uint64_t m = busy[i] & (~std::uint64_t{0} << (w & 63));
  while (m == 0) m = busy[++i];
  return (i << 6) + __builtin_ctzll(m);
}

// The last busy word at or before w (the first word of a line always is).
inline int previousBusy(const std::uint64_t* busy, int w) {
  int i = w >> 6;
  std::uint64_t m = busy[i] & ((w & 63) == 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << ((w & 63) + 1)) - 1);
  while (m == 0) m = busy[--i];
  return (i << 6) + 63 - __builtin_clzll(m);
}

inline int firstEventForward(const std::uint64_t* line, const std::uint64_t* side_a, const std::uint64_t* side_b,
                             const std::uint64_t* busy, int from, bool& is_blocked) {
  int w = from >> 6;
  std::uint64_t low_mask = ~std::uint64_t{0} << (from & 63);
  for (;; w = nextBusy(busy, w + 1), low_mask = ~std::uint64_t{0}) {
    const std::uint64_t a = side_a[w];
    const std::uint64_t b = side_b[w];
    const std::uint64_t a_behind = (a << 1) | (w > 0 ? side_a[w - 1] >> 63 : 1);
    const std::uint64_t b_behind = (b << 1) | (w > 0 ? side_b[w - 1] >> 63 : 1);
    const std::uint64_t r = line[w] & low_mask;
    const std::uint64_t ev = r | (((a_behind & ~a) | (b_behind & ~b)) & low_mask);
    if (ev != 0) {
      const int bit = __builtin_ctzll(ev);
      is_blocked = (r >> bit) & 1;
      return (w << 6) + bit;
    }
  }
}

// The same, read backwards from bit `from` (the cell behind is the one above).
inline int firstEventBackward(const std::uint64_t* line, const std::uint64_t* side_a, const std::uint64_t* side_b,
                              const std::uint64_t* busy, int words, int from, bool& is_blocked) {
  int w = from >> 6;
  std::uint64_t high_mask = (from & 63) == 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << ((from & 63) + 1)) - 1;
  for (;; w = previousBusy(busy, w - 1), high_mask = ~std::uint64_t{0}) {
    const std::uint64_t a = side_a[w];
    const std::uint64_t b = side_b[w];
    const std::uint64_t a_behind = (a >> 1) | ((w + 1 < words ? side_a[w + 1] : ~std::uint64_t{0}) << 63);
    const std::uint64_t b_behind = (b >> 1) | ((w + 1 < words ? side_b[w + 1] : ~std::uint64_t{0}) << 63);
    const std::uint64_t r = line[w] & high_mask;
    const std::uint64_t ev = r | (((a_behind & ~a) | (b_behind & ~b)) & high_mask);
    if (ev != 0) {
      const int bit = 63 - __builtin_clzll(ev);
      is_blocked = (r >> bit) & 1;
      return (w << 6) + bit;
    }
  }
}

}  // namespace

int GridSearch::straightRun(int px, int py, int dx, int dy) const {
  const OccupancyGrid& g = *grid_;
  bool is_blocked = false;
  int distance = 0;
  if (dx != 0) {
    const std::uint64_t* line = g.rowBits(py);
    const std::uint64_t* above = g.rowBits(py + 1);
    const std::uint64_t* below = g.rowBits(py - 1);
    const std::uint64_t* busy =
        row_busy_.data() + static_cast<std::size_t>(py) * static_cast<std::size_t>(row_busy_words_);
    distance = dx > 0 ? firstEventForward(line, above, below, busy, px + 1, is_blocked) - px
                      : px - firstEventBackward(line, above, below, busy, g.rowWords(), px - 1, is_blocked);
  } else {
    const std::uint64_t* line = g.columnBits(px);
    const std::uint64_t* right = g.columnBits(px + 1);
    const std::uint64_t* left = g.columnBits(px - 1);
    const std::uint64_t* busy =
        column_busy_.data() + static_cast<std::size_t>(px) * static_cast<std::size_t>(column_busy_words_);
    distance = dy > 0 ? firstEventForward(line, right, left, busy, py + 1, is_blocked) - py
                      : py - firstEventBackward(line, right, left, busy, g.columnWords(), py - 1, is_blocked);
  }
  return is_blocked ? -(distance - 1) : distance;
}

std::int64_t GridSearch::jumpStraight(int x, int y, int dx, int dy, int& jx, int& jy) const {
  const int v = straightRun(x + 1, y + 1, dx, dy);
  const int reach = v > 0 ? v : -v;
  // The goal on the ray, no farther than the jump point or the wall, ends the jump.
  if (dx != 0) {
    const int d = (goal_cx_ - x) * dx;
    if (goal_cy_ == y && d > 0 && d <= reach) {
      jx = goal_cx_;
      jy = goal_cy_;
      return static_cast<std::int64_t>(goal_);
    }
  } else {
    const int d = (goal_cy_ - y) * dy;
    if (goal_cx_ == x && d > 0 && d <= reach) {
      jx = goal_cx_;
      jy = goal_cy_;
      return static_cast<std::int64_t>(goal_);
    }
  }
  if (v <= 0) return -1;
  jx = x + dx * v;
  jy = y + dy * v;
  return static_cast<std::int64_t>(grid_->paddedIndex({jx, jy}));
}

std::int64_t GridSearch::jumpDiagonal(int x, int y, int dx, int dy, int& jx, int& jy) const {
  const OccupancyGrid& g = *grid_;
  const std::int64_t goal = static_cast<std::int64_t>(goal_);
  int tx = 0;
  int ty = 0;
  for (;;) {
    const int px = x + 1;
    const int py = y + 1;
    if (g.blockedPadded(px + dx, py) || g.blockedPadded(px, py + dy) || g.blockedPadded(px + dx, py + dy)) return -1;
    x += dx;
    y += dy;
    const std::int64_t i = static_cast<std::int64_t>(g.paddedIndex({x, y}));
    if (i == goal || jumpStraight(x, y, dx, 0, tx, ty) >= 0 || jumpStraight(x, y, 0, dy, tx, ty) >= 0) {
      jx = x;
      jy = y;
      return i;
    }
  }
}

bool GridSearch::runJumpPoint(const SearchLimits& limits, SearchResult& result) {
  while (!heap_.empty()) {
    if (result.expanded >= limits.max_expansions ||
        (limits.should_stop && result.expanded % limits.poll_every == 0 && limits.should_stop())) {
      result.status = SearchStatus::kBudgetExhausted;
      return false;
    }
    std::uint32_t slot = 0;
    const std::size_t i = pop(slot);
    ++result.expanded;
    if (i == goal_) return true;
    const Cell c = grid_->cellOfPaddedIndex(i);
    const double g = pool_[slot].g;
    int dirs[8][2];
    int n = 0;
    const std::int32_t parent = pool_[slot].parent;
    auto freeAt = [this](int x, int y) { return !grid_->blockedPadded(x + 1, y + 1); };
    if (parent < 0) {
      const int all[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
      for (const auto& d : all) {
        dirs[n][0] = d[0];
        dirs[n][1] = d[1];
        ++n;
      }
    } else {
      const Cell p = grid_->cellOfPaddedIndex(static_cast<std::size_t>(parent));
      const int dx = sign(c.x - p.x);
      const int dy = sign(c.y - p.y);
      auto add = [&](int ax, int ay) {
        dirs[n][0] = ax;
        dirs[n][1] = ay;
        ++n;
      };
      if (dx != 0 && dy != 0) {
        add(dx, 0);
        add(0, dy);
        add(dx, dy);
      } else if (dx != 0) {
        add(dx, 0);
        for (int s : {1, -1}) {
          if (!freeAt(c.x - dx, c.y + s) && freeAt(c.x, c.y + s)) {
            add(0, s);
            add(dx, s);
          }
        }
      } else {
        add(0, dy);
        for (int s : {1, -1}) {
          if (!freeAt(c.x + s, c.y - dy) && freeAt(c.x + s, c.y)) {
            add(s, 0);
            add(s, dy);
          }
        }
      }
    }
    for (int k = 0; k < n; ++k) {
      const int dx = dirs[k][0];
      const int dy = dirs[k][1];
      int jx = 0;
      int jy = 0;
      const std::int64_t j =
          (dx != 0 && dy != 0) ? jumpDiagonal(c.x, c.y, dx, dy, jx, jy) : jumpStraight(c.x, c.y, dx, dy, jx, jy);
      if (j < 0) continue;
      ++result.generated;
      push(static_cast<std::size_t>(j), g + octile(jx - c.x, jy - c.y), i);
    }
  }
  result.status = SearchStatus::kUnreachable;
  return false;
}

void GridSearch::reconstruct(std::size_t goal, SearchResult& result) const {
  // Walk the parent links back (jump points, or every cell for plain A*), then fill in
  // the straight or diagonal runs between consecutive nodes.
  std::vector<Cell>& out = result.cells;
  out.clear();
  std::int64_t i = static_cast<std::int64_t>(goal);
  Cell prev = grid_->cellOfPaddedIndex(goal);
  out.push_back(prev);
  while (touched(static_cast<std::size_t>(i)).parent >= 0) {
    i = touched(static_cast<std::size_t>(i)).parent;
    const Cell c = grid_->cellOfPaddedIndex(static_cast<std::size_t>(i));
    const int dx = sign(c.x - prev.x);
    const int dy = sign(c.y - prev.y);
    Cell step = prev;
    while (step != c) {
      step.x += dx;
      step.y += dy;
      out.push_back(step);
    }
    prev = c;
  }
  std::reverse(out.begin(), out.end());
}

}  // namespace usv::planner
