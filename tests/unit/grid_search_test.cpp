#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "usv/planner/grid_search.hpp"
#include "usv/planner/planner.hpp"
#include "usv/planner/shared_grid.hpp"

using namespace usv::planner;
namespace geom = usv::geom;

namespace {

OccupancyGrid fromRows(const std::vector<std::string>& rows) {
  OccupancyGrid g(static_cast<int>(rows.front().size()), static_cast<int>(rows.size()), 1.0, {0, 0});
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x)
      g.setBlocked({x, y}, rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] == '#');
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
  const std::vector<geom::Obstacle> poly{geom::Obstacle("p", geom::Polygon({{2, 2}, {7, 3}, {5, 8}, {4, 4}}), 0.7)};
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

namespace {

// A grid of the given size with about `fraction` of its cells blocked, in blobs and
// single cells, sized so rows and columns cross 64-bit word boundaries.
OccupancyGrid randomGrid(int width, int height, double fraction, unsigned seed) {
  OccupancyGrid g(width, height, 1.0, {0, 0});
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, width - 1);
  std::uniform_int_distribution<int> y(0, height - 1);
  const int target = static_cast<int>(fraction * width * height);
  for (int n = 0; n < target;) {
    const Cell c{x(rng), y(rng)};
    const int size = static_cast<int>(rng() % 4);
    for (int dy = 0; dy <= size; ++dy) {
      for (int dx = 0; dx <= size; ++dx) {
        if (g.inside({c.x + dx, c.y + dy})) {
          g.setBlocked({c.x + dx, c.y + dy}, true);
          ++n;
        }
      }
    }
  }
  return g;
}

// The jump-point ray by definition, one cell at a time (what the per-cell jump tables held).
int referenceStraightRun(const OccupancyGrid& g, Cell c, int dx, int dy) {
  const int sx = dy != 0 ? 1 : 0;  // the two side directions
  const int sy = dx != 0 ? 1 : 0;
  for (int n = 1;; ++n) {
    const Cell q{c.x + n * dx, c.y + n * dy};
    if (g.blocked(q)) return -(n - 1);
    const bool forced = (g.blocked({q.x - dx + sx, q.y - dy + sy}) && !g.blocked({q.x + sx, q.y + sy})) ||
                        (g.blocked({q.x - dx - sx, q.y - dy - sy}) && !g.blocked({q.x - sx, q.y - sy}));
    if (forced) return n;
  }
}

}  // namespace

TEST(Grid, RowAndColumnBitsAgree) {
  OccupancyGrid g = randomGrid(131, 70, 0.2, 3);
  for (int y = -1; y <= g.height(); ++y) {
    for (int x = -1; x <= g.width(); ++x) {
      const bool by_row = g.blockedPadded(x + 1, y + 1);
      const bool by_column = (g.columnBits(x + 1)[(y + 1) >> 6] >> ((y + 1) & 63)) & 1u;
      ASSERT_EQ(by_row, by_column) << x << "," << y;
      ASSERT_EQ(by_row, g.blocked({x, y}));
    }
  }
  g.setBlocked({64, 63}, true);
  EXPECT_TRUE(g.blocked({64, 63}));
  g.setBlocked({64, 63}, false);
  EXPECT_FALSE(g.blocked({64, 63}));
  const OccupancyGrid copy = g;
  OccupancyGrid moved = OccupancyGrid(g);
  EXPECT_EQ(copy.blockedCount(), g.blockedCount());
  EXPECT_EQ(moved.blockedCount(), g.blockedCount());
  EXPECT_LE(g.storageBytes(), g.cellCount() / 2);  // 2 bits a cell plus the border
}

TEST(GridSearch, StraightRunsMatchTheDefinition) {
  for (unsigned seed : {1u, 2u}) {
    const OccupancyGrid g = randomGrid(150, 131, seed == 1 ? 0.08 : 0.3, seed);
    const GridSearch search(g);
    const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        if (g.blocked({x, y})) continue;
        for (const auto& d : dirs) {
          ASSERT_EQ(search.straightRun({x, y}, d[0], d[1]), referenceStraightRun(g, {x, y}, d[0], d[1]))
              << "cell " << x << "," << y << " direction " << d[0] << "," << d[1];
        }
      }
    }
  }
}

TEST(GridSearch, StraightRunsSkipQuietWordsExactly) {
  // A wide, sparse grid: long runs of free words that the scans skip in blocks, with
  // obstacles and single cells at word edges (bits 0 and 63) where skipping could go wrong.
  OccupancyGrid g = randomGrid(3000, 200, 0.002, 4);
  for (int y = 10; y < 190; y += 37) {
    g.setBlocked({62, y}, true);        // padded x 63: the last bit of word 0
    g.setBlocked({1023, y + 1}, true);  // padded x 1024: the first bit of word 16
    g.setBlocked({2047, y + 3}, true);
  }
  const GridSearch search(g);
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> x(0, g.width() - 1);
  std::uniform_int_distribution<int> y(0, g.height() - 1);
  const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int k = 0; k < 6000; ++k) {
    // Rows next to the edge cells, and anywhere.
    const Cell c = k % 2 ? Cell{x(rng), y(rng)} : Cell{x(rng), 9 + 37 * (k % 5) + (k / 2) % 5};
    if (!g.inside(c) || g.blocked(c)) continue;
    for (const auto& d : dirs) {
      ASSERT_EQ(search.straightRun(c, d[0], d[1]), referenceStraightRun(g, c, d[0], d[1]))
          << "cell " << c.x << "," << c.y << " direction " << d[0] << "," << d[1];
    }
  }
}

