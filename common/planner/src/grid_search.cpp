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
// Direction index for the straight-jump tables.
inline int straightIndex(int dx, int dy) { return dx > 0 ? 0 : dx < 0 ? 1 : dy > 0 ? 2 : 3; }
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

GridSearch::GridSearch(const OccupancyGrid& grid)
    : grid_(&grid), blocked_(grid.paddedData()), stride_(grid.stride()), nodes_(grid.paddedSize()) {
  heap_.reserve(1024);
}

void GridSearch::beginQuery() {
  ++generation_;
  if (generation_ == 0) {  // wrapped: every stamp could collide, clear them once
    for (Node& n : nodes_) n.stamp = 0;
    generation_ = 1;
  }
  heap_.clear();
}

GridSearch::Node& GridSearch::node(std::size_t i) {
  Node& n = nodes_[i];
  if (n.stamp != generation_) {
    n.stamp = generation_;
    n.g = kInf;
    n.parent = -1;
    n.heap = kNew;
  }
  return n;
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
    nodes_[static_cast<std::size_t>(heap_[pos].node)].heap = static_cast<std::int32_t>(pos);
    pos = parent;
  }
  heap_[pos] = e;
  nodes_[static_cast<std::size_t>(e.node)].heap = static_cast<std::int32_t>(pos);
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
    nodes_[static_cast<std::size_t>(heap_[pos].node)].heap = static_cast<std::int32_t>(pos);
    pos = child;
  }
  heap_[pos] = e;
  nodes_[static_cast<std::size_t>(e.node)].heap = static_cast<std::int32_t>(pos);
}

void GridSearch::push(std::size_t i, double g, std::size_t parent) {
  Node& n = node(i);
  if (n.heap == kClosed || g >= n.g) return;
  n.g = g;
  n.parent = static_cast<std::int32_t>(parent);
  const double f = g + heuristic(i);
  if (n.heap == kNew) {
    heap_.push_back({f, g, static_cast<std::int32_t>(i)});
    siftUp(heap_.size() - 1);
  } else {
    const std::size_t pos = static_cast<std::size_t>(n.heap);
    heap_[pos].f = f;
    heap_[pos].g = g;
    siftUp(pos);
  }
}

std::size_t GridSearch::pop() {
  const std::size_t top = static_cast<std::size_t>(heap_.front().node);
  nodes_[top].heap = kClosed;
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
  node(s);
  push(s, 0.0, s);
  nodes_[s].parent = -1;
  bool found = false;
  if (options.algorithm == SearchAlgorithm::kJumpPoint) {
    if (jump_[0].empty()) buildJumpTables();
    found = runJumpPoint(options.limits, result);
  } else {
    found = runAStar(options.limits, result);
  }
  if (found) {
    result.status = SearchStatus::kFound;
    result.cost_cells = nodes_[goal_].g;
    reconstruct(goal_, result);
  }
}

bool GridSearch::runAStar(const SearchLimits& limits, SearchResult& result) {
  const std::int64_t st = stride_;
  const std::int64_t offsets[8] = {1, -1, st, -st, st + 1, st - 1, -st + 1, -st - 1};
  while (!heap_.empty()) {
    if (result.expanded >= limits.max_expansions ||
        (limits.should_stop && result.expanded % limits.poll_every == 0 && limits.should_stop())) {
      result.status = SearchStatus::kBudgetExhausted;
      return false;
    }
    const std::size_t i = pop();
    ++result.expanded;
    if (i == goal_) return true;
    const double g = nodes_[i].g;
    const std::int64_t ii = static_cast<std::int64_t>(i);
    for (int k = 0; k < 8; ++k) {
      const std::int64_t j = ii + offsets[k];
      if (blocked_[j]) continue;
      double cost = 1.0;
      if (k >= 4) {
        // Diagonal: both orthogonal neighbours must be free.
        const std::int64_t dx = (k == 4 || k == 6) ? 1 : -1;
        const std::int64_t dy = (k == 4 || k == 5) ? st : -st;
        if (blocked_[ii + dx] || blocked_[ii + dy]) continue;
        cost = kSqrt2;
      }
      ++result.generated;
      push(static_cast<std::size_t>(j), g + cost, i);
    }
  }
  result.status = SearchStatus::kUnreachable;
  return false;
}

