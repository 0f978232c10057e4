#include "usv/planner/visibility_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace usv::planner {

namespace {

constexpr double kEps = 1e-7;

// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
std::vector<geom::Vec2> convexHull(std::vector<geom::Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](geom::Vec2 a, geom::Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<geom::Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && geom::cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && geom::cross(hull[k - 1] - hull[k - 2], pts[i - 1] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// Points on the circle of radius r about c from angle a0 to a1 (counter-clockwise), with
// chords no farther than err from the arc; endpoints included.
void arcPoints(geom::Vec2 c, double r, double a0, double a1, double err, std::vector<geom::Vec2>& out) {
  const double step = r > err ? 2.0 * std::acos(1.0 - err / r) : geom::kPi / 2.0;
  const double sweep = a1 - a0;
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / step)));
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + sweep * i / n;
    out.push_back(c + geom::Vec2{std::cos(a), std::sin(a)} * r);
  }
}

// Parameter interval of the segment a + t (b - a), t in [0, 1], inside the convex ring;
// returns its length in t (0 when it only touches or misses).
double insideLength(const std::vector<geom::Vec2>& ring, geom::Vec2 a, geom::Vec2 b) {
  double t0 = 0.0;
  double t1 = 1.0;
  const geom::Vec2 d = b - a;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Vec2 p = ring[i];
    const geom::Vec2 e = ring[(i + 1) % n] - p;
    // Inside: cross(e, x - p) > 0 for a counter-clockwise ring.
    const double num = geom::cross(e, a - p);
    const double den = geom::cross(e, d);
    const double len = geom::norm(e);
    if (std::abs(den) < 1e-15 * len) {
      if (num <= kEps * len) return 0.0;  // parallel and outside (or on) this edge's line
      continue;
    }
    const double t = -num / den;
    if (den > 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t1 <= t0) return 0.0;
  }
  return t1 - t0;
}

}  // namespace

VisibilityGraph::VisibilityGraph(const std::vector<geom::Obstacle>& obstacles, const geom::Aabb& bounds,
                                 double max_chord_error_m)
    : bounds_(bounds) {
  const double err = std::max(1e-4, max_chord_error_m);
  for (const geom::Obstacle& o : obstacles) {
    const double r = o.inflation_m();
    std::vector<std::vector<geom::Vec2>> rings;
    if (const geom::Circle* c = o.circle()) {
      std::vector<geom::Vec2> pts;
      arcPoints(c->centre, c->radius_m + r, 0.0, 2.0 * geom::kPi, err, pts);
      pts.pop_back();
      rings.push_back(convexHull(pts));
    } else {
      if (r <= err) cores_.push_back({*o.polygon(), o.polygon()->boundingBox()});
      for (const auto& tri : o.polygon()->triangulate()) {
        std::vector<geom::Vec2> pts;
        if (r <= 0.0) {
          pts.assign(tri.begin(), tri.end());
        } else {
          // Triangle grown by the disc: each corner contributes the arc between the
          // outward normals of its two edges.
          for (int k = 0; k < 3; ++k) {
            const geom::Vec2 prev = tri[static_cast<std::size_t>((k + 2) % 3)];
            const geom::Vec2 v = tri[static_cast<std::size_t>(k)];
            const geom::Vec2 next = tri[static_cast<std::size_t>((k + 1) % 3)];
            const double a_in = geom::headingOf(v - prev) - 0.5 * geom::kPi;  // outward normal of prev->v
            double a_out = geom::headingOf(next - v) - 0.5 * geom::kPi;       // outward normal of v->next
            while (a_out < a_in) a_out += 2.0 * geom::kPi;
            arcPoints(v, r, a_in, a_out, err, pts);
          }
        }
        rings.push_back(convexHull(pts));
      }
    }
    for (auto& ring : rings) {
      if (ring.size() < 3) continue;
      Piece piece;
      piece.ring = std::move(ring);
      piece.box = {piece.ring.front(), piece.ring.front()};
      for (const geom::Vec2& p : piece.ring) {
        piece.box.min = {std::min(piece.box.min.x, p.x), std::min(piece.box.min.y, p.y)};
        piece.box.max = {std::max(piece.box.max.x, p.x), std::max(piece.box.max.y, p.y)};
      }
      pieces_.push_back(std::move(piece));
    }
  }
  // Vertices: piece corners inside the map and not inside another piece.
  for (const Piece& piece : pieces_) {
    const std::size_t n = piece.ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const geom::Vec2 p = piece.ring[i];
      if (p.x < bounds.min.x || p.x > bounds.max.x || p.y < bounds.min.y || p.y > bounds.max.y) continue;
      if (insideAnyPiece(p)) continue;
      vertices_.push_back({p, piece.ring[(i + n - 1) % n], piece.ring[(i + 1) % n]});
    }
  }
  adjacency_.assign(vertices_.size(), {});
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    for (std::size_t j = i + 1; j < vertices_.size(); ++j) {
      const geom::Vec2 a = vertices_[i].p;
      const geom::Vec2 b = vertices_[j].p;
      if (!tangentAt(vertices_[i], b) || !tangentAt(vertices_[j], a)) continue;
      if (!visible(a, b)) continue;
      const double w = geom::distance(a, b);
      adjacency_[i].push_back({j, w});
      adjacency_[j].push_back({i, w});
    }
  }
}

std::size_t VisibilityGraph::edgeCount() const {
  std::size_t n = 0;
  for (const auto& a : adjacency_) n += a.size();
  return n / 2;
}

