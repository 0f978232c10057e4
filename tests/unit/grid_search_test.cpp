#include <gtest/gtest.h>

#include <cmath>

#include "usv/planner/grid_search.hpp"

using namespace usv::planner;
namespace geom = usv::geom;

namespace {

OccupancyGrid fromRows(const std::vector<std::string>& rows) {
  OccupancyGrid g(static_cast<int>(rows.front().size()), static_cast<int>(rows.size()), 1.0, {0, 0});
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) g.setBlocked({x, y}, rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] == '#');
  }
  return g;
}

// Checks that consecutive cells are legal 8-connected moves and sums their cost.
double checkedLength(const OccupancyGrid& g, const std::vector<Cell>& cells) {
  double length = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_TRUE(g.isFree(cells[i]));
    if (i == 0) continue;
    const int dx = cells[i].x - cells[i - 1].x;
    const int dy = cells[i].y - cells[i - 1].y;
    EXPECT_LE(std::abs(dx), 1);
    EXPECT_LE(std::abs(dy), 1);
    EXPECT_FALSE(dx == 0 && dy == 0);
    if (dx != 0 && dy != 0) {
      EXPECT_TRUE(g.isFree({cells[i - 1].x + dx, cells[i - 1].y})) << "corner cut";
      EXPECT_TRUE(g.isFree({cells[i - 1].x, cells[i - 1].y + dy})) << "corner cut";
      length += std::sqrt(2.0);
    } else {
      length += 1.0;
    }
  }
  return length;
}

const SearchAlgorithm kBoth[] = {SearchAlgorithm::kAStar, SearchAlgorithm::kJumpPoint};

}  // namespace

TEST(GridSearch, StraightAndDiagonalInOpenGrid) {
  OccupancyGrid g(20, 20, 1.0, {0, 0});
  GridSearch search(g);
  for (SearchAlgorithm a : kBoth) {
    SearchOptions o;
    o.algorithm = a;
    SearchResult r = search.search({0, 0}, {10, 0}, o);
    ASSERT_EQ(r.status, SearchStatus::kFound);
    EXPECT_DOUBLE_EQ(r.cost_cells, 10.0);
    EXPECT_NEAR(checkedLength(g, r.cells), r.cost_cells, 1e-9);
    r = search.search({0, 0}, {7, 3}, o);
    ASSERT_EQ(r.status, SearchStatus::kFound);
    EXPECT_NEAR(r.cost_cells, 4.0 + 3.0 * std::sqrt(2.0), 1e-12);
    EXPECT_EQ(r.cells.front(), (Cell{0, 0}));
    EXPECT_EQ(r.cells.back(), (Cell{7, 3}));
  }
}

TEST(GridSearch, NoCornerCutting) {
  // The only gap is diagonal: without corner cutting the goal is unreachable.
  const OccupancyGrid g = fromRows({
      "..#..",
      "..#..",
      "###..",
      ".....",
  });
  // (1,1) -> (3,3) needs passing the diagonal between (2,1)# and (1,2)#: not allowed.
  GridSearch search(g);
  for (SearchAlgorithm a : kBoth) {
    SearchOptions o;
    o.algorithm = a;
    EXPECT_EQ(search.search({1, 1}, {3, 3}, o).status, SearchStatus::kUnreachable);
  }
}

TEST(GridSearch, EveryStatus) {
  const OccupancyGrid g = fromRows({
      ".....#....",
      ".....#....",
      ".....#....",
      ".....#....",
  });
  GridSearch search(g);
  for (SearchAlgorithm a : kBoth) {
    SearchOptions o;
    o.algorithm = a;
    EXPECT_EQ(search.search({5, 0}, {0, 0}, o).status, SearchStatus::kStartBlocked);
    EXPECT_EQ(search.search({0, 0}, {5, 1}, o).status, SearchStatus::kGoalBlocked);
    EXPECT_EQ(search.search({-1, 0}, {0, 0}, o).status, SearchStatus::kStartBlocked);
    EXPECT_EQ(search.search({0, 0}, {10, 0}, o).status, SearchStatus::kGoalBlocked);
    EXPECT_EQ(search.search({0, 0}, {9, 3}, o).status, SearchStatus::kUnreachable);
    SearchOptions zero = o;
    zero.limits.max_expansions = 0;
    EXPECT_EQ(search.search({0, 0}, {4, 3}, zero).status, SearchStatus::kBudgetExhausted);
    SearchOptions stop = o;
    stop.limits.should_stop = [] { return true; };
    EXPECT_EQ(search.search({0, 0}, {4, 3}, stop).status, SearchStatus::kBudgetExhausted);
    // And the searcher still works after aborted queries.
    const SearchResult r = search.search({0, 0}, {4, 3}, o);
    EXPECT_EQ(r.status, SearchStatus::kFound);
    EXPECT_NEAR(r.cost_cells, 1.0 + 3.0 * std::sqrt(2.0), 1e-12);
  }
}

