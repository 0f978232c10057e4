#include "usv/planner/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace usv::planner {

std::size_t OccupancyGrid::bitWords(int width, int height) {
  const std::size_t row_words = (static_cast<std::size_t>(width) + 2 + 63) / 64;
  const std::size_t column_words = (static_cast<std::size_t>(height) + 2 + 63) / 64;
  return row_words * (static_cast<std::size_t>(height) + 2) + column_words * (static_cast<std::size_t>(width) + 2);
}

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, geom::Vec2 origin_m)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("grid size must be positive");
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution must be finite and > 0");
  }
  if (!geom::isFinite(origin_m)) throw std::invalid_argument("grid origin must be finite");
  if (static_cast<double>(width + 2) * static_cast<double>(height + 2) > 2.0e9) {
    throw std::invalid_argument("grid too large for 32-bit cell indices");
  }
  row_words_ = (width + 2 + 63) / 64;
  column_words_ = (height + 2 + 63) / 64;
  // Everything blocked (the border, the bits past it), then the grid's cells freed.
  owned_.assign(bitWords(width, height), ~std::uint64_t{0});
  bindOwned();
  std::uint64_t* rows = owned_.data();
  std::uint64_t* columns = rows + static_cast<std::size_t>(row_words_) * static_cast<std::size_t>(height + 2);
  auto clearRange = [](std::uint64_t* line, int from, int to) {  // bits [from, to)
    for (int b = from; b < to; ++b) line[b >> 6] &= ~(std::uint64_t{1} << (b & 63));
  };
  for (int py = 1; py <= height; ++py) clearRange(rows + static_cast<std::size_t>(py) * row_words_, 1, width + 1);
  for (int px = 1; px <= width; ++px) clearRange(columns + static_cast<std::size_t>(px) * column_words_, 1, height + 1);
}

OccupancyGrid OccupancyGrid::view(int width, int height, double resolution_m, geom::Vec2 origin_m,
                                  std::shared_ptr<const void> keep_alive, const std::uint64_t* bits) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("grid size must be positive");
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution must be finite and > 0");
  }
  if (!keep_alive || !bits) throw std::invalid_argument("grid view needs its memory");
  OccupancyGrid g;
  g.width_ = width;
  g.height_ = height;
  g.resolution_m_ = resolution_m;
  g.origin_m_ = origin_m;
  g.row_words_ = (width + 2 + 63) / 64;
  g.column_words_ = (height + 2 + 63) / 64;
  g.keep_alive_ = std::move(keep_alive);
  g.rows_ = bits;
  g.columns_ = bits + static_cast<std::size_t>(g.row_words_) * static_cast<std::size_t>(height + 2);
  return g;
}

void OccupancyGrid::bindOwned() {
  if (keep_alive_) return;
  rows_ = owned_.empty() ? nullptr : owned_.data();
  columns_ =
      owned_.empty() ? nullptr : rows_ + static_cast<std::size_t>(row_words_) * static_cast<std::size_t>(height_ + 2);
}

OccupancyGrid::OccupancyGrid(const OccupancyGrid& o)
    : width_(o.width_),
      height_(o.height_),
      resolution_m_(o.resolution_m_),
      origin_m_(o.origin_m_),
      row_words_(o.row_words_),
      column_words_(o.column_words_),
      owned_(o.owned_),
      keep_alive_(o.keep_alive_),
      rows_(o.rows_),
      columns_(o.columns_) {
  bindOwned();
}

OccupancyGrid::OccupancyGrid(OccupancyGrid&& o) noexcept
    : width_(o.width_),
      height_(o.height_),
      resolution_m_(o.resolution_m_),
      origin_m_(o.origin_m_),
      row_words_(o.row_words_),
      column_words_(o.column_words_),
      owned_(std::move(o.owned_)),
      keep_alive_(std::move(o.keep_alive_)),
      rows_(o.rows_),
      columns_(o.columns_) {
  bindOwned();
  o = OccupancyGrid();
}

OccupancyGrid& OccupancyGrid::operator=(const OccupancyGrid& o) {
  if (this != &o) {
    OccupancyGrid copy(o);
    *this = std::move(copy);
  }
  return *this;
}

