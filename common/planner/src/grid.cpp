#include "usv/planner/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace usv::planner {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, geom::Vec2 origin_m)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("grid size must be positive");
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution must be finite and > 0");
  }
  if (!geom::isFinite(origin_m)) throw std::invalid_argument("grid origin must be finite");
  cells_.assign(static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2), 1);
  for (int y = 0; y < height; ++y) {
    std::fill_n(cells_.begin() + static_cast<std::ptrdiff_t>(paddedIndex({0, y})), width, std::uint8_t{0});
  }
}

void OccupancyGrid::setBlocked(Cell c, bool is_blocked) {
  if (!inside(c)) throw std::out_of_range("cell outside the grid");
  cells_[paddedIndex(c)] = is_blocked ? 1 : 0;
}

std::size_t OccupancyGrid::blockedCount() const {
  std::size_t n = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) n += cells_[paddedIndex({x, y})];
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
  if (sd < -half_diagonal) {                 // the whole tile is inside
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
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const geom::Aabb box = grid.cellBox({x, y});
      if (box.max.x > bounds.max.x + 1e-9 || box.max.y > bounds.max.y + 1e-9) grid.setBlocked({x, y}, true);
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