void GridSearch::buildJumpTables() {
  const int w = grid_->width();
  const int h = grid_->height();
  auto blockedAt = [this](int x, int y) { return blocked_[grid_->paddedIndex({x, y})] != 0; };
  // A cell entered moving (dx, dy) straight is a jump point when it has a forced
  // neighbour: a perpendicular cell that is free while the cell behind it is blocked
  // (so that cell could not have been reached diagonally without cutting a corner).
  auto isJumpPoint = [&](int x, int y, int dx, int dy) {
    const int px = dy != 0 ? 1 : 0;
    const int py = dx != 0 ? 1 : 0;
    return (blockedAt(x - dx + px, y - dy + py) && !blockedAt(x + px, y + py)) ||
           (blockedAt(x - dx - px, y - dy - py) && !blockedAt(x - px, y - py));
  };
  const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int k = 0; k < 4; ++k) {
    std::vector<std::int32_t>& table = jump_[k];
    table.assign(grid_->paddedSize(), 0);
    const int dx = dirs[k][0];
    const int dy = dirs[k][1];
    // Sweep against the direction so each cell reads its already-computed successor.
    const int outer = dx != 0 ? h : w;
    const int inner = dx != 0 ? w : h;
    for (int a = 0; a < outer; ++a) {
      for (int b = 0; b < inner; ++b) {
        const int along = (dx + dy > 0) ? inner - 1 - b : b;
        const int x = dx != 0 ? along : a;
        const int y = dx != 0 ? a : along;
        const int nx = x + dx;
        const int ny = y + dy;
        std::int32_t v = 0;
        if (blockedAt(nx, ny)) {
          v = 0;
        } else if (isJumpPoint(nx, ny, dx, dy)) {
          v = 1;
        } else {
          const std::int32_t next = table[grid_->paddedIndex({nx, ny})];
          v = next > 0 ? next + 1 : next - 1;
        }
        table[grid_->paddedIndex({x, y})] = v;
      }
    }
  }
}

std::int64_t GridSearch::jumpStraight(int x, int y, int dx, int dy, int& jx, int& jy) const {
  const std::int32_t v = jump_[straightIndex(dx, dy)][grid_->paddedIndex({x, y})];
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
  const std::int64_t step_x = dx;
  const std::int64_t step_y = dy * stride_;
  std::int64_t i = static_cast<std::int64_t>(grid_->paddedIndex({x, y}));
  const std::int64_t goal = static_cast<std::int64_t>(goal_);
  int tx = 0;
  int ty = 0;
  for (;;) {
    if (blocked_[i + step_x] || blocked_[i + step_y] || blocked_[i + step_x + step_y]) return -1;
    i += step_x + step_y;
    x += dx;
    y += dy;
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
    const std::size_t i = pop();
    ++result.expanded;
    if (i == goal_) return true;
    const Cell c = grid_->cellOfPaddedIndex(i);
    const double g = nodes_[i].g;
    int dirs[8][2];
    int n = 0;
    const std::int32_t parent = nodes_[i].parent;
    auto freeAt = [this](int x, int y) { return blocked_[grid_->paddedIndex({x, y})] == 0; };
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
      const std::int64_t j = (dx != 0 && dy != 0) ? jumpDiagonal(c.x, c.y, dx, dy, jx, jy)
                                                  : jumpStraight(c.x, c.y, dx, dy, jx, jy);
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
  while (nodes_[static_cast<std::size_t>(i)].parent >= 0) {
    i = nodes_[static_cast<std::size_t>(i)].parent;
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