TEST(GridSearch, AroundAWallBothAlgorithmsAgree) {
  const OccupancyGrid g = fromRows({
      "..........",
      "..######..",
      ".......#..",
      ".#####.#..",
      ".#.....#..",
      ".#.#####..",
      "..........",
  });
  GridSearch search(g);
  for (int sx = 0; sx < g.width(); ++sx) {
    for (int gy = 0; gy < g.height(); ++gy) {
      const Cell s{sx, 0};
      const Cell t{2, gy};
      if (g.blocked(s) || g.blocked(t)) continue;
      SearchOptions o;
      o.algorithm = SearchAlgorithm::kAStar;
      const SearchResult ra = search.search(s, t, o);
      o.algorithm = SearchAlgorithm::kJumpPoint;
      const SearchResult rj = search.search(s, t, o);
      ASSERT_EQ(ra.status, rj.status);
      if (ra.status != SearchStatus::kFound) continue;
      EXPECT_NEAR(ra.cost_cells, rj.cost_cells, 1e-9) << sx << " " << gy;
      EXPECT_NEAR(checkedLength(g, rj.cells), rj.cost_cells, 1e-9);
      EXPECT_LE(rj.expanded, ra.expanded);
    }
  }
}

TEST(Grid, ConservativeRasterisation) {
  // A circle of radius 2.3 about (5, 5): every cell it touches is blocked, and every free
  // cell is clear of it.
  const std::vector<geom::Obstacle> obstacles{geom::Obstacle("c", geom::Circle{{5.0, 5.0}, 2.0}, 0.3)};
  const OccupancyGrid g = OccupancyGrid::rasterise({{0, 0}, {10, 10}}, obstacles, 0.5);
  EXPECT_EQ(g.width(), 20);
  EXPECT_EQ(g.height(), 20);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const geom::Aabb box = g.cellBox({x, y});
      const geom::Vec2 q{std::clamp(5.0, box.min.x, box.max.x), std::clamp(5.0, box.min.y, box.max.y)};
      const bool touches = geom::distance(q, {5.0, 5.0}) <= 2.3;
      EXPECT_EQ(g.blocked({x, y}), touches) << x << "," << y;
    }
  }
  // A polygon with inflation: the same invariant, checked against the exact distance.
  const std::vector<geom::Obstacle> poly{
      geom::Obstacle("p", geom::Polygon({{2, 2}, {7, 3}, {5, 8}, {4, 4}}), 0.7)};
  const OccupancyGrid gp = OccupancyGrid::rasterise({{0, 0}, {10.3, 10}}, poly, 0.25);
  EXPECT_EQ(gp.width(), 42);  // the last column reaches past 10.3 m: blocked
  for (int y = 0; y < gp.height(); ++y) EXPECT_TRUE(gp.blocked({41, y}));
  for (int y = 0; y < gp.height(); ++y) {
    for (int x = 0; x < 41; ++x) {
      const geom::Aabb box = gp.cellBox({x, y});
      const geom::Polygon square({box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}});
      const bool touches = geom::distance(*poly[0].polygon(), square) <= 0.7;
      EXPECT_EQ(gp.blocked({x, y}), touches) << x << "," << y;
    }
  }
}

TEST(Grid, CellLookup) {
  const OccupancyGrid g(10, 5, 2.0, {-10, -5});
  EXPECT_EQ(*g.cellOf({-10, -5}), (Cell{0, 0}));
  EXPECT_EQ(*g.cellOf({9.99, 4.99}), (Cell{9, 4}));
  EXPECT_FALSE(g.cellOf({10.0, 0.0}).has_value());
  EXPECT_FALSE(g.cellOf({0.0, -5.01}).has_value());
  EXPECT_DOUBLE_EQ(g.centre({0, 0}).x, -9.0);
  EXPECT_TRUE(g.blocked({-1, 0}));
  EXPECT_TRUE(g.blocked({10, 0}));
}