bool VisibilityGraph::insideAnyPiece(geom::Vec2 p) const {
  for (const Piece& piece : pieces_) {
    if (p.x <= piece.box.min.x || p.x >= piece.box.max.x || p.y <= piece.box.min.y || p.y >= piece.box.max.y) continue;
    bool inside = true;
    const std::size_t n = piece.ring.size();
    for (std::size_t i = 0; i < n && inside; ++i) {
      const geom::Vec2 e = piece.ring[(i + 1) % n] - piece.ring[i];
      inside = geom::cross(e, p - piece.ring[i]) > kEps * geom::norm(e);
    }
    if (inside) return true;
  }
  return false;
}

bool VisibilityGraph::insideAnyCore(geom::Vec2 p) const {
  for (const Core& core : cores_) {
    if (!core.polygon.contains(p)) continue;
    double to_boundary = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < core.polygon.size(); ++i) {
      to_boundary = std::min(to_boundary, geom::distance(core.polygon.edge(i), p));
    }
    if (to_boundary > 1e-7) return true;
  }
  return false;
}

bool VisibilityGraph::tangentAt(const Vertex& v, geom::Vec2 towards) {
  // The line from v towards the other point must leave v's piece entirely on one side
  // locally (both piece neighbours on the same side), or the segment enters the piece or
  // the path could be shortened at v.
  const geom::Vec2 d = towards - v.p;
  const double s1 = geom::cross(d, v.prev - v.p);
  const double s2 = geom::cross(d, v.next - v.p);
  return s1 * s2 >=
         -1e-12 * geom::squaredNorm(d) * std::max(geom::squaredNorm(v.prev - v.p), geom::squaredNorm(v.next - v.p));
}

bool VisibilityGraph::visible(geom::Vec2 a, geom::Vec2 b) const {
  const geom::Aabb box{{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
  const double len = geom::distance(a, b);
  if (len <= 0.0) return true;
  for (const Piece& piece : pieces_) {
    if (!piece.box.overlaps(box)) continue;
    if (insideLength(piece.ring, a, b) * len > 1e-6) return false;
  }
  for (const Core& core : cores_) {
    if (core.box.overlaps(box) && crossesCoreInside(core, a, b)) return false;
  }
  return true;
}

bool VisibilityGraph::crossesCoreInside(const Core& core, geom::Vec2 a, geom::Vec2 b) const {
  // Cut the segment where it meets the polygon's boundary (edge crossings and vertices on
  // it); each piece between two cuts is then wholly inside, outside or on the boundary,
  // which its midpoint tells.
  const geom::Polygon& poly = core.polygon;
  const geom::Vec2 d = b - a;
  const double len2 = geom::squaredNorm(d);
  std::vector<double> cuts{0.0, 1.0};
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const geom::Segment e = poly.edge(i);
    const geom::Vec2 v = e.a;
    const double t = geom::dot(v - a, d) / len2;
    if (t > 0.0 && t < 1.0 && geom::distance(a + d * t, v) < 1e-9) cuts.push_back(t);
    const geom::Vec2 f = e.b - e.a;
    const double den = geom::cross(d, f);
    if (std::abs(den) <= 1e-15 * std::sqrt(len2) * geom::norm(f)) continue;
    const double te = geom::cross(e.a - a, f) / den;
    const double ue = geom::cross(e.a - a, d) / den;
    if (te > 0.0 && te < 1.0 && ue >= 0.0 && ue <= 1.0) cuts.push_back(te);
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t k = 1; k < cuts.size(); ++k) {
    if ((cuts[k] - cuts[k - 1]) * std::sqrt(len2) <= 1e-6) continue;
    const geom::Vec2 mid = a + d * (0.5 * (cuts[k - 1] + cuts[k]));
    if (!poly.contains(mid)) continue;
    double to_boundary = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < poly.size(); ++i)
      to_boundary = std::min(to_boundary, geom::distance(poly.edge(i), mid));
    if (to_boundary > 1e-7) return true;
  }
  return false;
}

VisibilityGraph::Result VisibilityGraph::shortestPath(geom::Vec2 start, geom::Vec2 goal) const {
  Result result;
  if (insideAnyPiece(start) || insideAnyPiece(goal) || insideAnyCore(start) || insideAnyCore(goal)) return result;
  if (visible(start, goal)) {
    result.found = true;
    result.length_m = geom::distance(start, goal);
    result.path = {start, goal};
    return result;
  }
  // Nodes: vertices, then start (n), goal (n + 1).
  const std::size_t n = vertices_.size();
  std::vector<std::vector<std::pair<std::size_t, double>>> extra(n + 2);
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Vec2 p = vertices_[i].p;
    if (tangentAt(vertices_[i], start) && visible(start, p)) {
      extra[n].push_back({i, geom::distance(start, p)});
    }
    if (tangentAt(vertices_[i], goal) && visible(p, goal)) {
      extra[i].push_back({n + 1, geom::distance(p, goal)});
    }
  }
  auto point = [&](std::size_t i) { return i < n ? vertices_[i].p : (i == n ? start : goal); };
  std::vector<double> g(n + 2, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n + 2, static_cast<std::size_t>(-1));
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[n] = 0.0;
  open.push({geom::distance(start, goal), n});
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == n + 1) break;
    if (f > g[u] + geom::distance(point(u), goal) + 1e-9) continue;
    auto relax = [&](std::size_t v, double w) {
      if (g[u] + w < g[v]) {
        g[v] = g[u] + w;
        parent[v] = u;
        open.push({g[v] + geom::distance(point(v), goal), v});
      }
    };
    if (u < n) {
      for (const auto& [v, w] : adjacency_[u]) relax(v, w);
    }
    for (const auto& [v, w] : extra[u]) relax(v, w);
  }
  if (!std::isfinite(g[n + 1])) return result;
  result.found = true;
  result.length_m = g[n + 1];
  for (std::size_t v = n + 1; v != static_cast<std::size_t>(-1); v = parent[v]) result.path.push_back(point(v));
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

}  // namespace usv::planner