OccupancyGrid& OccupancyGrid::operator=(OccupancyGrid&& o) noexcept {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  resolution_m_ = o.resolution_m_;
  origin_m_ = o.origin_m_;
  row_words_ = o.row_words_;
  column_words_ = o.column_words_;
  owned_ = std::move(o.owned_);
  keep_alive_ = std::move(o.keep_alive_);
  rows_ = o.rows_;
  columns_ = o.columns_;
  bindOwned();
  o.width_ = o.height_ = o.row_words_ = o.column_words_ = 0;
  o.owned_.clear();
  o.keep_alive_.reset();
  o.rows_ = o.columns_ = nullptr;
  return *this;
}

void OccupancyGrid::setBlocked(Cell c, bool is_blocked) {
  if (!inside(c)) throw std::out_of_range("cell outside the grid");
  if (keep_alive_) throw std::logic_error("grid is a read-only view (shared grid file)");
  const int px = c.x + 1;
  const int py = c.y + 1;
  std::uint64_t* rows = owned_.data();
  std::uint64_t* columns = rows + static_cast<std::size_t>(row_words_) * static_cast<std::size_t>(height_ + 2);
  std::uint64_t& rw = rows[static_cast<std::size_t>(py) * row_words_ + static_cast<std::size_t>(px >> 6)];
  std::uint64_t& cw = columns[static_cast<std::size_t>(px) * column_words_ + static_cast<std::size_t>(py >> 6)];
  const std::uint64_t rb = std::uint64_t{1} << (px & 63);
  const std::uint64_t cb = std::uint64_t{1} << (py & 63);
  if (is_blocked) {
    rw |= rb;
    cw |= cb;
  } else {
    rw &= ~rb;
    cw &= ~cb;
  }
}

std::size_t OccupancyGrid::blockedCount() const {
  std::size_t n = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) n += blockedPadded(x + 1, y + 1) ? 1 : 0;
  }
  return n;
}

std::optional<Cell> OccupancyGrid::cellOf(geom::Vec2 p) const {
  if (!geom::isFinite(p)) return std::nullopt;
  const double fx = std::floor((p.x - origin_m_.x) / resolution_m_);
  const double fy = std::floor((p.y - origin_m_.y) / resolution_m_);
  if (fx < 0.0 || fy < 0.0 || fx >= width_ || fy >= height_) return std::nullopt;
  return Cell{static_cast<int>(fx), static_cast<int>(fy)};
}

geom::Aabb OccupancyGrid::cellBox(Cell c) const {
  const geom::Vec2 lo{origin_m_.x + c.x * resolution_m_, origin_m_.y + c.y * resolution_m_};
  return {lo, lo + geom::Vec2{resolution_m_, resolution_m_}};
}

double signedDistance(const geom::Obstacle& obstacle, geom::Vec2 p) {
  double core = 0.0;
  if (const geom::Circle* c = obstacle.circle()) {
    core = geom::distance(c->centre, p) - c->radius_m;
  } else {
    const geom::Polygon& poly = *obstacle.polygon();
    double edge = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < poly.size(); ++i) edge = std::min(edge, geom::distance(poly.edge(i), p));
    core = poly.contains(p) ? -edge : edge;
  }
  return core - obstacle.inflation_m();
}

bool boxTouches(const geom::Obstacle& obstacle, const geom::Aabb& box) {
  // A tiny slack keeps the test conservative against rounding.
  constexpr double kSlack = 1e-9;
  if (const geom::Circle* c = obstacle.circle()) {
    const geom::Vec2 q{std::clamp(c->centre.x, box.min.x, box.max.x), std::clamp(c->centre.y, box.min.y, box.max.y)};
    return geom::distance(q, c->centre) <= c->radius_m + obstacle.inflation_m() + kSlack;
  }
  const geom::Polygon square({box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}});
  return geom::distance(*obstacle.polygon(), square) <= obstacle.inflation_m() + kSlack;
}

