#include "usv/geometry/polygon.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace usv::geom {

double signedArea(const std::vector<Vec2>& chain) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    twice_area += cross(chain[i], chain[(i + 1) % chain.size()]);
  }
  return 0.5 * twice_area;
}

bool isSimple(const std::vector<Vec2>& chain) {
  const std::size_t n = chain.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Segment ei{chain[i], chain[(i + 1) % n]};
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const Segment ej{chain[j], chain[(j + 1) % n]};
      if (adjacent) {
        // Adjacent edges share one vertex; they must not fold back onto each other.
        const Vec2 shared = (j == i + 1) ? ei.b : ei.a;
        const Vec2 p = (j == i + 1) ? ei.a : ei.b;
        const Vec2 q = (j == i + 1) ? ej.b : ej.a;
        if (std::abs(cross(p - shared, q - shared)) < 1e-12 && dot(p - shared, q - shared) > 0.0) {
          return false;
        }
        continue;
      }
      if (segmentsIntersect(ei, ej)) return false;
    }
  }
  return true;
}

Polygon::Polygon(std::vector<Vec2> vertices) : vertices_(std::move(vertices)) {
  if (vertices_.size() < 3) throw std::invalid_argument("a polygon needs at least 3 vertices");
  for (const Vec2& v : vertices_) {
    if (!isFinite(v)) throw std::invalid_argument("polygon vertex is not finite");
  }
  const double a = signedArea(vertices_);
  if (std::abs(a) < 1e-9) throw std::invalid_argument("polygon has zero area");
  if (!isSimple(vertices_)) throw std::invalid_argument("polygon edges intersect each other");
  if (a < 0.0) std::reverse(vertices_.begin(), vertices_.end());
}

double Polygon::area() const { return signedArea(vertices_); }

Vec2 Polygon::centroid() const {
  Vec2 sum;
  double twice_area = 0.0;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vec2 p = vertices_[i];
    const Vec2 q = vertices_[(i + 1) % vertices_.size()];
    const double c = cross(p, q);
    twice_area += c;
    sum += (p + q) * c;
  }
  return sum / (3.0 * twice_area);
}

Aabb Polygon::boundingBox() const {
  Aabb box{vertices_.front(), vertices_.front()};
  for (const Vec2& v : vertices_) {
    box.min = {std::min(box.min.x, v.x), std::min(box.min.y, v.y)};
    box.max = {std::max(box.max.x, v.x), std::max(box.max.y, v.y)};
  }
  return box;
}

bool Polygon::isConvex() const {
  const std::size_t n = vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = vertices_[i];
    const Vec2 b = vertices_[(i + 1) % n];
    const Vec2 c = vertices_[(i + 2) % n];
    if (cross(b - a, c - b) < -1e-12) return false;
  }
  return true;
}

bool Polygon::contains(Vec2 p) const {
  bool inside = false;
  const std::size_t n = vertices_.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = vertices_[i];
    const Vec2 b = vertices_[j];
    if (distance(Segment{a, b}, p) <= 1e-12) return true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

Polygon Polygon::scaledAbout(Vec2 centre, double factor) const {
  if (!(factor > 0.0)) throw std::invalid_argument("polygon scale factor must be > 0");
  std::vector<Vec2> scaled;
  scaled.reserve(vertices_.size());
  for (const Vec2& v : vertices_) scaled.push_back(centre + (v - centre) * factor);
  return Polygon(std::move(scaled));
}

std::vector<std::array<Vec2, 3>> Polygon::triangulate() const {
  std::vector<std::array<Vec2, 3>> triangles;
  std::vector<Vec2> ring = vertices_;
  auto is_ear = [&ring](std::size_t i) {
    const std::size_t n = ring.size();
    const Vec2 a = ring[(i + n - 1) % n];
    const Vec2 b = ring[i];
    const Vec2 c = ring[(i + 1) % n];
    if (cross(b - a, c - b) <= 0.0) return false;  // reflex or degenerate corner
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i || k == (i + 1) % n || k == (i + n - 1) % n) continue;
      const Vec2 p = ring[k];
      if (cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0) {
        return false;
      }
    }
    return true;
  };
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!is_ear(i)) continue;
      const std::size_t n = ring.size();
      triangles.push_back({ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) {
      // Only collinear runs remain: drop the flattest vertex and go on.
      std::size_t flattest = 0;
      double smallest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const std::size_t n = ring.size();
        const double turn = std::abs(cross(ring[i] - ring[(i + n - 1) % n], ring[(i + 1) % n] - ring[i]));
        if (turn < smallest) {
          smallest = turn;
          flattest = i;
        }
      }
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(flattest));
    }
  }
  if (std::abs(signedArea({ring[0], ring[1], ring[2]})) > 0.0) triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

double distance(const Polygon& poly, Vec2 p) {
  if (poly.contains(p)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) best = std::min(best, distance(poly.edge(i), p));
  return best;
}

double distance(const Polygon& poly, const Segment& s) {
  if (poly.contains(s.a) || poly.contains(s.b)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, distance(poly.edge(i), s));
    if (best == 0.0) break;
  }
  return best;
}

double distance(const Polygon& a, const Polygon& b) {
  if (a.contains(b.vertices().front()) || b.contains(a.vertices().front())) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      best = std::min(best, distance(a.edge(i), b.edge(j)));
      if (best == 0.0) return 0.0;
    }
  }
  return best;
}

}  // namespace usv::geom