TEST(GridSearch, RandomGridsOptimalAndStateReused) {
  const OccupancyGrid g = randomGrid(200, 90, 0.25, 9);
  GridSearch reused(g);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> x(0, g.width() - 1);
  std::uniform_int_distribution<int> y(0, g.height() - 1);
  int found = 0;
  for (int k = 0; k < 60; ++k) {
    const Cell s{x(rng), y(rng)};
    const Cell t{x(rng), y(rng)};
    SearchOptions o;
    o.algorithm = SearchAlgorithm::kAStar;
    const SearchResult ra = reused.search(s, t, o);
    o.algorithm = SearchAlgorithm::kJumpPoint;
    const SearchResult rj = reused.search(s, t, o);
    GridSearch fresh(g);
    const SearchResult rf = fresh.search(s, t, o);
    ASSERT_EQ(ra.status, rj.status);
    ASSERT_EQ(rj.status, rf.status);
    // A searcher that ran other queries before returns exactly what a new one does.
    EXPECT_EQ(rj.cells, rf.cells);
    EXPECT_EQ(rj.expanded, rf.expanded);
    if (ra.status != SearchStatus::kFound) continue;
    ++found;
    EXPECT_NEAR(ra.cost_cells, rj.cost_cells, 1e-9);
    EXPECT_NEAR(checkedLength(g, rj.cells), rj.cost_cells, 1e-9);
  }
  EXPECT_GT(found, 20);
}

TEST(GridSearch, JumpPointStateFollowsTheSearchNotTheMap) {
  // 2000 x 2000 cells with a few walls: a corner-to-corner jump-point query touches a few
  // tiles, so its state is far below one byte a cell (a dense node array took 24).
  OccupancyGrid g(2000, 2000, 1.0, {0, 0});
  for (int k = 1; k < 8; ++k) {
    for (int y = 0; y < 1900; ++y) g.setBlocked({k * 250, k % 2 ? y : 1999 - y}, true);
  }
  GridSearch search(g);
  SearchOptions o;
  const SearchResult r = search.search({0, 0}, {1999, 1999}, o);
  ASSERT_EQ(r.status, SearchStatus::kFound);
  EXPECT_NEAR(checkedLength(g, r.cells), r.cost_cells, 1e-9);
  EXPECT_LT(search.stateBytes(), g.cellCount() / 8);
}

namespace {

// A fresh directory for grid files, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() / ("usv_grid_test_" + std::to_string(getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

const geom::Aabb kMapBounds{{0, 0}, {130, 70}};
std::vector<geom::Obstacle> mapShapes() {
  return {geom::Obstacle("c", geom::Circle{{40.0, 30.0}, 12.0}, 2.0),
          geom::Obstacle("p", geom::Polygon({{70, 10}, {100, 20}, {90, 55}, {75, 40}}), 1.5)};
}

bool sameCells(const OccupancyGrid& a, const OccupancyGrid& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = -1; y <= a.height(); ++y) {
    for (int x = -1; x <= a.width(); ++x) {
      if (a.blocked({x, y}) != b.blocked({x, y})) return false;
    }
  }
  return a.resolution_m() == b.resolution_m() && a.origin_m().x == b.origin_m().x && a.origin_m().y == b.origin_m().y;
}

}  // namespace