namespace {

// Marks every cell of the tile [x0, x1) x [y0, y1) that touches the obstacle. A tile whose
// centre is far enough outside (or inside) is settled as a whole; others are split.
void rasteriseTile(OccupancyGrid& grid, const geom::Obstacle& obstacle, int x0, int y0, int x1, int y1) {
  const double res = grid.resolution_m();
  const geom::Vec2 lo = grid.cellBox({x0, y0}).min;
  const geom::Vec2 hi = grid.cellBox({x1 - 1, y1 - 1}).max;
  const geom::Vec2 mid = (lo + hi) * 0.5;
  const double half_diagonal = 0.5 * geom::distance(lo, hi);
  const double sd = signedDistance(obstacle, mid);
  constexpr double kSlack = 1e-9;
  if (sd > half_diagonal + kSlack) return;  // no point of the tile reaches the shape
  if (sd < -half_diagonal) {                // the whole tile is inside
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) grid.setBlocked({x, y}, true);
    }
    return;
  }
  if (x1 - x0 == 1 && y1 - y0 == 1) {
    // One cell. Inside or within the inscribed circle's reach: it touches for sure.
    if (sd <= 0.5 * res || boxTouches(obstacle, grid.cellBox({x0, y0}))) grid.setBlocked({x0, y0}, true);
    return;
  }
  const int xm = x1 - x0 > 1 ? (x0 + x1) / 2 : x1;
  const int ym = y1 - y0 > 1 ? (y0 + y1) / 2 : y1;
  rasteriseTile(grid, obstacle, x0, y0, xm, ym);
  if (xm < x1) rasteriseTile(grid, obstacle, xm, y0, x1, ym);
  if (ym < y1) rasteriseTile(grid, obstacle, x0, ym, xm, y1);
  if (xm < x1 && ym < y1) rasteriseTile(grid, obstacle, xm, ym, x1, y1);
}

}  // namespace

OccupancyGrid OccupancyGrid::rasterise(const geom::Aabb& bounds, const std::vector<geom::Obstacle>& obstacles,
                                       double resolution_m) {
  if (!geom::isFinite(bounds.min) || !geom::isFinite(bounds.max) || !(bounds.max.x > bounds.min.x) ||
      !(bounds.max.y > bounds.min.y)) {
    throw std::invalid_argument("map bounds must be a finite box with max > min");
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution must be finite and > 0");
  }
  const double cells_x = std::ceil((bounds.max.x - bounds.min.x) / resolution_m - 1e-9);
  const double cells_y = std::ceil((bounds.max.y - bounds.min.y) / resolution_m - 1e-9);
  if (cells_x * cells_y > 2.0e8) throw std::invalid_argument("grid would exceed 2e8 cells; use coarser cells");
  OccupancyGrid grid(static_cast<int>(cells_x), static_cast<int>(cells_y), resolution_m, bounds.min);

  // Cells that reach past the bounds (the last row or column when the extent is not a
  // multiple of the resolution) are outside the map: blocked.
  // A cell's box reaches past the bounds by its column or by its row alone.
  std::vector<bool> column_past(static_cast<std::size_t>(grid.width()));
  for (int x = 0; x < grid.width(); ++x)
    column_past[static_cast<std::size_t>(x)] = grid.cellBox({x, 0}).max.x > bounds.max.x + 1e-9;
  for (int y = 0; y < grid.height(); ++y) {
    const bool row_past = grid.cellBox({0, y}).max.y > bounds.max.y + 1e-9;
    for (int x = 0; x < grid.width(); ++x) {
      if (row_past || column_past[static_cast<std::size_t>(x)]) grid.setBlocked({x, y}, true);
    }
  }
  for (const geom::Obstacle& o : obstacles) {
    const geom::Aabb box = o.boundingBox();
    const double res = resolution_m;
    const int x0 = std::max(0, static_cast<int>(std::floor((box.min.x - bounds.min.x) / res)) - 1);
    const int y0 = std::max(0, static_cast<int>(std::floor((box.min.y - bounds.min.y) / res)) - 1);
    const int x1 = std::min(grid.width(), static_cast<int>(std::ceil((box.max.x - bounds.min.x) / res)) + 1);
    const int y1 = std::min(grid.height(), static_cast<int>(std::ceil((box.max.y - bounds.min.y) / res)) + 1);
    if (x0 >= x1 || y0 >= y1) continue;
    rasteriseTile(grid, o, x0, y0, x1, y1);
  }
  return grid;
}

}  // namespace usv::planner