TEST(SharedGrid, BuiltOnceThenMappedAndRebuiltWhenCorrupt) {
  const TempDir dir;
  const auto shapes = mapShapes();
  const std::uint64_t key = sharedGridKey(kMapBounds, shapes, 0.5);
  const OccupancyGrid expected = OccupancyGrid::rasterise(kMapBounds, shapes, 0.5);
  int builds = 0;
  auto build = [&] {
    ++builds;
    return OccupancyGrid::rasterise(kMapBounds, shapes, 0.5);
  };
  SharedGrid first = openSharedGrid(dir.path.string(), key, build);
  EXPECT_TRUE(first.built);
  EXPECT_TRUE(first.rebuilt_because.empty());
  EXPECT_TRUE(first.grid.readOnly());
  EXPECT_THROW(first.grid.setBlocked({0, 0}, true), std::logic_error);
  EXPECT_TRUE(sameCells(first.grid, expected));
  EXPECT_EQ(checkSharedGridFile(first.file, key), "");
  const SharedGrid second = openSharedGrid(dir.path.string(), key, build);
  EXPECT_FALSE(second.built);
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(second.file, first.file);
  EXPECT_TRUE(sameCells(second.grid, expected));

  // Another map (one shape moved by 1 mm, or another resolution) has another key.
  auto moved = shapes;
  moved[0] = geom::Obstacle("c", geom::Circle{{40.001, 30.0}, 12.0}, 2.0);
  EXPECT_NE(sharedGridKey(kMapBounds, moved, 0.5), key);
  EXPECT_NE(sharedGridKey(kMapBounds, shapes, 1.0), key);
  EXPECT_EQ(checkSharedGridFile(first.file, key + 1), "another map's key");

  // A flipped bit in the grid file: detected and rebuilt.
  {
    std::fstream f(first.file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  EXPECT_EQ(checkSharedGridFile(first.file, key), "checksum mismatch (corrupt)");
  const SharedGrid repaired = openSharedGrid(dir.path.string(), key, build);
  EXPECT_TRUE(repaired.built);
  EXPECT_EQ(repaired.rebuilt_because, "checksum mismatch (corrupt)");
  EXPECT_TRUE(sameCells(repaired.grid, expected));
  // A truncated file.
  std::filesystem::resize_file(first.file, 1000);
  const SharedGrid again = openSharedGrid(dir.path.string(), key, build);
  EXPECT_EQ(again.rebuilt_because, "truncated or wrong size");
  EXPECT_EQ(builds, 3);
  // A directory others may write to is refused.
  const std::filesystem::path open_dir = dir.path / "open";
  std::filesystem::create_directory(open_dir);
  std::filesystem::permissions(open_dir, std::filesystem::perms::all);
  EXPECT_THROW(openSharedGrid(open_dir.string(), key, build), std::runtime_error);
  // An unusable directory is an error naming it.
  try {
    openSharedGrid("/proc/usv-no-such-dir", key, build);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/usv-no-such-dir"), std::string::npos) << e.what();
  }
}

TEST(SharedGrid, ConcurrentProcessesBuildItOnce) {
  const TempDir dir;
  const auto shapes = mapShapes();
  const std::uint64_t key = sharedGridKey(kMapBounds, shapes, 0.25);
  const OccupancyGrid expected = OccupancyGrid::rasterise(kMapBounds, shapes, 0.25);
  std::vector<pid_t> children;
  for (int k = 0; k < 6; ++k) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // Exit status: 10 built, 11 mapped what another built, 1 wrong grid, 2 error.
      int code = 2;
      try {
        const SharedGrid g =
            openSharedGrid(dir.path.string(), key, [&] { return OccupancyGrid::rasterise(kMapBounds, shapes, 0.25); });
        code = !sameCells(g.grid, expected) ? 1 : g.built ? 10 : 11;
      } catch (...) {}
      _exit(code);
    }
    children.push_back(pid);
  }
  int built = 0;
  int mapped = 0;
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 10 || code == 11) << "child exit " << code;
    built += code == 10;
    mapped += code == 11;
  }
  EXPECT_EQ(built, 1);
  EXPECT_EQ(mapped, 5);
}

TEST(SharedGrid, PlannerOnASharedGridPlansExactlyAsOnAPrivateOne) {
  const TempDir dir;
  const auto shapes = mapShapes();
  PlannerConfig config;
  config.turning_radius_m = 8.0;
  config.smoothing_square_half_side_m = 4.0;
  config.budget_ms = 10000.0;
  PlannerOptions shared_options;
  shared_options.share_grid_min_cells = 0;
  shared_options.shared_grid_dir = dir.path.string();
  PlannerOptions private_options;
  private_options.share_grid_min_cells = static_cast<std::size_t>(-1);
  Planner shared(kMapBounds, shapes, shapes, config, shared_options);
  Planner alone(kMapBounds, shapes, shapes, config, private_options);
  EXPECT_FALSE(shared.sharedGridFile().empty());
  EXPECT_TRUE(shared.grid().readOnly());
  EXPECT_TRUE(alone.sharedGridFile().empty());
  EXPECT_TRUE(sameCells(shared.grid(), alone.grid()));
  PlanRequest q;
  q.start = {5, 5};
  q.goal = {125, 65};
  const PlanResult a = shared.plan(q);
  const PlanResult b = alone.plan(q);
  ASSERT_EQ(a.status, PlanStatus::kFound) << a.message;
  EXPECT_EQ(a.grid_path.size(), b.grid_path.size());
  EXPECT_EQ(a.polyline.size(), b.polyline.size());
  EXPECT_EQ(a.metrics.length_m, b.metrics.length_m);
  // A directory that cannot be used leaves the planner working on a private grid, saying why.
  PlannerOptions bad = shared_options;
  bad.shared_grid_dir = "/proc/usv-no-such-dir";
  Planner fallback(kMapBounds, shapes, shapes, config, bad);
  EXPECT_TRUE(fallback.sharedGridFile().empty());
  EXPECT_NE(fallback.sharedGridNote().find("private"), std::string::npos) << fallback.sharedGridNote();
  EXPECT_EQ(fallback.plan(q).metrics.length_m, b.metrics.length_m);
}
